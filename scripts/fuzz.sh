#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with clang and runs them (docs/fuzzing.md).
#
#   bash scripts/fuzz.sh                 every target for 20 s each
#   bash scripts/fuzz.sh 3600            every target for an hour each
#   bash scripts/fuzz.sh 300 guard urdf  only these targets
#   bash scripts/fuzz.sh --regress       every corpus file once, through every target (fast: CI)
#   bash scripts/fuzz.sh --build         build only
#
# Targets are built into build-fuzz/ (one translation unit each; rebuilt only when a source or
# header changed). Fuzzing runs on a copy of the checked-in corpus (build-fuzz/run/<target>/), so
# tests/fuzz/corpus/ does not grow; what a run finds is in build-fuzz/artifacts/<target>/. Exits
# non-zero, naming the reproducer, when any target crashes, leaks, times out or runs out of memory.
#
# Environment: CXX (default clang++-14), FUZZ_NICE (default 10), FUZZ_TIMEOUT (s per input,
# default 10), FUZZ_RSS_MB (default 2048), FUZZ_OUT (default build-fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

all_targets=(matrix_xml posture_file trajectory_set_file urdf guard bvh mesh)
cxx=${CXX:-clang++-14}
nice_level=${FUZZ_NICE:-10}
timeout=${FUZZ_TIMEOUT:-10}
rss_mb=${FUZZ_RSS_MB:-2048}
out=${FUZZ_OUT:-build-fuzz}

mode=fuzz
seconds=20
targets=()
for arg in "$@"; do
  case "$arg" in
    --regress) mode=regress ;;
    --build) mode=build ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    ''|*[!0-9]*)
      if [[ " ${all_targets[*]} " == *" $arg "* ]]; then targets+=("$arg")
      else echo "fuzz.sh: unknown argument '$arg' (targets: ${all_targets[*]}; or a number of seconds, --regress, --build)" >&2; exit 2; fi ;;
    *) seconds=$arg ;;
  esac
done
((${#targets[@]})) || targets=("${all_targets[@]}")

if ! command -v "$cxx" >/dev/null; then
  echo "fuzz.sh: $cxx not found: run scripts/install-deps.sh (clang-14, libclang-rt-14-dev) or set CXX" >&2
  exit 2
fi

# The robots folder as a path literal, so the targets find humanoid26 wherever the clone is.
cxxflags=(-std=c++17 -g -O1 -fno-omit-frame-pointer
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
  -Iinclude -Irobots -I/usr/include/eigen3 $(pkg-config --cflags urdfdom 2>/dev/null || true)
  "-DTASKMATRIX_ROBOTS_DIR=\"$root/robots\"")
libs=(-lmuparser -lpugixml -lurdfdom_model -lconsole_bridge -lelf -ldl -lpthread)
# The mesh target reads meshes with assimp and makes FCL geometry (qhull hulls): their libraries too.
mesh_libs=(-lfcl -lccd -loctomap -loctomath -lassimp -lqhull_r)

# True when build-fuzz/<target> is missing or older than one of the files its depfile lists.
stale() {
  local binary=$out/$1 depfile=$out/$1.d
  [[ -x $binary && -f $depfile ]] || return 0
  local file
  for file in $(sed -e 's/^[^:]*://' -e 's/\\$//' "$depfile"); do
    [[ -e $file && $file -nt $binary ]] && return 0
  done
  [[ scripts/fuzz.sh -nt $binary ]]
}

build() {
  local target=$1
  if ! stale "$target"; then return 0; fi
  echo "fuzz.sh: building $target"
  local start=$SECONDS
  nice -n "$nice_level" "$cxx" "${cxxflags[@]}" -MMD -MF "$out/$target.d" "tests/fuzz/$target.cpp" \
    -o "$out/$target" "${libs[@]}" $([[ $target == mesh ]] && echo "${mesh_libs[@]}")
  echo "fuzz.sh: built $target in $((SECONDS - start)) s"
}

mkdir -p "$out"
for target in "${targets[@]}"; do build "$target"; done
[[ $mode == build ]] && exit 0

# Stack traces with file and line (llvm-14 ships the symbolizer).
if [[ -z ${ASAN_SYMBOLIZER_PATH:-} ]] && command -v llvm-symbolizer-14 >/dev/null; then
  export ASAN_SYMBOLIZER_PATH=$(command -v llvm-symbolizer-14)
fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:check_initialization_order=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=()
# A target's LeakSanitizer suppressions (tests/fuzz/<target>.lsan.supp): leaks inside a library we
# do not build (assimp), said in docs/fuzzing.md. Our own allocations stay checked.
lsan_of() {
  local supp=$root/tests/fuzz/$1.lsan.supp
  if [[ -f $supp ]]; then echo "LSAN_OPTIONS=suppressions=$supp"; else echo "LSAN_OPTIONS=${LSAN_OPTIONS:-}"; fi
}

if [[ $mode == regress ]]; then
  passed=0
  for target in "${targets[@]}"; do
    mapfile -t files < <(find "tests/fuzz/corpus/$target" -type f | sort)
    log=$out/logs/$target-regress.log
    mkdir -p "$out/logs"
    if env "$(lsan_of "$target")" nice -n "$nice_level" "$out/$target" -timeout="$timeout" -rss_limit_mb="$rss_mb" "${files[@]}" >"$log" 2>&1; then
      echo "fuzz.sh: $target: ${#files[@]} corpus files, no finding"
      passed=$((passed + 1))
    else
      failed+=("$target")
      echo "fuzz.sh: $target FAILED on its corpus ($log):" >&2
      grep -E "^(Running: |==[0-9]+==ERROR|SUMMARY|fuzz [a-z_]+: CONTRACT)|runtime error" "$log" | tail -n 8 >&2 || tail -n 30 "$log" >&2
    fi
  done
  echo "fuzz regress: ${passed} passed, ${#failed[@]} failed"
  ((${#failed[@]} == 0))
  exit
fi

summary=()
for target in "${targets[@]}"; do
  run=$out/run/$target
  artifacts=$out/artifacts/$target/
  rm -rf "$run"
  mkdir -p "$run/corpus" "$artifacts" "$out/logs"
  cp -r "tests/fuzz/corpus/$target/." "$run/corpus/"
  dict=()
  [[ -f tests/fuzz/$target.dict ]] && dict=(-dict="tests/fuzz/$target.dict")
  log=$out/logs/$target.log
  echo "fuzz.sh: fuzzing $target for $seconds s (log: $log)"
  status=0
  env "$(lsan_of "$target")" nice -n "$nice_level" "$out/$target" "$run/corpus" "${dict[@]}" -max_total_time="$seconds" -timeout="$timeout" \
    -rss_limit_mb="$rss_mb" -artifact_prefix="$artifacts" -print_final_stats=1 >"$log" 2>&1 || status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  line="$target: ${runs:-?} runs, ${speed:-?} exec/s"
  if ((status != 0)); then
    failed+=("$target")
    reproducer=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
    echo "fuzz.sh: $target FAILED (exit $status); reproducer: ${reproducer:-see $log}" >&2
    grep -E "^(==[0-9]+==ERROR|SUMMARY|fuzz [a-z_]+: CONTRACT)|runtime error|ALARM|out-of-memory" "$log" | head -n 5 >&2 || true
    echo "fuzz.sh: reproduce with: $out/$target ${reproducer:-<file>}" >&2
    line="$line, FAILED: ${reproducer:-$log}"
  fi
  summary+=("$line")
done

echo "fuzz.sh: summary"
printf '  %s\n' "${summary[@]}"
echo "fuzz: $((${#targets[@]} - ${#failed[@]})) passed, ${#failed[@]} failed"
((${#failed[@]} == 0))
