#!/usr/bin/env bash
# Installs what is missing, builds everything with warnings as errors, and runs the whole test
# suite through ctest (see README.md). CI runs exactly this.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build=${BUILD_DIR:-build}
start=$(date +%s)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DTASKMATRIX_BUILD_TESTS=ON -DTASKMATRIX_BUILD_EXAMPLES=ON \
  -DTASKMATRIX_WERROR=ON -DTASKMATRIX_BUILD_BENCHMARKS=ON
cmake --build "$build" -j "$(nproc)"
built=$(date +%s)
echo "test.sh: build took $((built - start)) s"
ctest --test-dir "$build" -j "$(nproc)" --output-on-failure
echo "test.sh: tests took $(( $(date +%s) - built )) s"
