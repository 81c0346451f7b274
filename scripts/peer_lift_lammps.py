#!/usr/bin/python3
"""Rerun the lift of an `anode repose` lifted-cylinder column in LAMMPS, a peer DEM code.

A verification of the scene, not of a single contact: the same settled column (the spheres,
clump masses and velocities that anode wrote at the lift: column_spheres.vtu, column_clumps.vtu,
column.json), the same linear spring-dashpot law with Coulomb friction, the same time step,
floor and cylinder, lifted at the same speed and left for the same time. LAMMPS integrates the
clumps with `fix rigid/small` and the contacts with `pair_style granular` (hooke, a dashpot
c_n = 2 zeta sqrt(m* k_n) through its tsuji damping, linear_history tangential spring), the floor with `fix wall/gran` and the cylinder
with `fix wall/gran/region` on a moving open cylinder. Its final pile is written as a
spheres.vtu that `anode repose --set Fit/only_from=...` fits exactly as it fits its own runs.

Differences that remain, stated in the output:
- LAMMPS takes a body's mass, centre of mass and inertia from its member spheres (their
  overlaps counted twice). The sphere densities are scaled so that each body has anode's mass;
  its centre of mass and inertia then differ from anode's union-volume ones (printed).
- LAMMPS limits the tangential force by mu |F_n| with the damped normal force; anode uses the
  elastic part. Both are the same at rest.
- anode stops the cylinder once its rim is two grain radii above the pile; LAMMPS lifts it for
  the time the column top needs and on (nothing is left to touch).
- Since session 16 anode's cylinder has a rim edge (column.json "rim_edges"); LAMMPS' open
  `region cylinder ... side in` has none (no contact once a centre is beyond its ends). For a
  like-for-like check run anode with `--set Heap/rim_edges=false`; otherwise this script warns.

usage: peer_lift_lammps.py RUN_DIR WORK_DIR [--lmp lmp] [--np 1] [--dry-run | --compare-only]
       [--anode build/apps/anode -- <the run's anode repose --set options>]
RUN_DIR: an anode repose run with Heap/method=lifted_cylinder (it need not have finished).
Runs LAMMPS in WORK_DIR/lammps; writes WORK_DIR/lammps/spheres.vtu and, with --anode, refits it
into WORK_DIR/refit with the given options (they must be the run's Sample/Shapes options, which
set the bins), then prints both piles side by side (anode's own fit of each, the pile's top and
its rms and 95th-percentile radius); --compare-only prints that line again for finished runs.
"""
import argparse
import json
import math
import os
import re
import struct
import subprocess
import sys
import time

import numpy as np


# --- The .vtu files of anode's VtuWriter: raw appended data, UInt64 headers, little endian.
_TYPES = {"Float64": "<f8", "Int32": "<i4", "Int64": "<i8", "UInt8": "u1"}


def read_vtu(path):
    data = open(path, "rb").read()
    start = data.index(b"<AppendedData encoding=\"raw\">")
    blob_start = data.index(b"_", start) + 1
    head = data[:start].decode()
    arrays = {}
    for m in re.finditer(r'<DataArray type="(\w+)" Name="([^"]+)" NumberOfComponents="(\d+)" '
                         r'format="appended" offset="(\d+)"', head):
        kind, name, comps, offset = m.group(1), m.group(2), int(m.group(3)), int(m.group(4))
        at = blob_start + offset
        nbytes = struct.unpack("<Q", data[at:at + 8])[0]
        a = np.frombuffer(data[at + 8:at + 8 + nbytes], dtype=_TYPES[kind])
        arrays[name] = a.reshape(-1, comps) if comps > 1 else a
    return arrays


def write_vtu(path, points, scalars, integers):
    """Points with Float64 scalars and Int32 integers, in VtuWriter's layout (vertex cells)."""
    n = len(points)
    head, blob = [], bytearray()

    def block(kind, name, comps, array):
        head.append(f'        <DataArray type="{kind}" Name="{name}" NumberOfComponents="{comps}" '
                    f'format="appended" offset="{len(blob)}"/>\n')
        raw = np.ascontiguousarray(array, dtype=_TYPES[kind]).tobytes()
        blob.extend(struct.pack("<Q", len(raw)))
        blob.extend(raw)

    head.append('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" '
                'byte_order="LittleEndian" header_type="UInt64">\n  <UnstructuredGrid>\n'
                f'    <Piece NumberOfPoints="{n}" NumberOfCells="{n}">\n      <PointData>\n')
    for name, a in scalars.items():
        block("Float64", name, 1, a)
    for name, a in integers.items():
        block("Int32", name, 1, a)
    head.append("      </PointData>\n      <CellData>\n      </CellData>\n      <Points>\n")
    block("Float64", "Points", 3, np.asarray(points).reshape(-1))
    head.append("      </Points>\n      <Cells>\n")
    block("Int64", "connectivity", 1, np.arange(n))
    block("Int64", "offsets", 1, np.arange(1, n + 1))
    block("UInt8", "types", 1, np.ones(n))
    head.append('      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding="raw">\n   _')
    tmp = str(path) + ".tmp"
    with open(tmp, "wb") as f:
        f.write("".join(head).encode())
        f.write(bytes(blob))
        f.write(b"\n  </AppendedData>\n</VTKFile>\n")
    os.replace(tmp, path)


def tsuji_alpha(e):
    """LAMMPS' tsuji damping: c_n = alpha(e) sqrt(m* k_n), with this polynomial in e."""
    return (1.2728 - 4.2783 * e + 11.087 * e ** 2 - 22.348 * e ** 3 + 27.467 * e ** 4
            - 18.022 * e ** 5 + 4.8218 * e ** 6)


def tsuji_input_for(restitution):
    """The e* to give LAMMPS' tsuji damping so that c_n = 2 zeta sqrt(m* k_n), anode's exact
    dashpot of the linear law for restitution e (zeta = -ln e / sqrt(pi^2 + ln^2 e)). LAMMPS of
    2021 has no coeff_restitution damping; tsuji is the one with sqrt(m* k_n). alpha decreases
    on (0, 1), so bisection."""
    le = math.log(restitution)
    target = -2 * le / math.sqrt(math.pi ** 2 + le ** 2)
    lo, hi = 1e-6, 1.0
    if not (tsuji_alpha(hi) <= target <= tsuji_alpha(lo)):
        sys.exit(f"peer_lift_lammps: no tsuji input gives c_n = {target} sqrt(m k)")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if tsuji_alpha(mid) > target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def law_words(law):
    """pair_style granular words for anode's linear spring-dashpot: hooke k_n with the dashpot
    c_n = 2 zeta sqrt(m* k_n) (tsuji damping with the matching input), a linear_history
    tangential spring k_t with c_t = xgammat c_n and Coulomb mu."""
    return (f"hooke {law['normal_stiffness_N_m']:.10g} {tsuji_input_for(law['restitution']):.12g} "
            f"tangential linear_history {law['tangential_stiffness_N_m']:.10g} "
            f"{law['tangential_damping_ratio']:.10g} {law['friction']:.10g} damping tsuji")


def pile_facts(spheres_vtu):
    """Highest sphere top, rms and 95th-percentile horizontal distance of the sphere centres
    from the cylinder axis [m]."""
    a = read_vtu(spheres_vtu)
    x, r = a["Points"], a["radius"]
    rho = np.hypot(x[:, 0], x[:, 1])
    return {"top_mm": 1e3 * float((x[:, 2] + r).max()),
            "r_rms_mm": 1e3 * float(np.sqrt((rho ** 2).mean())),
            "r95_mm": 1e3 * float(np.percentile(rho, 95))}


def summary_row(path):
    lines = [l for l in open(path) if not l.startswith("#")]
    return dict(zip(lines[0].strip().split(","), lines[1].strip().split(",")))


def compare(run_dir, work_dir):
    """One line per code: the lab estimate and flank fit of anode's own fit of each pile, and
    the pile's size."""
    for code, summary, spheres in (("anode", os.path.join(run_dir, "summary.csv"), os.path.join(run_dir, "spheres.vtu")),
                                   ("LAMMPS", os.path.join(work_dir, "refit", "summary.csv"),
                                    os.path.join(work_dir, "lammps", "spheres.vtu"))):
        if not (os.path.exists(summary) and os.path.exists(spheres)):
            print(f"peer_lift_lammps: {code}: no finished pile yet ({summary})")
            return
        s, f = summary_row(summary), pile_facts(spheres)
        print(f"peer_lift_lammps: {code:6s} lab estimate {float(s['lab_angle_deg']):.2f} +- {float(s['lab_angle_std_deg']):.2f} deg, "
              f"flank fit {float(s['angle_of_repose_deg']):.2f} +- {float(s['angle_std_deg']):.2f} deg "
              f"({s['sectors_fitted']} sectors), top {f['top_mm']:.2f} mm, r_rms {f['r_rms_mm']:.2f} mm, "
              f"r95 {f['r95_mm']:.2f} mm")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("work_dir")
    ap.add_argument("--lmp", default="lmp")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks (1 = no mpirun; more was not used in session 13)")
    ap.add_argument("--dry-run", action="store_true", help="write the deck and data, do not run")
    ap.add_argument("--compare-only", action="store_true",
                    help="only compare the finished piles of RUN_DIR and WORK_DIR (after a refit)")
    ap.add_argument("--anode", default=None, help="anode binary: refit the LAMMPS pile with it")
    argv = sys.argv[1:]
    cut = argv.index("--") if "--" in argv else len(argv)
    a = ap.parse_args(argv[:cut])
    rest = argv[cut + 1:]  # the run's anode repose options, for the refit
    if a.compare_only:
        compare(a.run_dir, a.work_dir)
        return

    col = json.load(open(os.path.join(a.run_dir, "column.json")))
    if col["normal_model"] != "linear" or col["rolling_resistance"] or col["local_damping"] != 0:
        sys.exit("peer_lift_lammps: only the linear law without rolling resistance or local damping is matched")
    if col.get("rim_edges", False):
        print("peer_lift_lammps: warning: the anode run has the cylinder's rim edge (Heap/rim_edges = true); "
              "the LAMMPS region has none, so the piles differ by that too", file=sys.stderr)
    sph = read_vtu(os.path.join(a.run_dir, "column_spheres.vtu"))
    clu = read_vtu(os.path.join(a.run_dir, "column_clumps.vtu"))
    x, r, body = sph["Points"], sph["radius"], sph["clump"]
    v, w = sph["velocity"], sph["angular_velocity"]
    if (body < 0).any():
        sys.exit("peer_lift_lammps: free spheres in the column; only clumps are handled")
    mass, com = clu["mass"], clu["Points"]
    n_bodies = len(mass)

    # Sphere densities: each body gets anode's mass. Its sphere-based centre of mass and inertia
    # (what LAMMPS computes) are compared with anode's below.
    vol = 4.0 / 3.0 * math.pi * r ** 3
    body_vol = np.bincount(body, weights=vol, minlength=n_bodies)
    rho = mass[body] / body_vol[body]
    m_i = rho * vol
    com_s = np.stack([np.bincount(body, weights=m_i * x[:, k], minlength=n_bodies) for k in range(3)], 1) / mass[:, None]
    shift = np.linalg.norm(com_s - com, axis=1)
    ratios = []
    for c in range(n_bodies):
        sel = body == c
        d = x[sel] - com_s[c]
        inertia = np.zeros((3, 3))
        for dd, mm, rr in zip(d, m_i[sel], r[sel]):
            inertia += mm * ((dd @ dd + 0.4 * rr * rr) * np.eye(3) - np.outer(dd, dd))
        ratios.append(np.sort(np.linalg.eigvalsh(inertia)) / np.sort(clu["principal_inertia"][c]))
    ratios = np.array(ratios)
    b = col["largest_bounding_radius_m"]
    notes = {
        "bodies": int(n_bodies), "spheres": int(len(r)),
        "com_shift_over_largest_bounding_radius_mean": float(shift.mean() / b),
        "com_shift_over_largest_bounding_radius_max": float(shift.max() / b),
        "inertia_ratio_lammps_over_anode_mean": [float(q) for q in ratios.mean(0)],
        "inertia_ratio_lammps_over_anode_min": float(ratios.min()),
        "inertia_ratio_lammps_over_anode_max": float(ratios.max()),
    }

    lw = os.path.join(a.work_dir, "lammps")
    os.makedirs(lw, exist_ok=True)
    half = 0.2  # box half width [m]; the pile spreads well inside it
    with open(os.path.join(lw, "column.data"), "w") as f:
        f.write(f"# anode column from {os.path.abspath(a.run_dir)}\n\n{len(r)} atoms\n1 atom types\n\n"
                f"{-half} {half} xlo xhi\n{-half} {half} ylo yhi\n-0.01 0.5 zlo zhi\n\nAtoms # sphere\n\n")
        for i in range(len(r)):
            f.write(f"{i + 1} 1 {2 * r[i]:.12e} {rho[i]:.12e} {x[i, 0]:.12e} {x[i, 1]:.12e} {x[i, 2]:.12e}\n")
        f.write("\nVelocities\n\n")
        for i in range(len(r)):
            f.write(f"{i + 1} {v[i, 0]:.12e} {v[i, 1]:.12e} {v[i, 2]:.12e} {w[i, 0]:.12e} {w[i, 1]:.12e} {w[i, 2]:.12e}\n")
        f.write("\nMolecules\n\n")
        for i in range(len(r)):
            f.write(f"{i + 1} {body[i] + 1}\n")

    dt, speed = col["time_step_s"], col["lift_speed_m_s"]
    lift_time = (col["column_top_m"] + 2 * b) / speed
    total = lift_time + col["run_time_after_clearing_s"]
    steps = int(math.ceil(total / dt))
    skin = 0.5 * float(r.min())
    deck = f"""# written by scripts/peer_lift_lammps.py from {os.path.abspath(a.run_dir)}
units           si
atom_style      sphere
atom_modify     map array
boundary        f f f
newton          off
comm_modify     vel yes cutoff {2 * b + 2 * float(r.max()) + skin:.10g}
fix             pm all property/atom mol ghost yes
read_data       column.data fix pm NULL Molecules
pair_style      granular
pair_coeff      * * {law_words(col['grain_grain'])}
neighbor        {skin:.10g} bin
neigh_modify    delay 0 every 1 check yes exclude molecule/intra all
timestep        {dt:.12g}
fix             grav all gravity {col['gravity_m_s2']:.10g} vector 0 0 -1
fix             floor all wall/gran granular {law_words(col['grain_wall'])} zplane 0.0 NULL
variable        dz equal {speed:.10g}*time
region          cyl cylinder z 0 0 {col['cylinder_radius_m']:.10g} 0 {col['cylinder_height_m']:.10g} side in open 1 open 2 move NULL NULL v_dz units box
fix             cylw all wall/gran/region granular {law_words(col['grain_wall'])} region cyl
fix             rig all rigid/small molecule
compute         eke all ke
compute         cc all contact/atom
compute         csum all reduce sum c_cc
compute         zmx all reduce max z
compute_modify  thermo_temp extra/dof -{10 * len(r)}
thermo_style    custom step time c_eke c_csum c_zmx cpu
thermo          {max(1, steps // 40)}
thermo_modify   norm no lost error
run             {steps}
write_dump      all custom pile.dump id mol x y z radius modify format float %.15g
"""
    open(os.path.join(lw, "lift.lmp"), "w").write(deck)
    notes.update({"time_step_s": dt, "steps": steps, "simulated_s": steps * dt,
                  "lift_s": lift_time, "lammps": a.lmp, "ranks": a.np})
    print("peer_lift_lammps: " + json.dumps(notes))
    if a.dry_run:
        return
    cmd = ([a.lmp] if a.np == 1 else ["mpirun", "--allow-run-as-root", "-np", str(a.np), a.lmp]) + ["-in", "lift.lmp", "-log", "log.lammps"]
    t0 = time.time()
    with open(os.path.join(lw, "screen.txt"), "w") as out:
        rc = subprocess.call(cmd, cwd=lw, stdout=out, stderr=subprocess.STDOUT)
    wall = time.time() - t0
    if rc != 0:
        sys.exit(f"peer_lift_lammps: LAMMPS failed (exit {rc}); see {lw}/screen.txt")

    rows = []
    on = False
    for line in open(os.path.join(lw, "pile.dump")):
        if line.startswith("ITEM: ATOMS"):
            on = True
            continue
        if line.startswith("ITEM:"):
            on = False
            continue
        if on:
            q = line.split()
            rows.append((int(q[0]), int(q[1]), float(q[2]), float(q[3]), float(q[4]), float(q[5])))
    rows.sort()
    pts = np.array([[q[2], q[3], q[4]] for q in rows])
    rad = np.array([q[5] for q in rows])
    mol = np.array([q[1] - 1 for q in rows], dtype=np.int32)
    write_vtu(os.path.join(lw, "spheres.vtu"), pts, {"radius": rad}, {"body_id": mol, "clump": mol})
    notes["lammps_wall_s"] = wall
    json.dump(notes, open(os.path.join(lw, "peer.json"), "w"), indent=1)
    print(f"peer_lift_lammps: LAMMPS ran {steps} steps in {wall:.0f} s; pile in {lw}/spheres.vtu")
    if a.anode:
        refit = os.path.join(a.work_dir, "refit")
        subprocess.check_call([a.anode, "repose", *rest, "--set", "Fit/only_from=" + lw, "--out", refit])
        compare(a.run_dir, a.work_dir)


if __name__ == "__main__":
    main()
