#!/usr/bin/env bash
# The longer checks, after the README's test command (scripts/test.sh): the benchmarks' short runs,
# the concurrency tests under ThreadSanitizer, the whole suite under AddressSanitizer + UBSan, and
# the fuzz targets (regression over the corpus, then short runs). About 40 minutes on a 2-core
# machine; .ci/run runs it after test.sh (docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
start=$(date +%s)
export CCACHE_DEPEND=${CCACHE_DEPEND:-true}  # as in test.sh: no preprocessor run on a cache miss

# The benchmarks, ours and the peers, built in test.sh's directory (its flags; what it built is
# reused) and run short under ctest: each proves it builds, runs and passes its correctness checks
# (a failed check exits 1). Their figures come from scripts/benchmark_report.py's Release build.
build=${BUILD_DIR:-build}
phase=$(date +%s)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -DNDEBUG" \
  -DTASKMATRIX_BUILD_TESTS=ON -DTASKMATRIX_BUILD_EXAMPLES=ON -DTASKMATRIX_WERROR=ON -DTASKMATRIX_BUILD_BENCHMARKS=ON
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" -L benchmark -j "$(nproc)" --output-on-failure
echo "long-checks.sh: benchmarks' short runs passed in $(( $(date +%s) - phase )) s"

# The tests labelled `long` in test.sh's build: a user's own robot from the install
# (tests/package/own_robot_test.cmake: install, the installed tools, an outside build, both demos).
phase=$(date +%s)
ctest --test-dir "$build" -L long -j "$(nproc)" --output-on-failure
echo "long-checks.sh: the long tests passed in $(( $(date +%s) - phase )) s"

# The concurrency tests under ThreadSanitizer: a thread edits the task matrix while the execution
# manager runs; the manager's stress test, with requests posted from another thread; planning on
# the manager's workers while the loop ticks (test_async_planning), the ControlLoop and its watchdog
# (test_realtime). Any data race fails the run.
tsan=${TSAN_BUILD_DIR:-build-tsan}
phase=$(date +%s)
cmake -S . -B "$tsan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTASKMATRIX_BUILD_TESTS=ON -DTASKMATRIX_BUILD_EXAMPLES=OFF \
  -DTASKMATRIX_BUILD_TOOLS=OFF -DTASKMATRIX_BUILD_BENCHMARKS=OFF -DTASKMATRIX_BUILD_PYTHON=OFF -DTASKMATRIX_WERROR=ON \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread"
cmake --build "$tsan" --target test_matrix test_exec test_realtime -j "$(nproc)"
# Their files' cases only (Catch2's -# tags each case with its file's name).
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" "$tsan"/tests/test_matrix -# "[#online_additions_test]"
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" "$tsan"/tests/test_exec -# "[#execution_manager_test]"
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" "$tsan"/tests/test_realtime
echo "long-checks.sh: ThreadSanitizer job passed in $(( $(date +%s) - phase )) s"

# The whole suite again, examples and demos included, under AddressSanitizer (with LeakSanitizer)
# and UndefinedBehaviorSanitizer: any report fails its test (-fno-sanitize-recover). -O1 keeps the
# build within CI's time; asserts stay on. No leak is suppressed.
asan=${ASAN_BUILD_DIR:-build-asan}
phase=$(date +%s)
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S . -B "$asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DTASKMATRIX_BUILD_TESTS=ON -DTASKMATRIX_BUILD_EXAMPLES=ON -DTASKMATRIX_BUILD_BENCHMARKS=OFF -DTASKMATRIX_WERROR=OFF \
  -DTASKMATRIX_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS="$sanitize" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_MODULE_LINKER_FLAGS="-fsanitize=address,undefined"
cmake --build "$asan" -j "$(nproc)"
echo "long-checks.sh: AddressSanitizer+UBSan build took $(( $(date +%s) - phase )) s"
ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=0" \
UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
  ctest --test-dir "$asan" -LE long -j "$(nproc)" --output-on-failure
echo "long-checks.sh: AddressSanitizer+UBSan job passed in $(( $(date +%s) - phase )) s"

# The fuzz targets (tests/fuzz/, docs/fuzzing.md): every corpus file once, then each target for a
# short bounded time (FUZZ_SECONDS, default 15 s each).
phase=$(date +%s)
bash scripts/fuzz.sh --regress
bash scripts/fuzz.sh "${FUZZ_SECONDS:-15}"
echo "long-checks.sh: fuzzing passed in $(( $(date +%s) - phase )) s"
echo "long-checks.sh: all done in $(( $(date +%s) - start )) s"
