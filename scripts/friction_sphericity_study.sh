#!/usr/bin/env bash
# Issue 4, friction x sphericity study (thesis 5.6.3, figures 5.7/5.8): VBD of one coke sieve
# fraction over the inter-particle friction mu for three shape sets of distinct mean sphericity,
# compared with ../shared/reference/friction_sphericity_ch5.csv (docs/validation/packing.md,
# "Friction x sphericity study").
#
#   ANODE=build-fricsph/apps/anode bash scripts/friction_sphericity_study.sh          # the study
#   ANODE=build-fricsph/apps/anode MODE=small bash scripts/friction_sphericity_study.sh  # smoke test
#
# 1. Three shape sets, generated deterministically at run time under $ROOT/shapes/ (nothing is
#    shipped): `anode shapes generate` with a uniform mesh-sphericity target range per set
#    (centred on the thesis' mean sphericities 0.70, 0.78, 0.80), then `anode shapes convert` to
#    $SPHERES spheres per clump.
# 2. The grid: `anode vbd` of $MASS_G g of $FRACTION per (set, mu, seed), one thread, nice, one
#    run after the other; a finished run (summary.csv present) is not run again, so the script can
#    be restarted after an interruption, and a locked one (in progress) is skipped, so two copies
#    (e.g. MUS in opposite orders) can share the grid.
# 3. $ROOT/results.csv (one row per run) and the figure (scripts/plot_friction_sphericity.py,
#    /usr/bin/python3 with matplotlib) when FIGURE is set.
#
# Settings (environment): ANODE, ROOT (default /tmp/fricsph/study), MODE (full|small), FRACTION,
# MASS_G, VIBRATION_S, SETTLE_S (before vibration), SPHERES, SHAPES (per set), MUS (space
# separated, run in this order), SETS (subset of the set names), SEEDS (space separated; the
# grid is run once per seed, seed after seed), CHECK ("set:mu:vibration_s", one extra run with
# another vibration time, first seed only; empty = none), FIGURE (PNG path; empty = no
# figure), NICE (default 10), WALL_MU (particle-wall friction: a number, default 0.45 as printed
# in thesis 5.6.1, or "mu" = the same as the inter-particle mu of the run, the hypothesis that the
# thesis changed both together), RESTITUTION (empty = the vbd default, 0.5), LOCAL_DAMPING
# (Cundall's non-viscous "local" damping alpha, Time/local_damping; empty = the scene default 0,
# off; PFC3D's default is 0.7), VBD_ARGS (more `anode vbd` arguments, split at spaces, e.g.
# "--set Vibration/start=with_feed --set Feed/grains_per_release=10": the lab's vibrating feed).
set -euo pipefail
ANODE=${ANODE:-build/apps/anode}
ROOT=${ROOT:-/tmp/fricsph/study}
MODE=${MODE:-full}
NICE=${NICE:-10}
SEEDS=${SEEDS:-1}
FIGURE=${FIGURE:-}
WALL_MU=${WALL_MU:-0.45}
RESTITUTION=${RESTITUTION:-}
LOCAL_DAMPING=${LOCAL_DAMPING:-}
read -r -a VBD_EXTRA <<< "${VBD_ARGS:-}"
if [[ $MODE == small ]]; then  # seconds: 2 g, 6 shapes of 5 spheres, 0.1 s of vibration, 2 runs
  FRACTION=${FRACTION:--4+6}; MASS_G=${MASS_G:-2}; VIBRATION_S=${VIBRATION_S:-0.1}
  SPHERES=${SPHERES:-5}; SHAPES=${SHAPES:-6}; MUS=${MUS:-0.2 0.45}; SETS=${SETS:-psi070}
  SETTLE_S=${SETTLE_S:-0.1}; CHECK=${CHECK-psi070:0.2:0.2}
elif [[ $MODE == full ]]; then
  FRACTION=${FRACTION:--4+6}; MASS_G=${MASS_G:-10}; VIBRATION_S=${VIBRATION_S:-0.5}
  SPHERES=${SPHERES:-10}; SHAPES=${SHAPES:-20}; MUS=${MUS:-0.27 0.35 0.2 0.45}
  SETS=${SETS:-psi070 psi078 psi080}; SETTLE_S=${SETTLE_S:-0.2}; CHECK=${CHECK-psi070:0.27:1}
else
  echo "friction_sphericity_study.sh: MODE must be full or small, not '$MODE'" >&2; exit 2
fi
[[ -x $ANODE ]] || { echo "friction_sphericity_study.sh: ANODE=$ANODE is not an executable" >&2; exit 2; }

# Shape sets: name -> uniform target range of the mesh sphericity, library seed.
declare -A PSI_MIN=([psi070]=0.65 [psi078]=0.73 [psi080]=0.75)
declare -A PSI_MAX=([psi070]=0.75 [psi078]=0.83 [psi080]=0.85)
declare -A LIB_SEED=([psi070]=70 [psi078]=78 [psi080]=80)

start=$(date +%s)
mkdir -p "$ROOT"
run() { OMP_NUM_THREADS=1 nice -n "$NICE" "$ANODE" "$@"; }

for set in $SETS; do
  [[ -n ${PSI_MIN[$set]:-} ]] || { echo "friction_sphericity_study.sh: unknown set '$set'" >&2; exit 2; }
  lib="$ROOT/shapes/$set"
  if [[ ! -f $lib/clumps/$FRACTION/clumps.csv ]]; then
    run shapes generate --quiet --out "$lib/mesh" --set "Library/fractions=$FRACTION" \
      --set "Library/shapes_per_fraction=$SHAPES" --set "Library/sphericity_min=${PSI_MIN[$set]}" \
      --set "Library/sphericity_max=${PSI_MAX[$set]}" --set "Library/seed=${LIB_SEED[$set]}" > /dev/null
    run shapes convert --quiet --out "$lib/clumps/$FRACTION" --set "Input/meshes=$lib/mesh/$FRACTION" \
      --set "Fit/spheres=$SPHERES" > /dev/null
  fi
done

vbd_run() {  # set mu vibration_s seed run-directory
  [[ -f $5/summary.csv ]] && return 0
  local t0; t0=$(date +%s); mkdir -p "$(dirname "$5")"
  # A lock per run, so that several copies of this script (e.g. one per seed or per core) can share
  # ROOT; a killed run leaves its .lock behind: remove it to rerun that point.
  if ! mkdir "$5.lock" 2> /dev/null; then
    echo "friction_sphericity_study.sh: $5 is locked (run by another copy?), skipped" >&2; return 0
  fi
  local wall=$WALL_MU; [[ $wall == mu ]] && wall=$2
  local extra=(); [[ -n $RESTITUTION ]] && extra=(--set "Particle material/restitution=$RESTITUTION" --set "Wall material/restitution=$RESTITUTION")
  [[ -n $LOCAL_DAMPING ]] && extra+=(--set "Time/local_damping=$LOCAL_DAMPING")
  extra+=("${VBD_EXTRA[@]}")
  run vbd --quiet --out "$5" --set "Sample/fraction=$FRACTION" --set "Sample/sample_mass_g=$MASS_G" \
    --set Shapes/library=directory --set "Shapes/directory=$ROOT/shapes/$1/clumps" \
    --set Feed/mode=rain --set "Feed/settle_time_s=$SETTLE_S" \
    --set "Vibration/duration_s=$3" \
    --set "Particle material/friction=$2" --set "Wall material/friction=$wall" \
    "${extra[@]}" --set "Random/seed=$4" > "$5.log" || { rmdir "$5.lock"; exit 3; }
  rmdir "$5.lock"
  echo "friction_sphericity_study.sh: $1 mu=$2 vibration $3 s seed $4 done in $(( $(date +%s) - t0 )) s ($(date -u +%H:%M) UTC)" >&2
}
# mu-major order (MUS order first), so that an interrupted study has every set at the first mus.
# Run directories: $ROOT/runs/seed<seed>/<set>_mu<mu>[_vib<vibration_s>].
read -r first_seed _ <<< "$SEEDS"
for seed in $SEEDS; do
  for mu in $MUS; do
    for set in $SETS; do
      vbd_run "$set" "$mu" "$VIBRATION_S" "$seed" "$ROOT/runs/seed$seed/${set}_mu$mu"
    done
  done
  # The vibration-time check at one grid point: CHECK = "set:mu:vibration_s" (empty: none).
  if [[ -n $CHECK && $seed == "$first_seed" ]]; then
    IFS=: read -r cset cmu cvib <<< "$CHECK"
    vbd_run "$cset" "$cmu" "$cvib" "$seed" "$ROOT/runs/seed$seed/${cset}_mu${cmu}_vib$cvib"
  fi
done

# One row per finished run (any seed found under runs/): set, mean sphericities of the set (mesh and clump, from shapes.csv), mu, VBD.
results="$ROOT/results.csv"
{
  echo "# friction x sphericity study: $FRACTION, $MASS_G g, ${VIBRATION_S} s at 60 Hz / 0.2 mm, settling ${SETTLE_S} s before it, $SPHERES spheres per clump, $SHAPES shapes per set, wall friction $WALL_MU, restitution ${RESTITUTION:-default}, local damping ${LOCAL_DAMPING:-default}, more vbd arguments: ${VBD_ARGS:-none}"
  echo "set,psi_mesh_mean,psi_clump_mean,mu,vibration_s,seed,vbd_g_cm3,porosity,bed_height_mm,grains,mean_coordination,wall_time_s,vbd_before_vibration_g_cm3"
  for set in $SETS; do
    read -r pm pc < <(awk -F, '!/^#/ && $1 != "shape" {m += $11; c += $12; n++} END {printf "%.4f %.4f\n", m / n, c / n}' \
      "$ROOT/shapes/$set/clumps/$FRACTION/shapes.csv")
    for d in "$ROOT"/runs/seed*/"${set}"_mu*/; do
      s="$d/summary.csv"
      [[ -f $s ]] || continue
      seed=$(basename "$(dirname "$d")"); seed=${seed#seed}
      name=$(basename "$d"); mu=${name#"${set}"_mu}; mu=${mu%_vib*}
      vib=$VIBRATION_S; [[ $name == *_vib* ]] && vib=${name##*_vib}
      # The poured bed: VBD of the last history row before the vibration (phase 1, floor at rest).
      pre=$(awk -F, '/^#/ {next} $1 == "time_s" {for (i = 1; i <= NF; i++) c[$i] = i; next}
                     $c["phase"] == 1 {v = $c["vbd_g_cm3"]} END {printf "%.4f", v}' "$d/history.csv")
      awk -F, -v set="$set" -v pm="$pm" -v pc="$pc" -v mu="$mu" -v vib="$vib" -v seed="$seed" -v pre="$pre" '
        /^#/ {next} !h {for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next}
        {printf "%s,%s,%s,%s,%s,%s,%.4f,%.4f,%.3f,%d,%.3f,%.0f,%s\n", set, pm, pc, mu, vib, seed, $c["vbd_g_cm3"],
         $c["interparticle_porosity"], $c["bed_height_mm"], $c["grains"], $c["mean_coordination"], $c["wall_time_s"], pre}' "$s"
    done
  done
} > "$results"
cat "$results"
if [[ -n $FIGURE ]]; then
  /usr/bin/python3 "$(dirname "$0")/plot_friction_sphericity.py" "$results" \
    "${REFERENCE:-$(dirname "$0")/../data/reference/friction_sphericity_ch5.csv}" "$FIGURE"
fi
echo "friction_sphericity_study.sh: total wall time $(( $(date +%s) - start )) s" >&2
