#!/usr/bin/env bash
# The README's run command: installs what is missing, builds the `anode` executable (Release)
# and runs the main job on its embedded default parameters. Output goes to runs/main/.
# Usage: bash scripts/run.sh [anode arguments]; default: the coupled compaction-conduction study
# (recipe -> pour -> vibrate -> servo compression to 3 MPa -> network and FE resistivity).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j 2 --target anode
if [ $# -eq 0 ]; then set -- study --out runs/main; fi
./build/apps/anode "$@"
