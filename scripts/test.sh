#!/usr/bin/env bash
# The README's test command: installs what is missing, builds the library's tests, examples and
# tools with warnings as errors, and runs the whole ctest suite (unit tests, the demos, the
# taskmatrix program's sessions, the must-not-compile checks, the package consumers and the replay
# pages in headless Chromium). About 14 minutes on a fresh 2-core machine (docs/testing.md has
# the measured figures). The longer checks (the benchmarks' short runs, sanitizers, fuzzing)
# are scripts/long-checks.sh; .ci/run runs scripts/check.sh, this, then that (docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build=${BUILD_DIR:-build}
# ccache's depend mode: on a miss (every file of a fresh clone) it runs the compiler alone, not the
# preprocessor first as well, and keys the cache on the compiler's own dependency file.
export CCACHE_DEPEND=${CCACHE_DEPEND:-true}
start=$(date +%s)
# -O1 without debug info: the suite checks behaviour, and -O3 costs half as long again to build.
# The benchmarks are built and run short by long-checks.sh, in this build directory; their figures
# come from Release builds (scripts/benchmark_report.py).
# The Python module is built for Debian's interpreter, where install-deps.sh puts numpy and pytest (a
# pyenv or virtualenv python3 earlier on PATH may have neither; docs/python.md).
python=()
if [[ -x /usr/bin/python3 ]]; then python=(-DPython3_EXECUTABLE=/usr/bin/python3); fi
cmake -S . -B "$build" "${python[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -DNDEBUG" \
  -DTASKMATRIX_BUILD_TESTS=ON -DTASKMATRIX_BUILD_EXAMPLES=ON -DTASKMATRIX_WERROR=ON -DTASKMATRIX_BUILD_BENCHMARKS=OFF
cmake --build "$build" -j "$(nproc)"
built=$(date +%s)
echo "test.sh: build took $((built - start)) s"
ctest --test-dir "$build" -LE long -j "$(nproc)" --output-on-failure  # `long`: scripts/long-checks.sh
echo "test.sh: tests took $(( $(date +%s) - built )) s; all done in $(( $(date +%s) - start )) s (install not counted)"
