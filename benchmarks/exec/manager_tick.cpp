// The cost of one control period in the execution manager: ExecutionManager<Humanoid26>::tick()
// with 1, 8, 32 and 128 running tasks, as time per tick and as its share of a 1 ms period
// (counter share_of_1ms). Every task is a trivial one that never ends and has one incondition (a
// make_condition lambda that is always true), so a tick measures the scheduler's own work:
// checking inconditions, binding the command guard, stepping, draining outboxes, checking for
// violations.
//
// Chains are exclusive and the humanoid has 8 (head, both arms, both hands, both legs, base), so
// up to 8 tasks hold one chain each and write its joints (the base task writes the base
// velocity); the rest hold no chain. An empty chain string is refused by ChainTable::parse
// ("empty chain request"), so those tasks override Task::chain_request to return an empty
// ChainRequest, which resolves to no chains; they step and are checked like the others but
// write nothing.
//
// The macro variant puts a macro task with 4 concurrent states (one per arm and hand, each a
// never-ending task with its incondition) among the running tasks: the machine's own slot (its
// incondition is checked, it is not stepped) and its 4 states count towards the total, and the
// other chains go to tasks as above. No messages flow in the steady state; the cost of
// dispatching them is bench_mdm_dispatch's subject.
//
// The tick walks every slot of the manager (ManagerOptions::capacity, 256 by default, each slot
// holding its run's outbox), running or not, so part of its cost follows the capacity rather than
// the number of running tasks: the rows with capacity:16 show how much.
//
// Counters: `runs` is what the manager reports running (machine and states each count);
// `share_of_1ms` is the CPU time per tick (this thread's, so that other load on the machine does
// not count) divided by 1 ms (the console prints it with SI prefixes:
// 250u is 0.025 %; --benchmark_format=json gives the plain number). There is no peer in this
// binary: the figure of merit is the share of the period.
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>

#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

using namespace taskmatrix;
using robots::Humanoid26;
using R = Humanoid26;

namespace {

const RobotModel<R>& model() { return bench::model<R>(); }

constexpr double period = 0.001;

// A task that never ends: each step writes every joint of the chains it holds (and the base
// velocity, when it holds the base). With `chainless`, it holds no chain at all.
class Forever final : public Task<R> {
public:
  Forever(std::string name, std::string chains, bool chainless)
      : Task<R>(std::move(name), TaskClass::procedural, std::move(chains), ParameterSchema{}), chainless_(chainless) {
    maintain(make_condition<R>("always", [](const ConditionContext<R>&) { return true; }));
  }
  ChainRequest chain_request(const RobotModel<R>& m) const override {
    return chainless_ ? ChainRequest{} : Task<R>::chain_request(m);  // parse("") would refuse
  }

  class Run final : public TaskRun<R> {
  public:
    StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox&) override {
      ++count_;
      const double q = 0.001 * static_cast<double>(count_ % 10);
      context.granted.for_each([&](ChainId id) {
        const auto& chain = context.model.chains[id];
        for (int joint : chain.joints)  // a small wiggle inside the joint's limits (the manager ends tasks that stray)
          command.set(joint, std::clamp(q, static_cast<double>(context.model.lower(joint)),
                                        static_cast<double>(context.model.upper(joint))));
        if (chain.base) command.set_base(BaseVelocity{});
      });
      return StepResult::running();
    }

  private:
    long count_ = 0;
  };
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>&, const Parameters&) const override {
    return std::make_unique<Run>();
  }

private:
  bool chainless_;
};

std::shared_ptr<const Task<R>> forever(std::string name, std::string chains) {
  const bool chainless = chains.empty();
  return std::make_shared<const Forever>(std::move(name), std::move(chains), chainless);
}

// A machine whose four states start together and never end (its final state is never reached).
std::shared_ptr<const MacroTask<R>> four_state_machine() {
  return MacroBuilder<R>("four-at-once")
      .maintain(make_condition<R>("always", [](const ConditionContext<R>&) { return true; }))
      .state("right-arm", forever("hold-right-arm", "rightarm"))
      .state("right-hand", forever("hold-right-hand", "righthand"))
      .state("left-arm", forever("hold-left-arm", "leftarm"))
      .state("left-hand", forever("hold-left-hand", "lefthand"))
      .state("done", forever("done", "rightarm"))
      .final()
      .on_start()
      .execute("right-arm")
      .on_start()
      .execute("right-hand")
      .on_start()
      .execute("left-arm")
      .on_start()
      .execute("left-hand")
      .build();
}

double thread_cpu_seconds() noexcept {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The robot, the world and the manager, as the control loop has them.
struct Fixture {
  explicit Fixture(std::size_t capacity)
      : manager(model(), sim.state(), world, ManagerOptions{capacity, 16384, period}) {}
  WorldState world;
  KinematicSimulator<R> sim{model(), period};
  ExecutionManager<R> manager;
  RobotCommand<R> command = sim.hold();
};

void BM_ManagerTick(benchmark::State& state) {
  const auto tasks = static_cast<std::size_t>(state.range(0));
  const bool with_macro = state.range(1) != 0;
  Fixture f(static_cast<std::size_t>(state.range(2)));
  if (with_macro) {
    if (!f.manager.request(four_state_machine())) {
      bench::fail(state, "the macro task was refused");
      return;
    }
    f.manager.service();  // starts its four states
  }
  // One task per chain still free, in the table's order with the right arm first, then chainless.
  std::vector<std::string> chains{"rightarm"};
  for (const auto& chain : model().chains.chains())
    if (chain.name != "rightarm") chains.push_back(chain.name);
  std::size_t next_chain = 0;
  while (f.manager.running() < tasks) {
    while (next_chain < chains.size() && f.manager.chains_in_use().contains(model().chains.at(chains[next_chain])))
      ++next_chain;
    const std::string chain = next_chain < chains.size() ? chains[next_chain++] : std::string();
    const auto admission = f.manager.request(forever("task-" + std::to_string(f.manager.running()), chain));
    if (!admission) {
      bench::fail(state, ("a task was refused: " + admission.reason).c_str());
      return;
    }
  }
  const std::size_t runs = f.manager.running();

  double time = 0;
  const double begin = thread_cpu_seconds();
  for (auto _ : state) {
    f.manager.tick(time, f.command);
    time += period;
    benchmark::DoNotOptimize(f.command.position.data());
  }
  const double elapsed = thread_cpu_seconds() - begin;
  if (f.manager.running() != runs) {
    bench::fail(state, "a task ended during the benchmark");
    return;
  }
  state.counters["runs"] = static_cast<double>(runs);
  state.counters["share_of_1ms"] = elapsed / static_cast<double>(state.iterations()) / 1e-3;  // s per tick / 1 ms
}
BENCHMARK(BM_ManagerTick)
    ->ArgNames({"tasks", "macro", "capacity"})
    ->Args({1, 0, 256})
    ->Args({8, 0, 256})
    ->Args({32, 0, 256})
    ->Args({128, 0, 256})
    ->Args({8, 1, 256})
    ->Args({32, 1, 256})
    ->Args({128, 1, 256})
    ->Args({1, 0, 16})
    ->Args({8, 0, 16})
    ->Args({8, 1, 16});

}  // namespace

TASKMATRIX_BENCHMARK_MAIN()
