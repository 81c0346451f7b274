#!/bin/bash
# One-thread throughput of anode-dem and LIGGGHTS measured AT THE SAME TIME, each pinned to its
# own core (taskset), swapping the cores every round. On this VM the single-core speed drifts by
# +-20 % from one minute to the next (the same binary ran 6.0-7.4 M particle-steps/s within three
# minutes on an idle machine), so runs made one after the other compare the engines AND the drift;
# two runs that overlap in time see the same host. Both engines share the L3 cache and the memory
# bus while they overlap, as any two 1-thread jobs on this machine would.
#
#   bash bench/concurrent_pair.sh DATA LIG_STEPS ROUNDS [ANODE_STEPS]
#   env BIN (default build/bench/dem_throughput), WORK (default /tmp/concurrent_pair)
#
# ANODE_STEPS (default 2 x LIG_STEPS) is chosen so that both runs last about as long: anode-dem
# is faster, and a run that ends early would leave the other one alone on the machine.
# Physics, time step and skin as bench/run_benchmarks.sh (dt 2e-6 s, skin 2e-4 m, bench.lig).
# Prints, per round, M particle-steps/s of each engine, their ratio and the overlap of the runs;
# per pair of rounds (the cores swapped) the geometric mean of the two ratios, which cancels a
# speed difference between the two cores (seen here: 20 % within one round); then min / median /
# max over the rounds and over the pairs. Use an even ROUNDS.
set -euo pipefail
D=$1; LS=$2; R=$3; AS=${4:-$((2 * LS))}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=${BIN:-$ROOT/build/bench/dem_throughput}
WORK=${WORK:-/tmp/concurrent_pair}; mkdir -p "$WORK"; cd "$WORK"
N=$(awk '/atoms/{print $1; exit}' "$D")
export OMPI_MCA_btl_vader_single_copy_mechanism=none
ratios=(); pairs=()
for r in $(seq "$R"); do
  if (( r % 2 )); then ca=0; cl=1; else ca=1; cl=0; fi
  t0=$(date +%s.%N)
  ( OMP_NUM_THREADS=1 taskset -c $ca "$BIN" --data "$D" --steps "$AS" --dt 2e-6 --skin 2e-4 > anode.txt
    date +%s.%N > anode.end ) &
  ( OMP_NUM_THREADS=1 taskset -c $cl mpirun --allow-run-as-root --bind-to none -np 1 liggghts \
      -in "$ROOT/bench/peers/bench.lig" -var data "$D" -var nsteps "$LS" -var thermo "$LS" \
      -var out final.dump -log log.liggghts > lig.txt 2>&1
    date +%s.%N > lig.end ) &
  wait
  a=$(awk '/M particle-steps/{print $NF}' anode.txt)
  lt=$(grep "Loop time" log.liggghts | head -1 | awk '{print $4}')
  l=$(awk -v n="$N" -v s="$LS" -v t="$lt" 'BEGIN{print n*s/t/1e6}')
  ea=$(cat anode.end); el=$(cat lig.end)
  ov=$(awk -v t0="$t0" -v a="$ea" -v l="$el" 'BEGIN{s=(a<l?a:l)-t0; e=(a>l?a:l)-t0; printf "%.0f", 100*s/e}')
  ratio=$(awk -v a="$a" -v l="$l" 'BEGIN{printf "%.3f", a/l}')
  ratios+=("$ratio")
  printf "round %d N %d: anode %.2f M/s (core %d, %d steps)  liggghts %.2f M/s (core %d, %d steps)  anode/lig %s  overlap %s %%\n" \
    "$r" "$N" "$a" "$ca" "$AS" "$l" "$cl" "$LS" "$ratio" "$ov"
  if (( r % 2 == 0 )); then
    pr=$(awk -v a="${ratios[r-2]}" -v b="$ratio" 'BEGIN{printf "%.3f", sqrt(a*b)}'); pairs+=("$pr")
    echo "   pair $((r / 2)) (rounds $((r - 1)), $r, cores swapped): geometric mean anode/lig $pr"
  fi
done
stats() { sort -g | awk -v what="$1" '{v[NR]=$1} END{if (NR) printf "anode/lig over %d %s: min %.3f median %.3f max %.3f\n", NR, what, v[1], (NR%2?v[(NR+1)/2]:(v[NR/2]+v[NR/2+1])/2), v[NR]}'; }
printf "%s\n" "${ratios[@]}" | stats rounds
((${#pairs[@]})) && printf "%s\n" "${pairs[@]}" | stats "core-swapped pairs"
