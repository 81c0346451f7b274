#!/bin/bash
# Side-by-side A/B of two anode-dem bench binaries and LIGGGHTS on one settled bed, alternating
# within each round (the VM drifts ~10 % between minutes, so only adjacent runs compare).
#   bash bench/side_by_side.sh DATA STEPS WORKERS ROUNDS [nolig]
#   env BASE=<dem_throughput of the base commit> NEW=<dem_throughput under test>
# Prints M particle-steps/s per run and the ratios new/base, new/LIGGGHTS, base/LIGGGHTS.
# anode-dem: OMP_NUM_THREADS=WORKERS; LIGGGHTS: OMP_NUM_THREADS=1 mpirun -np WORKERS, same deck
# and settings as bench/run_benchmarks.sh (dt 2e-6 s, skin 2e-4 m). Scratch files go to $WORK.
set -euo pipefail
D=$1; S=$2; W=$3; R=$4; NOLIG=${5:-}
BASE=${BASE:?set BASE to the base dem_throughput}; NEW=${NEW:?set NEW to the dem_throughput under test}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
WORK=${WORK:-/tmp/side_by_side}; mkdir -p "$WORK"; cd "$WORK"
N=$(awk '/atoms/{print $1; exit}' "$D")
anode() { OMP_NUM_THREADS=$W "$1" --data "$D" --steps "$S" --dt 2e-6 --skin 2e-4 | awk '/M particle-steps/{print $NF}'; }
for r in $(seq "$R"); do
  if (( r % 2 )); then b=$(anode "$BASE"); a=$(anode "$NEW"); else a=$(anode "$NEW"); b=$(anode "$BASE"); fi
  l=1
  if [[ -z $NOLIG ]]; then
    OMP_NUM_THREADS=1 mpirun --allow-run-as-root -np "$W" liggghts -in "$ROOT/bench/peers/bench.lig" -var data "$D" \
      -var nsteps "$S" -var thermo "$S" -var out final.dump -log log.liggghts > out.txt 2>&1
    t=$(grep "Loop time" log.liggghts | head -1 | awk '{print $4}')
    l=$(awk -v n="$N" -v s="$S" -v t="$t" 'BEGIN{print n*s/t/1e6}')
  fi
  printf "round %d N %d workers %d steps %d: base %.2f  new %.2f  liggghts %.2f  new/base %.3f  new/lig %.2f  base/lig %.2f\n" \
    "$r" "$N" "$W" "$S" "$b" "$a" "$l" $(awk -v a="$a" -v b="$b" -v l="$l" 'BEGIN{print a/b, a/l, b/l}')
done
