#!/bin/bash
# Conduction benchmarks of issue 5 (run by the lead engineer on a quiet machine):
#   network of ~1e6 contacts (target: solve < 5 s), FE with 2e6 unknowns on 1 and 2 MPI ranks
#   (target: < 20 s on 2 ranks, 2 ranks >= 1.6x faster than 1), peak memory per unknown.
#   BUILD=build bash bench/run_conduction_bench.sh
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build}
cmake --build "$BUILD" --target conduction_bench
BIN=$BUILD/bench/conduction_bench
"$BIN" network 70
OMP_NUM_THREADS=1 mpirun --allow-run-as-root -np 1 "$BIN" fe 128
OMP_NUM_THREADS=1 mpirun --allow-run-as-root -np 2 "$BIN" fe 128
