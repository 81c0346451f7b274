#!/usr/bin/python3
"""Rolling barrier about the long axis: mesh vs sphere clump (docs/validation/packing.md, session 12).

Usage: /usr/bin/python3 scripts/rolling_barrier.py MESH_DIR CLUMPS_CSV...
  e.g. scripts/rolling_barrier.py meshes/coke/-4+8 meshes/coke-10/-4+8/clumps.csv meshes/coke/-4+8/clumps.csv
MESH_DIR holds grain_000.stl ... (binary STL, as `anode shapes generate` writes them); each
CLUMPS_CSV is a clump library of those shapes (`anode shapes convert`); its `name` column names
the mesh (grain_007 -> MESH_DIR/grain_007.stl).

For each grain, h(theta) = support function of the body in the directions n(theta) perpendicular
to its long principal axis (smallest moment of inertia), measured from the centre of mass: the
height of the centre of mass above a plane on which the grain lies, as it rolls about its long
axis. B = (max h - min h) / mean h is the relative lift needed to roll over an edge; 0 for a body
of round cross-section (a sausage of spheres along the axis rolls freely).
"""
import csv, struct, sys
import numpy as np

def read_stl(path):
    with open(path, 'rb') as f:
        f.read(80)
        n = struct.unpack('<I', f.read(4))[0]
        data = np.frombuffer(f.read(50 * n), dtype=np.dtype([('n', '<3f4'), ('v', '<9f4'), ('a', '<u2')]))
    return data['v'].reshape(n, 3, 3).astype(float)

def mesh_frame(tri):
    # volume, centroid and inertia of a closed mesh by signed tetrahedra from the origin
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    vol = np.einsum('ij,ij->i', a, np.cross(b, c)) / 6
    V = vol.sum()
    cen = (vol[:, None] * (a + b + c) / 4).sum(0) / V
    a, b, c = a - cen, b - cen, c - cen
    # second moments of each tetrahedron (origin, a, b, c): int x_i x_j = vol/20 (sum_k p_ki p_kj + (sum p)_i (sum p)_j)
    s = a + b + c
    M = np.zeros((3, 3))
    for p in (a, b, c):
        M += np.einsum('k,ki,kj->ij', vol, p, p)
    M += np.einsum('k,ki,kj->ij', vol, s, s)
    M /= 20
    I = np.trace(M) * np.eye(3) - M
    w, ax = np.linalg.eigh(I)
    return cen, ax[:, 0]  # long axis = smallest moment

def barrier(points, radii, axis):
    e1 = np.cross(axis, [1, 0, 0] if abs(axis[0]) < 0.9 else [0, 1, 0]); e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    th = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    n = np.outer(np.cos(th), e1) + np.outer(np.sin(th), e2)
    h = (points @ n.T + radii[:, None]).max(0)
    return (h.max() - h.min()) / h.mean()

def clumps(path):
    out = {}
    for row in csv.DictReader(l for l in open(path) if not l.startswith('#')):
        out.setdefault(row['name'], []).append([float(row[k]) for k in ('x_m', 'y_m', 'z_m', 'radius_m')])
    res = {}
    for k, s in out.items():
        s = np.array(s); c, r = s[:, :3], s[:, 3]
        w = r ** 3
        cm = (w[:, None] * c).sum(0) / w.sum()
        d = c - cm
        # inertia of the spheres as point masses plus their own 2/5 m r^2 (overlaps ignored: axes only)
        I = (w[:, None, None] * ((d * d).sum(1)[:, None, None] * np.eye(3) - np.einsum('ki,kj->kij', d, d))).sum(0)
        I += np.eye(3) * (0.4 * w * r * r).sum()
        ax = np.linalg.eigh(I)[1][:, 0]
        res[k] = barrier(d, r, ax)
    return res

if len(sys.argv) < 3:
    sys.exit('usage: rolling_barrier.py MESH_DIR CLUMPS_CSV... (see the header of this script)')
mesh_dir, libs = sys.argv[1], sys.argv[2:]
lib = [clumps(p) for p in libs]
rows = []
for k in sorted(lib[0]):
    tri = read_stl(f'{mesh_dir}/{k}.stl')
    cen, ax = mesh_frame(tri)
    v = tri.reshape(-1, 3) - cen
    rows.append([barrier(v, np.zeros(len(v)), ax)] + [l[k] for l in lib])
a = np.array(rows)
print('rolling barrier B about the long axis, mean / median / p90 over', len(a), 'shapes')
for j, name in enumerate(['mesh'] + libs):
    print(f'  {name}: {a[:, j].mean():.3f} / {np.median(a[:, j]):.3f} / {np.percentile(a[:, j], 90):.3f}')
