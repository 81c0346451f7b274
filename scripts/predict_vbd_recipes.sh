#!/usr/bin/env bash
# Issue 4: the blind VBD prediction of recipes S1-S4 and Standard, by the protocol fixed in
# docs/validation/packing.md ("Multi-fraction recipes: the prediction protocol"):
# three `anode vbd` runs of the -4+8 fraction (10 g seeds 1-2, 15 g seed 3; coke shapes with
# 10 spheres per clump, rain feed, 1 s of 60 Hz / 0.2 mm vibration), run one after the other on
# one thread, then `anode vbd-predict` (methods dem_cpm and cpm), which writes
# predictions/vbd_recipes.csv once (it refuses to overwrite an existing file).
#   ANODE=build-pack/apps/anode scripts/predict_vbd_recipes.sh
# A later model adds rows of its own (the existing rows are never touched): LOCAL_DAMPING sets
# Time/local_damping of the three runs, METHOD_SUFFIX names the new methods (dem_cpm<suffix>,
# cpm<suffix>) and makes vbd-predict append to the existing prediction file, e.g.
#   LOCAL_DAMPING=0.7 METHOD_SUFFIX=_ld07 ROOT=runs/vbd-predict-ld07 scripts/predict_vbd_recipes.sh
# ROLLING_FRICTION switches the rolling torque on (Contact/rolling_resistance) with that mu_r for
# particle-particle and particle-wall contacts alike.
set -euo pipefail
ANODE=${ANODE:-build/apps/anode}
ROOT=${ROOT:-runs/vbd-predict}
PREDICTIONS=${PREDICTIONS:-predictions/vbd_recipes.csv}
LOCAL_DAMPING=${LOCAL_DAMPING:-}
METHOD_SUFFIX=${METHOD_SUFFIX:-}
ROLLING_FRICTION=${ROLLING_FRICTION:-}
CONCURRENT=${CONCURRENT:-0}  # 1: the three single-thread runs at the same time (same numbers)
start=$(date +%s)
common=(--set Sample/fraction=-4+8
        --set Shapes/library=directory --set Shapes/directory=meshes/coke-10
        --set Feed/mode=rain --set Feed/release_height_mm=40 --set Feed/slot_height_mm=50
        --set Vibration/duration_s=1
        --set "Particle material/friction=0.27" --set "Wall material/friction=0.45")
[[ -n $LOCAL_DAMPING ]] && common+=(--set Time/local_damping="$LOCAL_DAMPING")
[[ -n $ROLLING_FRICTION ]] && common+=(--set Contact/rolling_resistance=true
  --set "Particle material/rolling_friction=$ROLLING_FRICTION"
  --set "Wall material/rolling_friction=$ROLLING_FRICTION")
append=()
[[ -n $METHOD_SUFFIX ]] && append=(--set Output/append=true --set Output/method_suffix="$METHOD_SUFFIX")
run_one() {  # mass seed; a finished run (summary.csv present) is kept, not run again
  [[ -f $ROOT/m$1_s$2/summary.csv ]] && { echo "predict_vbd_recipes.sh: $ROOT/m$1_s$2 is done, kept"; return 0; }
  OMP_NUM_THREADS=1 nice -n 5 "$ANODE" vbd --quiet --out "$ROOT/m$1_s$2" "${common[@]}" \
    --set Sample/sample_mass_g="$1" --set Random/seed="$2"
}
runs=("$ROOT/m10_s1" "$ROOT/m10_s2" "$ROOT/m15_s3")
if [[ $CONCURRENT == 1 ]]; then
  pids=()
  run_one 10 1 & pids+=($!)
  run_one 10 2 & pids+=($!)
  run_one 15 3 & pids+=($!)
  for p in "${pids[@]}"; do wait "$p"; done
else
  run_one 10 1
  run_one 10 2
  run_one 15 3
fi
list=$(IFS=,; echo "${runs[*]}")
"$ANODE" vbd-predict --out "$ROOT/predict" --set Input/runs="$list" \
  --set Output/predictions="$PREDICTIONS" "${append[@]}"
echo "predict_vbd_recipes.sh: total wall time $(( $(date +%s) - start )) s"
