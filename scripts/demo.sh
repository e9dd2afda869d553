#!/usr/bin/env bash
# Installs what is missing, builds the main demo and runs it (see README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DTASKMATRIX_BUILD_TESTS=OFF
cmake --build "$build" --target posture_replay -j "$(nproc)"
"$build"/examples/posture_replay "$@"
