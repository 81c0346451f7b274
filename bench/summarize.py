#!/usr/bin/python3
# bench/results/runs.csv -> markdown summary (medians over repetitions, ratios, targets).
# usage: summarize.py runs.csv > summary.md
import csv, statistics, sys
from collections import defaultdict

rows = list(csv.DictReader(open(sys.argv[1])))
runs = defaultdict(list)
for r in rows:
    runs[(r["case"], int(r["workers"]), r["engine"])].append(r)
med = lambda xs: statistics.median(xs) if xs else float("nan")
label = {"10k": "spheres 10 000", "50k": "spheres 50 000", "clump": "clumps 5 000 x 10 (50 000 spheres)"}

def mps(case, w, eng):
    return med([float(r["Mps"]) for r in runs[(case, w, eng)]])

def pair_ratios(case, w):  # anode/lig per repetition (the two runs were adjacent)
    a = {r["rep"]: float(r["Mps"]) for r in runs[(case, w, "anode")]}
    l = {r["rep"]: float(r["Mps"]) for r in runs[(case, w, "lig")]}
    return [a[k] / l[k] for k in sorted(a) if k in l]

print("| case | workers | anode-dem M particle-steps/s | LIGGGHTS M particle-steps/s | ratio (medians) | ratio per repetition | anode runs | LIGGGHTS runs | load (1 min) before | foreign CPUs during |")
print("|---|---|---|---|---|---|---|---|---|---|")
for case in ["10k", "50k", "clump"]:
    for w in [1, 2]:
        a, l = runs[(case, w, "anode")], runs[(case, w, "lig")]
        if not a and not l: continue
        loads = [float(r["load1_before"]) for r in a + l]
        fl = [float(r["foreign_cpus_during"]) for r in a + l]
        print(f"| {label[case]} | {w} | {mps(case, w, 'anode'):.2f} | {mps(case, w, 'lig'):.2f} | "
              f"{mps(case, w, 'anode') / mps(case, w, 'lig'):.2f} | "
              f"{', '.join(f'{x:.2f}' for x in pair_ratios(case, w))} | "
              f"{', '.join(r['Mps'] for r in a)} | {', '.join(r['Mps'] for r in l)} | "
              f"{min(loads):.2f}-{max(loads):.2f} | {min(fl):.2f}-{max(fl):.2f} |")

print("\nMemory (1 worker; peak RSS from /usr/bin/time -v divided by the sphere count; for 2 workers "
      "LIGGGHTS's figure is the largest single rank):\n")
print("| case | anode-dem peak RSS / sphere [B] | anode-dem model bytes / sphere [B] | LIGGGHTS peak RSS / sphere [B] | contacts (anode: 2 x pairs + walls; LIGGGHTS: contact/atom sum) | rebuilds anode / LIGGGHTS |")
print("|---|---|---|---|---|---|")
for case in ["10k", "50k", "clump"]:
    a, l = runs[(case, 1, "anode")], runs[(case, 1, "lig")]
    if not a or not l: continue
    print(f"| {label[case]} | {med([float(r['rss_bytes_per_sphere']) for r in a]):.0f} | "
          f"{med([float(r['model_bytes_per_sphere']) for r in a]):.0f} | "
          f"{med([float(r['rss_bytes_per_sphere']) for r in l]):.0f} | {a[0]['contacts']} / {l[0]['contacts']} | "
          f"{a[0]['rebuilds']} / {l[0]['rebuilds']} |")

print("\nTargets:\n")
for w in [1, 2]:
    for case in ["10k", "50k"]:
        r = mps(case, w, "anode") / mps(case, w, "lig")
        print(f"- spheres {case}, {w} worker(s): anode/LIGGGHTS = {r:.2f} (target >= 1.5): "
              f"{'MET' if r >= 1.5 else 'MISSED'}")
for w in [1, 2]:
    r = mps("clump", w, "anode") / mps("50k", w, "anode")
    print(f"- clump sphere-steps/s / plain 50k sphere figure, {w} worker(s): {r:.2f} (target >= 0.6): "
          f"{'MET' if r >= 0.6 else 'MISSED'}")
worst = max(float(r["rss_bytes_per_sphere"]) for r in runs[("50k", 1, "anode")] + runs[("clump", 1, "anode")])
model = max(float(r["model_bytes_per_sphere"]) for r in runs[("50k", 1, "anode")] + runs[("clump", 1, "anode")])
print(f"- memory per sphere incl. contacts: model {model:.0f} B, whole-process peak RSS {worst:.0f} B "
      f"(target < 1024 B): {'MET' if worst < 1024 else ('MET for the data structures, not for the process RSS' if model < 1024 else 'MISSED')}")
