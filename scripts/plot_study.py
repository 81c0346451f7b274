#!/usr/bin/env python3
"""PNG plots of an `anode study` run directory: resistivity vs stress (network and FE, four-probe)
and bulk density vs stress (the servo compression curve and the analysed levels).

    python3 scripts/plot_study.py runs/study
Needs python3-matplotlib (scripts/install-deps.sh)."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    head, body = rows[0], rows[1:]
    return {k: [float(r[i]) for r in body] for i, k in enumerate(head) if all(_num(r[i]) for r in body)}


def _num(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


def main(run):
    s = read(os.path.join(run, "summary.csv"))
    h = read(os.path.join(run, "history.csv"))
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(s["stress_MPa"], s["rho_network_uohm_m"], "o-", label="contact network (four-probe)")
    if any(v > 0 for v in s["rho_fe_uohm_m"]):
        ax.plot(s["stress_MPa"], s["rho_fe_uohm_m"], "s--", label="FE, voxel image (four-probe)")
    if any(v > 0 for v in s.get("rho_continuum_uohm_m", [])):
        ax.plot(s["stress_MPa"], s["rho_continuum_uohm_m"], "^:", label="FE, continuum sigma(phi) (four-probe)")
    ax.set_xlabel("axial stress [MPa]")
    ax.set_ylabel("bed resistivity [µΩ·m]")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(run, "resistivity_vs_stress.png"), dpi=120)

    fig, ax = plt.subplots(figsize=(5, 4))
    comp = [i for i, p in enumerate(h["phase"]) if p == 3]
    ax.plot([h["plunger_stress_MPa"][i] for i in comp], [h["bulk_density_g_cm3"][i] for i in comp],
            "-", lw=0.8, label="servo compression")
    ax.plot(s["stress_MPa"], s["bulk_density_g_cm3"], "o", label="analysed levels")
    ax.set_xlabel("axial stress [MPa]")
    ax.set_ylabel("bulk density [g/cm³]")
    ax.set_xlim(left=0)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(run, "density_vs_stress.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs/study")
