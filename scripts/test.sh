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

# The concurrency tests again under ThreadSanitizer: a thread edits the task matrix while the
# execution manager runs; the manager's stress test, with requests posted from another thread. Any
# data race fails the run.
tsan=${TSAN_BUILD_DIR:-build-tsan}
cmake -S . -B "$tsan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTASKMATRIX_BUILD_TESTS=ON -DTASKMATRIX_BUILD_EXAMPLES=OFF \
  -DTASKMATRIX_BUILD_BENCHMARKS=OFF -DTASKMATRIX_WERROR=ON \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread"
cmake --build "$tsan" --target test_online_additions test_exec -j "$(nproc)"
for t in test_online_additions test_exec; do
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" "$tsan"/tests/$t
done
echo "test.sh: ThreadSanitizer run passed; all done in $(( $(date +%s) - start )) s"
