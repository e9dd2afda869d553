// The latency of one online addition to a task matrix of 100 or 10,000 tasks while another thread
// runs the execution manager at 1 kHz, and what the additions do to that control loop.
//
// - BM_OnlineAddition_Xml: an XML fragment (one facing.so procedural task) through
//   io::load_matrix_string: parse, check, make the task, copy the matrix, check references,
//   reindex, publish. Its name must be new, so an untimed edit removes it again after each
//   addition (the matrix stays at its size; the removal is a second edit, so the control loop
//   sees two edits per iteration).
// - BM_OnlineAddition_Cpp: a C++ task through TaskMatrix::edit(put_task), replacing one of ten
//   names in turn (the matrix stays at its size + 10).
// - BM_TickLoop_NoAddition, the peer: the same control loop with nothing editing the matrix, for
//   its worst tick and missed deadlines. Each iteration is one 1 ms period slept by the
//   benchmark thread.
//
// The time of an addition benchmark is the addition's latency (manual time: from the start of
// the call to its return, when the new snapshot is published; the old one is freed inside it).
// The additions run back to back, a harder load on the control loop than additions as they come.
//
// The control loop (its own thread, paced by sleep_until on a 1 ms grid): service(), tick(),
// KinematicSimulator::step(), four never-ending tasks taken from the matrix (head, both arms, right
// hand) writing their joints every tick. It never reads the matrix, as the manager's tick never
// does. Counters, over the measured window only:
// - worst_tick_us: the longest ExecutionManager::tick() call;
// - worst_period_us: the longest time from a period's start on the grid to the end of its work
//   (the wake-up latency of sleep_until, then service + tick + step: what a 1 kHz loop sees);
// - missed_deadlines: periods whose work ended after the period's end (worst_period_us > 1000);
// - ticks: the periods in the window; worst_addition_us: the longest addition (additions only).
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/matrix/task_matrix.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>

#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

using namespace taskmatrix;
using R = robots::Humanoid26;
using Clock = std::chrono::steady_clock;

namespace {

const RobotModel<R>& model() { return bench::model<R>(); }

constexpr double period = 0.001;
constexpr auto period_duration = std::chrono::microseconds(1000);

// A task that runs `ticks` control periods (0: until stopped), writing a small wiggle inside the
// limits of every joint it holds (after tests/exec/scripted_task.hpp).
class Wiggle final : public Task<R> {
public:
  Wiggle(std::string name, std::string chains)
      : Task<R>(std::move(name), TaskClass::procedural, std::move(chains), schema()) {}

  static ParameterSchema schema() {
    ParameterSchema s;
    s.add({"ticks", ParameterType::integer, ParameterValue(0L)});
    s.add({"value", ParameterType::floating, ParameterValue(0.0)});
    return s;
  }

  class Run final : public TaskRun<R> {
  public:
    explicit Run(const Parameters& p) : ticks_(p.get<long>("ticks")) {}
    StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox&) override {
      ++count_;
      context.granted.for_each([&](ChainId id) {
        for (int joint : context.model.chains[id].joints)
          command.set(joint, std::clamp(0.01 * static_cast<double>(count_ % 10),
                                        static_cast<double>(context.model.lower(joint)),
                                        static_cast<double>(context.model.upper(joint))));
      });
      if (ticks_ > 0 && count_ >= ticks_) return StepResult::completed();
      return StepResult::running();
    }

  private:
    long ticks_;
    long count_ = 0;
  };

  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>&, const Parameters& parameters) const override {
    return std::make_unique<Run>(parameters);
  }
};

const char* const running_tasks[] = {"look", "gesture", "left-arm", "right-hand"};

// A matrix of `n` tasks: the four the control loop runs, and n - 4 more of 100 kinds, 40 tags and
// 8 chain requests.
void fill(TaskMatrix<R>& matrix, int n) {
  const char* chains[] = {"head",       "singlearm", "rightarm", "leftarm",
                          "singlehand", "righthand", "base",     "singlearm base"};
  matrix.edit([&](MatrixEdit<R>& e) {
    e.add_task(std::make_shared<Wiggle>("look", "head"));
    e.add_task(std::make_shared<Wiggle>("gesture", "rightarm"));
    e.add_task(std::make_shared<Wiggle>("left-arm", "leftarm"));
    e.add_task(std::make_shared<Wiggle>("right-hand", "righthand"));
    for (int i = 4; i < n; ++i) {
      auto task = std::make_shared<Wiggle>("task-" + std::to_string(i), chains[i % 8]);
      task->tag("tag-" + std::to_string(i % 40));
      e.add_task(std::move(task), "kind-" + std::to_string(i % 100));
    }
  });
}

// The 1 kHz control loop in its own thread.
class ControlLoop {
public:
  explicit ControlLoop(const TaskMatrix<R>& matrix) {
    const auto snapshot = matrix.snapshot();
    for (const char* name : running_tasks) tasks_.push_back(snapshot->at(name).task);
    thread_ = std::thread([this] { run(); });
    while (!started_.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;
  ~ControlLoop() {
    stop_ = true;
    thread_.join();
  }

  // Starts a new measurement window (after `settle` of running) and waits until the loop has
  // cleared its figures.
  void open_window(std::chrono::milliseconds settle = std::chrono::milliseconds(50)) {
    std::this_thread::sleep_for(settle);
    const long window = window_.fetch_add(1) + 1;
    while (acknowledged_.load() != window) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  long ticks() const { return ticks_.load(); }
  long missed() const { return missed_.load(); }
  double worst_tick() const { return worst_tick_.load(); }      // s
  double worst_period() const { return worst_period_.load(); }  // s

  void report(benchmark::State& state) const {
    state.counters["worst_tick_us"] = worst_tick() * 1e6;
    state.counters["worst_period_us"] = worst_period() * 1e6;
    state.counters["missed_deadlines"] = static_cast<double>(missed());
    state.counters["ticks"] = static_cast<double>(ticks());
  }
  bool ok() const { return ok_.load(); }

private:
  void run() {
    WorldState world;
    KinematicSimulator<R> sim(model(), period);
    ExecutionManager<R> manager(model(), sim.state(), world, ManagerOptions{64, 16384, period});
    RobotCommand<R> command = sim.hold();
    for (const auto& task : tasks_)
      if (!manager.request(task)) ok_ = false;
    long window = window_.load();
    long ticks = 0, missed = 0;
    double worst = 0, worst_period = 0;
    auto next = Clock::now();
    started_ = true;
    while (!stop_) {
      const long w = window_.load();
      if (w != window) {
        window = w;
        ticks = missed = 0;
        worst = worst_period = 0;
        acknowledged_ = w;
      }
      const auto deadline = next + period_duration;
      manager.service();
      const auto before = Clock::now();
      manager.tick(sim.time(), command);
      const auto after = Clock::now();
      sim.step(command);
      const auto end = Clock::now();
      ++ticks;
      worst = std::max(worst, std::chrono::duration<double>(after - before).count());
      worst_period = std::max(worst_period, std::chrono::duration<double>(end - next).count());
      if (end > deadline) ++missed;
      if (manager.running() != tasks_.size()) ok_ = false;
      ticks_ = ticks;
      missed_ = missed;
      worst_tick_ = worst;
      worst_period_ = worst_period;
      next += period_duration;
      if (next + period_duration < end) next = end;  // more than a period behind: start again from now
      std::this_thread::sleep_until(next);
    }
  }

  std::vector<std::shared_ptr<const Task<R>>> tasks_;
  std::thread thread_;
  std::atomic<bool> started_{false}, stop_{false}, ok_{true};
  std::atomic<long> window_{0}, acknowledged_{0}, ticks_{0}, missed_{0};
  std::atomic<double> worst_tick_{0}, worst_period_{0};
};

void BM_OnlineAddition_Xml(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  TaskMatrix<R> matrix(model());
  fill(matrix, n);
  io::MatrixContext<R> context(model(), installed_robot(model().name));
  io::add_builtin_procedures(context);
  const std::string name = "online-face";
  const std::string fragment =
      "<tasks><procedural name=\"" + name +
      "\" kind=\"face\" library=\"facing.so\" kinematic-chain=\"base\" tags=\"social online\"/></tasks>";
  double worst = 0;
  ControlLoop loop(matrix);
  loop.open_window();
  try {
    for (auto _ : state) {
      const auto start = Clock::now();
      io::load_matrix_string(matrix, "fragment", fragment, context);
      const double took = std::chrono::duration<double>(Clock::now() - start).count();
      state.SetIterationTime(took);
      worst = std::max(worst, took);
      matrix.edit([&](MatrixEdit<R>& e) {
        e.remove(Reference::Kind::task, name);
      });  // untimed: the next addition's name is new again
    }
  } catch (const std::exception& error) {
    bench::fail(state, error.what());
    return;
  }
  loop.report(state);
  if (!loop.ok()) return bench::fail(state, "a control-loop task was refused or ended");
  state.counters["worst_addition_us"] = worst * 1e6;
  state.counters["tasks"] = static_cast<double>(matrix.snapshot()->tasks().size());
}
BENCHMARK(BM_OnlineAddition_Xml)
    ->Arg(100)
    ->Arg(10000)
    ->ArgName("tasks")
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

void BM_OnlineAddition_Cpp(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  TaskMatrix<R> matrix(model());
  fill(matrix, n);
  double worst = 0;
  long i = 0;
  ControlLoop loop(matrix);
  loop.open_window();
  for (auto _ : state) {
    auto task = std::make_shared<Wiggle>("added-" + std::to_string(i++ % 10),
                                         "head");  // made before the edit, as a caller would
    const auto start = Clock::now();
    matrix.edit([&](MatrixEdit<R>& e) { e.put_task(std::move(task), "added"); });
    const double took = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(took);
    worst = std::max(worst, took);
  }
  loop.report(state);
  if (!loop.ok()) return bench::fail(state, "a control-loop task was refused or ended");
  state.counters["worst_addition_us"] = worst * 1e6;
  state.counters["tasks"] = static_cast<double>(matrix.snapshot()->tasks().size());
}
BENCHMARK(BM_OnlineAddition_Cpp)
    ->Arg(100)
    ->Arg(10000)
    ->ArgName("tasks")
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

// The peer: the control loop with no addition (a matrix of `n` tasks exists, untouched).
void BM_TickLoop_NoAddition(benchmark::State& state) {
  TaskMatrix<R> matrix(model());
  fill(matrix, static_cast<int>(state.range(0)));
  ControlLoop loop(matrix);
  loop.open_window();
  for (auto _ : state) {
    const auto start = Clock::now();
    std::this_thread::sleep_for(period_duration);
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
  }
  loop.report(state);
  if (!loop.ok()) bench::fail(state, "a control-loop task was refused or ended");
}
BENCHMARK(BM_TickLoop_NoAddition)
    ->Arg(100)
    ->Arg(10000)
    ->ArgName("tasks")
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace

TASKMATRIX_BENCHMARK_MAIN()
