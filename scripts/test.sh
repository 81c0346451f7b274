#!/usr/bin/env bash
# The README's test command: installs what is missing, builds (Release), runs the whole suite.
# Usage: bash scripts/test.sh [extra ctest arguments, e.g. -L verification]
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/install-deps.sh
build=${ANODE_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DANODE_BUILD_TESTS=ON -DCMAKE_BUILD_TYPE="${ANODE_BUILD_TYPE:-Release}" ${ANODE_CMAKE_ARGS:-}
cmake --build "$build" -j "${ANODE_JOBS:-2}"
ctest --test-dir "$build" --output-on-failure -j 2 "$@"
echo "scripts/test.sh: build + tests took $(( $(date +%s) - start )) s"
