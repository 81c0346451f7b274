#!/usr/bin/python3
# Minimal LAMMPS/LIGGGHTS text-dump reader for the bench scripts (stack.py, tile.py, dump2data.py).
def read_dump(path):
    """Positions (x, y, z) of the last snapshot in a dump with id x y z columns, sorted by id."""
    rows = []; cols = None; lines = open(path).read().splitlines(); k = 0
    while k < len(lines):
        l = lines[k]
        if l.startswith('ITEM: NUMBER OF ATOMS'):
            n = int(lines[k+1]); k += 2; continue
        if l.startswith('ITEM: ATOMS'):
            cols = l.split()[2:]; ix, iy, iz, ii = (cols.index(c) for c in ('x', 'y', 'z', 'id'))
            rows = []
            for w in (s.split() for s in lines[k+1:k+1+n]):
                rows.append((int(w[ii]), float(w[ix]), float(w[iy]), float(w[iz])))
            k += 1 + n; continue
        k += 1
    rows.sort()
    return [(x, y, z) for (_, x, y, z) in rows]
