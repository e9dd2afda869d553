// Task matrix queries on a matrix of 1,000 to 100,000 tasks: the indexed select() against a scan
// of every task (select_by_scan()), same queries, same answers, one binary.
//
//   build/benchmarks/bench_matrix_query
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/matrix/task_matrix.hpp>

#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <string>

using namespace taskmatrix;
using R = robots::Humanoid26;

namespace {

const RobotModel<R>& model() { return bench::model<R>(); }

// A task that is only ever queried.
class Listed final : public Task<R> {
public:
  Listed(std::string name, std::string chains, ParameterSchema schema)
      : Task<R>(std::move(name), TaskClass::procedural, std::move(chains), std::move(schema)) {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>&, const Parameters&) const override { return nullptr; }
};

// `n` tasks of 1,000 kinds, each with two of 200 tags, one of 12 chain requests and two or three
// of 30 parameters (a tenth take an object reference). The same matrix for every benchmark of a size.
const MatrixSnapshot<R>& matrix_of(int n) {
  static std::map<int, std::unique_ptr<TaskMatrix<R>>> made;
  auto& slot = made[n];
  if (!slot) {
    slot = std::make_unique<TaskMatrix<R>>(model());
    std::mt19937 rng(static_cast<unsigned>(n));
    const std::vector<std::string> chains{"singlehand", "righthand", "lefthand",       "singlearm",
                                          "rightarm",   "leftarm",   "singlearm base", "singlearm singlehand",
                                          "head",       "base",      "singleleg",      "rightarm leftarm"};
    slot->edit([&](MatrixEdit<R>& e) {
      for (int i = 0; i < n; ++i) {
        ParameterSchema schema;
        const int count = 2 + static_cast<int>(rng() % 2);
        for (int p = 0; p < count; ++p) {
          const std::string name = "p" + std::to_string(rng() % 30);
          if (!schema.find(name)) schema.add({name, ParameterType::floating, ParameterValue(0.0)});
        }
        if (rng() % 10 == 0) schema.add({"object", ParameterType::object, ParameterValue(std::string())});
        auto task =
            std::make_shared<Listed>("task" + std::to_string(i), chains[rng() % chains.size()], std::move(schema));
        task->tag("tag" + std::to_string(rng() % 200));
        task->tag("tag" + std::to_string(200 + rng() % 200));
        e.add_task(std::move(task), "kind" + std::to_string(rng() % 1000));
      }
    });
  }
  return *slot->snapshot();
}

// The queries: one narrow (a kind), one of two conditions (a tag, a chain), one of three (tasks
// that take an object, can run on a single hand and carry a tag).
TaskQuery query(int which) {
  switch (which) {
    case 0:
      return TaskQuery{}.of_kind("kind17");
    case 1:
      return TaskQuery{}.tagged("tag42").on("singlearm");
    default:
      return TaskQuery{}.taking(ParameterType::object).on("singlehand").tagged("tag210");
  }
}

template <bool indexed>
void BM_Query(benchmark::State& state) {
  const auto& matrix = matrix_of(static_cast<int>(state.range(0)));
  const TaskQuery q = query(static_cast<int>(state.range(1)));
  std::size_t found = 0;
  for (auto _ : state) {
    const auto answer = indexed ? matrix.select(q) : matrix.select_by_scan(q);
    found = answer.size();
    benchmark::DoNotOptimize(answer.data());
  }
  state.counters["found"] = static_cast<double>(found);
  state.counters["tasks"] = static_cast<double>(matrix.tasks().size());
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (int n : {1000, 10000, 100000})
    for (int q = 0; q < 3; ++q) b->Args({n, q});
  b->ArgNames({"tasks", "query"})->Unit(benchmark::kMicrosecond);
}

// One online addition to a matrix of `n` tasks: copy, check, reindex, publish.
void BM_MatrixEdit(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  matrix_of(n);
  TaskMatrix<R> matrix(model());
  matrix.edit([&](MatrixEdit<R>& e) {
    for (const auto& entry : matrix_of(n).tasks()) e.add_task(entry.task, entry.kind);
  });
  long i = 0;
  for (auto _ : state) {
    matrix.edit([&](MatrixEdit<R>& e) {
      e.put_task(std::make_shared<Listed>("added" + std::to_string(i++ % 10), "head", ParameterSchema{}));
    });
  }
  state.counters["tasks"] = static_cast<double>(matrix.snapshot()->tasks().size());
}
BENCHMARK(BM_MatrixEdit)->Arg(1000)->Arg(10000)->Arg(100000)->ArgName("tasks")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_TEMPLATE(BM_Query, true)->Name("BM_MatrixSelect_Indexed")->Apply(Sizes);
BENCHMARK_TEMPLATE(BM_Query, false)->Name("BM_MatrixSelect_Scan")->Apply(Sizes);

TASKMATRIX_BENCHMARK_MAIN()
