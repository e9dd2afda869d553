// Proves benchmarks/common/taskmatrix_bench/common.hpp's promise: a benchmark whose correctness
// check fails (bench::fail) makes the binary exit 1, where Google Benchmark's SkipWithError
// alone exits 0. ctest runs it and passes only on exit code 1 (benchmarks/CMakeLists.txt).
#include <taskmatrix_bench/common.hpp>

namespace {
void wrong_answer(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(state.iterations());
  taskmatrix::bench::fail(state, "a deliberately wrong answer");
}
BENCHMARK(wrong_answer);
}  // namespace

TASKMATRIX_BENCHMARK_MAIN()
