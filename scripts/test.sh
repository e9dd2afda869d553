#!/usr/bin/env bash
# The README's test command: installs what is missing, builds the library's tests, examples,
# tools and benchmarks with warnings as errors, and runs the whole ctest suite (unit tests, the
# demos, the taskmatrix program's sessions, the must-not-compile checks, the package consumers,
# the benchmarks' short runs and the replay pages in headless Chromium). About 13 minutes on a
# fresh 2-core machine (docs/testing.md has the measured figure). The longer checks (sanitizers,
# fuzzing) are scripts/long-checks.sh; .ci/run runs scripts/check.sh, this, then that
# (docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build=${BUILD_DIR:-build}
start=$(date +%s)
# -O1 without debug info: the suite checks behaviour, and -O3 costs half as long again to build.
# Benchmark figures come from Release builds (scripts/benchmark_report.py); here they only run
# short, to prove they build, run and pass their checks.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -DNDEBUG" \
  -DTASKMATRIX_BUILD_TESTS=ON -DTASKMATRIX_BUILD_EXAMPLES=ON -DTASKMATRIX_WERROR=ON -DTASKMATRIX_BUILD_BENCHMARKS=ON
cmake --build "$build" -j "$(nproc)"
built=$(date +%s)
echo "test.sh: build took $((built - start)) s"
ctest --test-dir "$build" -j "$(nproc)" --output-on-failure
echo "test.sh: tests took $(( $(date +%s) - built )) s; all done in $(( $(date +%s) - start )) s (install not counted)"
