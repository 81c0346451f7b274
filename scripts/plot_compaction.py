#!/usr/bin/python3
"""Vibro-compaction and pitch penetration (thesis section 8.6.3) against the thesis.

Left: porosity vs temperature of `anode compact` runs (summary.csv; one line per run, label:dir)
with table 8.5 (compaction_porosity_ch8.csv); the binder matrix at 150 C as a separate marker.
Right: penetrated fraction of the pitch elements vs temperature of an `anode penetrate` run with
the thesis's 4935 / 10710 (135 C) and 6108 / 10710 (150 C), and the pitch-coke contacts per
element on a second axis.

  /usr/bin/python3 scripts/plot_compaction.py -o docs/validation/compaction_penetration.png \
      "/tmp/rheo/compact:reduced" --penetrate "/tmp/rheo/penetrate:slow push"
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REFERENCE = os.path.join(HERE, "..", "data", "reference", "compaction_porosity_ch8.csv")


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--penetrate", nargs="*", default=[], help="anode penetrate output directories, optionally dir:label")
    ap.add_argument("runs", nargs="*", help="anode compact output directories, optionally dir:label")
    a = ap.parse_args()
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    ref = rows(REFERENCE)
    tp = [(float(r["temperature_C"]), float(r["porosity"])) for r in ref if r["mixture"] == "coke+pitch"]
    tb = [(float(r["temperature_C"]), float(r["porosity"])) for r in ref if r["mixture"] == "coke+binder_matrix"]
    left.plot([t for t, _ in tp], [p for _, p in tp], "ks--", label="thesis table 8.5, pitch")
    left.plot([t for t, _ in tb], [p for _, p in tb], "kD", mfc="none", ms=9, label="thesis, binder matrix")
    markers = ["o", "^", "v", "s"]
    for k, spec in enumerate(a.runs):
        path, _, label = spec.partition(":")
        data = rows(os.path.join(path, "summary.csv"))
        pitch = sorted((float(r["temperature_C"]), float(r["porosity"])) for r in data if r["material"] == "pitch")
        binder = [(float(r["temperature_C"]), float(r["porosity"])) for r in data if r["material"] == "binder_matrix"]
        line, = left.plot([t for t, _ in pitch], [p for _, p in pitch], "-" + markers[k % 4], label="DEM " + (label or path))
        if binder:
            left.plot([t + 0.4 * (k + 1) for t, _ in binder], [p for _, p in binder], markers[k % 4], mfc="none", ms=9,
                      color=line.get_color(), label="DEM binder matrix " + (label or ""))
    left.set_xlabel("temperature [°C]")
    left.set_ylabel("porosity [-]")
    left.set_title("vibro-compaction (trend only: reduced sample)")
    left.legend(fontsize=7)
    if a.penetrate:
        second = right.twinx()
        top = 0
        for k, spec in enumerate(a.penetrate):
            path, _, label = spec.partition(":")
            data = sorted(rows(os.path.join(path, "summary.csv")), key=lambda r: float(r["temperature_C"]))
            t = [float(r["temperature_C"]) for r in data]
            n = [float(r["elements"]) for r in data]
            right.plot(t, [float(r["penetrated"]) / e for r, e in zip(data, n)], "-" + markers[k % 4],
                       label="DEM penetrated / elements " + label)
            c = [float(r["pitch_coke_contacts"]) / e for r, e in zip(data, n)]
            top = max([top] + c)
            second.plot(t, c, ":" + markers[k % 4], color="tab:red", mfc="none", label="DEM (element, grain) contacts / element " + label)
        right.plot([135, 150], [4935 / 10710, 6108 / 10710], "ks--", label="thesis 4935 -> 6108 of 10710")
        right.set_ylim(0, 1)
        second.set_ylim(0, 2 * top if top > 0 else 1)
        right.set_xlabel("temperature [°C]")
        right.set_ylabel("penetrated fraction [-]")
        second.set_ylabel("pitch-coke contacts per element [-]", color="tab:red")
        h1, l1 = right.get_legend_handles_labels()
        h2, l2 = second.get_legend_handles_labels()
        right.legend(h1 + h2, l1 + l2, fontsize=6, loc="upper left")
        right.set_title("pitch penetration")
    fig.tight_layout()
    fig.savefig(a.output, dpi=90)
    print("wrote", a.output, os.path.getsize(a.output), "bytes")


if __name__ == "__main__":
    main()
