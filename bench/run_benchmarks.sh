#!/bin/bash
# DEM throughput: anode-dem vs LIGGGHTS-PUBLIC 3.8.0 (Debian package `liggghts`), side by side.
#
#   bash bench/run_benchmarks.sh            # full run (~20-25 min on 2 cores)
#   REPS=1 QUICK=1 bash bench/run_benchmarks.sh   # smoke test (short settles, few steps)
#
# 1. installs liggghts (benchmark only; --no-install-recommends, because its Recommends
#    `paraview` conflicts with python3-vtk9 and would REMOVE libvtk9-dev, which the tests need),
# 2. builds dem_throughput, generates the inputs deterministically (bench/peers/*.py, fixed seeds),
# 3. settles each bed once with LIGGGHTS (spheres: jittered lattice -> packed bed; 50k = the
#    settled 10k bed tiled 5x1 laterally and re-settled; clumps: LIGGGHTS insert/pack of 5000
#    bodies of the gen_clumps.py template), converts the settled dumps to data files, then
# 4. times the static packed bed in both engines from the same start file, alternating the
#    engines (and their order between repetitions), each run under /usr/bin/time -v, and
# 5. writes bench/results/runs.csv (every run) and bench/results/summary.md (medians, ratios),
# 6. times the 1-thread sphere beds once more with both engines running at the same time, one
#    per core (bench/concurrent_pair.sh), and appends those ratios to summary.md.
#
# Environment: REPS (default 2), PAIRED_ROUNDS (default 4, 0 skips step 6), WORK (default build/bench-work), STEPS_10K, STEPS_50K,
# STEPS_CLUMP, SETTLE_10K, SETTLE_50K, SETTLE_CLUMP (steps), MAXLOAD (wait while the 1-min load
# average is above it before each timed run, default 1.5, at most WAITMAX s in total).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
PEERS=$ROOT/bench/peers
WORK=${WORK:-$ROOT/build/bench-work}
RES=$ROOT/bench/results
BIN=$ROOT/build/bench/dem_throughput
REPS=${REPS:-2}
MAXLOAD=${MAXLOAD:-1.5}   # wait while other processes use more than MAXLOAD - 0.5 CPUs
WAITMAX=${WAITMAX:-600}
PAIRED_ROUNDS=${PAIRED_ROUNDS:-4}  # rounds of bench/concurrent_pair.sh per bed (0: skip)
if [[ -n "${QUICK:-}" ]]; then
  : "${STEPS_10K:=500}" "${STEPS_50K:=200}" "${STEPS_CLUMP:=200}"
  : "${SETTLE_10K:=20000}" "${SETTLE_50K:=2000}" "${SETTLE_CLUMP:=20000}"
fi
STEPS_10K=${STEPS_10K:-6000}      # 6e7 particle-steps per run
STEPS_50K=${STEPS_50K:-2000}      # 1e8
STEPS_CLUMP=${STEPS_CLUMP:-2000}  # 1e8 sphere-steps
SETTLE_10K=${SETTLE_10K:-60000}   # dt 5e-6 -> 0.3 s (loose lattice -> packed bed)
SETTLE_50K=${SETTLE_50K:-16000}   # dt 5e-6 -> 0.08 s (the tile seams lose their wall support)
SETTLE_CLUMP=${SETTLE_CLUMP:-60000}  # dt 1e-5 -> 0.6 s: KE 1.3e-8 J (fall from <= 1.1 m, settle)
NCLUMPS=5000
CLUMP_MASS=6.283185e-05           # bench_clump.lig template mass (10 x sphere mass)
MPI="mpirun --allow-run-as-root"
export OMPI_MCA_btl_vader_single_copy_mechanism=none  # quiet in containers
log() { echo "[$(date +%H:%M:%S) load $(cut -d' ' -f1 /proc/loadavg)] $*"; }

# ---------------------------------------------------------------- 1. peer engine
if ! command -v liggghts > /dev/null; then
  log "installing liggghts (Debian package, benchmark only)"
  apt-get install -y --no-install-recommends liggghts openmpi-bin > "$WORK.apt.log" 2>&1 ||
    { echo "apt-get install liggghts failed, see $WORK.apt.log"; exit 1; }
fi
command -v mpirun > /dev/null || apt-get install -y --no-install-recommends openmpi-bin

# ---------------------------------------------------------------- 2. build + inputs
log "building dem_throughput (a no-op when it is up to date)"
[[ -f $ROOT/build/build.ninja ]] ||
  cmake -S "$ROOT" -B "$ROOT/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DANODE_BUILD_TESTS=ON
cmake --build "$ROOT/build" -j2 --target dem_throughput > /dev/null
mkdir -p "$WORK"
cp "$BIN" "$WORK/dem_throughput"  # a private copy: a concurrent rebuild cannot swap it mid-run
BIN=$WORK/dem_throughput
DEMREV="$(git -C "$ROOT" rev-parse --short=12 HEAD)$(git -C "$ROOT" diff --quiet HEAD -- dem || echo ' + uncommitted dem/ changes') (source state when dem_throughput was built)"
mkdir -p "$WORK/data" "$WORK/runs" "$RES"
D=$WORK/data
cd "$WORK"
python3 "$PEERS/gen_lattice.py" 10000 2.2 "$D/lattice_10k.data" 12345 > /dev/null
python3 "$PEERS/gen_clumps.py" "$NCLUMPS" "$D/clumps_lattice.data" 777 > /dev/null  # -> .template

# ---------------------------------------------------------------- 3. settle once (LIGGGHTS, 2 ranks)
settle_lig() {  # data nsteps dt outdump tag
  local dir=$WORK/settle/$5; mkdir -p "$dir"; (cd "$dir" &&
    $MPI -np 2 liggghts -in "$PEERS/bench.lig" -var data "$1" -var nsteps "$2" -var dt "$3" \
      -var thermo 10000 -var out "$4" -log log.liggghts > out.txt 2>&1)
  grep -A1 "c_csum\|csum" "$dir/out.txt" | tail -1 | awk '{print "   settled: KE", $3, "J, contacts/atom sum", $4, ", zmax", $5}'
}
if [[ ! -f $D/start_10k.data || ! -f $D/start_50k.data || -n "${RESETTLE:-}" ]]; then
  log "settling 10k spheres ($SETTLE_10K steps at 5e-6 s, LIGGGHTS 2 ranks)"
  settle_lig "$D/lattice_10k.data" "$SETTLE_10K" 5e-6 "$D/settled_10k.dump" s10k
  python3 "$PEERS/dump2data.py" "$D/settled_10k.dump" 20 20 "$D/start_10k.data"
  log "tiling 5x1 -> 50k and re-settling ($SETTLE_50K steps)"
  python3 "$PEERS/tile.py" "$D/settled_10k.dump" 5 1 "$D/tile_50k.data"
  settle_lig "$D/tile_50k.data" "$SETTLE_50K" 5e-6 "$D/settled_50k.dump" s50k
  python3 "$PEERS/dump2data.py" "$D/settled_50k.dump" 100 20 "$D/start_50k.data"
fi
if [[ ! -f $D/clumps_settled.data || -n "${RESETTLE:-}" ]]; then
  log "inserting $NCLUMPS clumps (LIGGGHTS insert/pack, serial) and settling them ($SETTLE_CLUMP steps at 1e-5 s, 2 ranks)"
  mkdir -p "$WORK/settle/clumps"
  (cd "$WORK/settle/clumps" &&
    liggghts -in "$PEERS/bench_clump.lig" -var pre 1 -var nsteps 1 -var dt 1e-5 \
      -var nclumps $NCLUMPS -var zins 1.1 -var tpl "$D/clumps_lattice.data.template" \
      -var restart "$D/lig_clumps_inserted.restart" -var out inserted.dump -log log.insert > out.insert 2>&1 &&
    $MPI -np 2 liggghts -in "$PEERS/bench_clump.lig" -var pre 2 -var nsteps "$SETTLE_CLUMP" -var dt 1e-5 \
      -var thermo 10000 -var tpl "$D/clumps_lattice.data.template" -var restart "$D/lig_clumps_inserted.restart" \
      -var save "$D/lig_clumps.restart" -var out "$D/lig_settled_clumps.dump" -log log.liggghts > out.txt 2>&1)
  grep -A1 "c_csum\|csum" "$WORK/settle/clumps/out.txt" | tail -1 | awk '{print "   settled: KE", $3, "J, zmax", $5}'
  python3 "$PEERS/clump_dump2data.py" "$D/lig_settled_clumps.dump" "$D/clumps_settled.data"
fi

# ---------------------------------------------------------------- 4. timed runs
CSV=$RES/runs.csv
echo "rep,case,engine,workers,spheres,steps,loop_s,Mps,maxrss_kb,rss_bytes_per_sphere,model_bytes_per_sphere,rebuilds,contacts,load1_before,foreign_cpus_during" > "$CSV"
waited=0
busy() { awk '/^cpu /{print $2+$3+$4+$7+$8}' /proc/stat; }  # machine-wide busy jiffies
foreign_load() {  # CPUs kept busy by other processes over the last 3 s (we are idle meanwhile)
  local b0 b1; b0=$(busy); sleep 3; b1=$(busy); echo "($b1 - $b0) / 300" | bc -l
}
wait_idle() {  # the 1-min load average counts our own previous run, so measure foreign use directly
  local f
  while f=$(foreign_load); awk -v f="$f" -v m="$MAXLOAD" 'BEGIN{exit !(f > m - 1 + 0.5)}' && ((waited < WAITMAX)); do
    sleep 7; waited=$((waited + 10))
  done
}
run_case() {  # rep case engine workers nsteps
  local rep=$1 cs=$2 eng=$3 w=$4 ns=$5 dir=$WORK/runs/$2-$3-w$4-r$1 cmd
  mkdir -p "$dir"
  case $cs in
    10k) data=$D/start_10k.data ;;
    50k) data=$D/start_50k.data ;;
    clump) data=$D/clumps_settled.data ;;
  esac
  if [[ $eng == anode ]]; then
    cmd="$BIN --data $data --steps $ns --dt 2e-6 --skin 2e-4"
    [[ $cs == clump ]] && cmd="$cmd --template $D/clumps_lattice.data.template --clump-mass $CLUMP_MASS"
    export OMP_NUM_THREADS=$w
  else
    export OMP_NUM_THREADS=1
    if [[ $cs == clump ]]; then
      cmd="$MPI -np $w liggghts -in $PEERS/bench_clump.lig -var nsteps $ns -var thermo $ns \
-var restart $D/lig_clumps.restart -var tpl $D/clumps_lattice.data.template -var out final.dump -log log.liggghts"
    else
      cmd="$MPI -np $w liggghts -in $PEERS/bench.lig -var data $data -var nsteps $ns -var thermo $ns \
-var out final.dump -log log.liggghts"
    fi
  fi
  wait_idle
  local l0 b0 b1 t0 t1 l1; l0=$(cut -d' ' -f1 /proc/loadavg)
  echo "$cmd" > "$dir/cmd.txt"
  b0=$(busy); t0=$(date +%s.%N)
  (cd "$dir" && /usr/bin/time -v $cmd > out.txt 2> time.txt) || { echo "run failed: $dir"; tail -5 "$dir/out.txt" "$dir/time.txt"; }
  b1=$(busy); t1=$(date +%s.%N)
  # foreign load during the run = (machine busy CPU-s - our user+sys CPU-s) / wall s
  l1=$(python3 -c "import re,sys; t=open('$dir/time.txt').read(); own=float(re.search(r'User time.*: (\S+)',t).group(1))+float(re.search(r'System time.*: (\S+)',t).group(1)); print(f'{max(0.0,(($b1-$b0)/100-own)/($t1-$t0)):.2f}')")
  python3 - "$dir" "$rep" "$cs" "$eng" "$w" "$ns" "$l0" "$l1" >> "$CSV" <<'EOF'
import re, sys
d, rep, cs, eng, w, ns, l0, l1 = sys.argv[1:]
out = open(d + "/out.txt").read(); tim = open(d + "/time.txt").read()
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", tim).group(1))
if eng == "anode":
    g = lambda k: re.search(re.escape(k) + r" = (\S+)", out).group(1)
    n = int(g("spheres")); loop = float(g("loop seconds")); model = float(g("bytes per sphere"))
    reb = g("neighbour rebuilds"); con = int(g("pair contacts")) * 2 + int(g("wall contacts"))
else:
    m = re.search(r"Loop time of (\S+) on \d+ procs for (\d+) steps with (\d+) atoms", out)
    loop, n = float(m.group(1)), int(m.group(3)); model = ""
    reb = re.search(r"Neighbor list builds = (\d+)", out).group(1)
    # sanity thermo after the run: step atoms ke c_csum c_zmx (contact/atom sum: pairs x 2, no walls)
    rows = [l.split() for l in out.splitlines() if re.match(r"\s*\d+\s+\d+\s+\S+\s+\S+\s+\S+\s*$", l)]
    con = rows[-1][3] if rows else ""
mps = n * int(ns) / loop / 1e6
print(f"{rep},{cs},{eng},{w},{n},{ns},{loop:.4f},{mps:.4f},{rss},{rss*1024/n:.0f},{model},{reb},{con},{l0},{l1}")
EOF
  tail -1 "$CSV" | awk -F, '{printf "   %-6s %-9s w=%s  %8.3f s  %7.3f M/s  rss %s kB  load %s  foreign CPUs %s\n", $2, $3, $4, $7, $8, $9, $14, $15}'
}
log "timed runs: REPS=$REPS, steps 10k=$STEPS_10K 50k=$STEPS_50K clump=$STEPS_CLUMP"
for ((rep = 1; rep <= REPS; rep++)); do
  if ((rep % 2)); then order="anode lig"; else order="lig anode"; fi
  for spec in "10k 1 $STEPS_10K" "10k 2 $STEPS_10K" "50k 1 $STEPS_50K" "50k 2 $STEPS_50K" \
              "clump 1 $STEPS_CLUMP" "clump 2 $STEPS_CLUMP"; do
    set -- $spec
    for eng in $order; do run_case "$rep" "$1" "$eng" "$2" "$3"; done
  done
done

# ---------------------------------------------------------------- 5. summary
python3 "$ROOT/bench/summarize.py" "$CSV" > "$RES/summary.md"
{
  echo; echo "Machine: $(env -u OMP_NUM_THREADS nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
  echo "anode-dem: $DEMREV"
  echo "LIGGGHTS: $(dpkg-query -W -f='${Version}' liggghts), OpenMPI $(dpkg-query -W -f='${Version}' openmpi-bin 2>/dev/null)"
  echo "Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg); waited for an idle machine: ${waited} s (at most $WAITMAX)"
  echo "Date: $(date -u +%Y-%m-%dT%H:%MZ)"
} >> "$RES/summary.md"
# ---------------------------------------------------------------- 6. one thread, at the same time
# The single-core speed of this VM drifts by +-20 % between minutes, more than the runs above can
# average out with a few repetitions; bench/concurrent_pair.sh runs both engines at once on the
# two cores (swapped every round), so each ratio compares runs that saw the same host.
if ((PAIRED_ROUNDS > 0)); then
  {
    echo; echo "## One thread, both engines at the same time (bench/concurrent_pair.sh, $PAIRED_ROUNDS rounds)"
    for spec in "10k $((STEPS_10K / 2))" "50k $((STEPS_50K / 2))"; do
      set -- $spec
      echo; echo "$1 (LIGGGHTS $2 steps, anode-dem $((2 * $2))):"; echo '```'
      BIN=$BIN WORK=$WORK/pair-$1 bash "$ROOT/bench/concurrent_pair.sh" "$D/start_$1.data" "$2" "$PAIRED_ROUNDS"
      echo '```'
    done
  } >> "$RES/summary.md"
fi
cat "$RES/summary.md"
