// Task matrix queries on a matrix of 1,000 to 100,000 tasks: the indexed select() against a scan
// of every task, same queries, same answers, one binary. The scan is written as a user who kept
// the tasks in a list would write it, given its best use: each task's chain keys (the chains it
// can run on, specific and abstract, by name) are computed once, before timing, so the timed scan
// only compares strings already made. Before timing, select(), this scan and the library's
// select_by_scan() must give the same answer, or the binary exits 1.
//
//   build/benchmarks/bench_matrix_query
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/matrix/task_matrix.hpp>

#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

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

// The peer: a scan of every task, as a user who kept the tasks in a list (a vector, copied out of
// the snapshot once) would write it, each task's chain keys computed once (here, outside the timed
// loop), as MatrixSnapshot indexes them: the chain words the task declares, the candidates of an
// abstract one, the abstract chains a specific one is a candidate of.
class PrecomputedScan {
public:
  explicit PrecomputedScan(const MatrixSnapshot<R>& matrix) : matrix_(&matrix) {
    tasks_.reserve(matrix.tasks().size());
    keys_.reserve(matrix.tasks().size());
    for (const auto& entry : matrix.tasks()) {
      tasks_.push_back(&entry);
      keys_.push_back(chain_keys(*entry.task));
    }
  }

  // The tasks matching `query`, in the order added (what select() answers).
  std::vector<const TaskEntry<R>*> select(const TaskQuery& query) const {
    const std::string_view chain = query.runs_on ? chain_key(*query.runs_on) : std::string_view();
    std::vector<const TaskEntry<R>*> out;
    const std::vector<std::string>* keys = keys_.data();
    for (const TaskEntry<R>* entry : tasks_) {
      if (matches(*entry, *keys, query, chain)) out.push_back(entry);
      ++keys;
    }
    return out;
  }

private:
  // A chain word's key: the robot's own name for a specific chain (or role), else the word itself.
  std::string_view chain_key(const std::string& word) const {
    const auto& table = matrix_->model().chains;
    if (const auto id = table.find(word)) return table[*id].name;
    return word;
  }

  std::vector<std::string> chain_keys(const Task<R>& task) const {
    const auto& table = matrix_->model().chains;
    std::vector<std::string> keys;
    auto add = [&](const std::string& key) {
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
    };
    auto add_request = [&](const ChainRequest& request) {
      for (int t = 0; t < request.size; ++t) {
        const auto& term = request.terms[static_cast<std::size_t>(t)];
        if (term.abstract) {
          const auto& abstract = table.abstract_chains()[term.index];
          add(abstract.name);
          for (ChainId candidate : abstract.candidates) add(table[candidate].name);
        } else {
          add(table[term.index].name);
          for (const auto& abstract : table.abstract_chains())
            if (std::find(abstract.candidates.begin(), abstract.candidates.end(), term.index) !=
                abstract.candidates.end())
              add(abstract.name);
        }
      }
    };
    try {
      add_request(task.chain_request(matrix_->model()));
    } catch (const ModelError&) {
      ChainTable::for_each_word(task.chains(), [&](std::string_view word) {
        try {
          add_request(table.parse(word));
        } catch (const ModelError&) {
          add(std::string(word));
        }
      });
    }
    return keys;
  }

  // MatrixSnapshot's own test, with the task's keys given.
  static bool matches(const TaskEntry<R>& entry, const std::vector<std::string>& keys, const TaskQuery& query,
                      std::string_view chain) {
    const Task<R>& task = *entry.task;
    if (!entry.applicable && !query.include_inapplicable) return false;
    if (query.kind && entry.kind != *query.kind) return false;
    for (const auto& tag : query.tags)
      if (std::find(task.tags().begin(), task.tags().end(), tag) == task.tags().end()) return false;
    if (query.task_class && task.task_class() != *query.task_class) return false;
    for (const auto& p : query.parameters)
      if (!task.schema().find(p)) return false;
    if (query.takes && std::none_of(task.schema().specs().begin(), task.schema().specs().end(),
                                    [&](const ParameterSpec& s) { return s.type == *query.takes; }))
      return false;
    if (query.runs_on && std::find(keys.begin(), keys.end(), chain) == keys.end()) return false;
    return true;
  }

  const MatrixSnapshot<R>* matrix_;
  std::vector<const TaskEntry<R>*> tasks_;      // in the order added
  std::vector<std::vector<std::string>> keys_;  // per task, in the order added
};

// The scan of the matrix of `n` tasks, its keys computed once.
const PrecomputedScan& scan_of(int n) {
  static std::map<int, std::unique_ptr<PrecomputedScan>> made;
  auto& slot = made[n];
  if (!slot) slot = std::make_unique<PrecomputedScan>(matrix_of(n));
  return *slot;
}

template <bool indexed>
void BM_Query(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto& matrix = matrix_of(n);
  const auto& scan = scan_of(n);
  const TaskQuery q = query(static_cast<int>(state.range(1)));
  const auto expected = matrix.select(q);
  if (scan.select(q) != expected || matrix.select_by_scan(q) != expected)
    return bench::fail(state, "select(), the scan and select_by_scan() disagree on query " +
                                  std::to_string(state.range(1)) + " of " + std::to_string(n) + " tasks");
  std::size_t found = 0;
  for (auto _ : state) {
    const auto answer = [&] {
      if constexpr (indexed)
        return matrix.select(q);
      else
        return scan.select(q);
    }();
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

// One online addition to a matrix of `n` tasks: copy (share), check what it touched, index the
// task, publish; from the 11th iteration on, a replacement of one of ten tasks.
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
