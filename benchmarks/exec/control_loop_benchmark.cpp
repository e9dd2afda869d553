// The ControlLoop at 1 kHz (issue 15): the execution manager on its own thread against the
// kinematic simulator as a robot interface (SimulatedRobot), for TASKMATRIX_CONTROL_LOOP_SECONDS
// (60 by default; ctest's short run sets 2), once under SCHED_FIFO with locked memory and once
// without: rows BM_ControlLoop/fifo and BM_ControlLoop/normal. When SCHED_FIFO is refused, the
// /fifo row says so in its label and reports what it got (counter fifo = 0).
//
// The load, on Humanoid26: eight tasks on its eight chains — seven that run the whole time (a
// smooth sway of the head, both legs, the right hand and the base's turn, the canned wave on the
// right arm), a postural task on the left arm planned with OMPL (2 s budget) on the manager's
// planning worker, posted every 5 s, alternating between two postures; and an online addition
// every 100 ms: a short sway of the left hand posted from the benchmark thread (it runs 50 ms).
//
// Counters (the whole run): periods; missed (periods whose command was written after the period
// ended); worst_tick_us, worst_service_us (the service() in the period's slack), worst_wake_us
// (the latest wake-up), worst_period_us and p999_period_us (the time between two wake-ups);
// plans (postural runs that completed), additions (online additions that completed), fifo.
// The check: the loop did not trip its watchdog, every plan posted completed but the last, and
// the additions completed; otherwise the run fails.
//
// The floor, BM_PlatformFloor/fifo: a thread that does nothing but the same absolute 1 ms sleep
// under SCHED_FIFO priority 80 with locked memory, for as long: what the machine itself allows (a
// wake-up more than a period late is a missed deadline there too). There is no peer loop:
// ros2_control's controller manager, the comparable one, is not packaged for Debian 12.
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/exec/control_loop.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/task/canned.hpp>
#include <taskmatrix/task/postural.hpp>

#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

using namespace taskmatrix;
using R = robots::Humanoid26;

namespace {

const RobotModel<R>& model() { return bench::model<R>(); }

// Sways every joint of its chains about where it started, 0.05 rad (less for a slow joint) at
// 0.5 Hz (the base: turns back and forth); `seconds` > 0 ends it then.
class Sway final : public Task<R> {
public:
  Sway(std::string name, std::string chains)
      : Task<R>(std::move(name), TaskClass::procedural, std::move(chains), schema()) {}
  static ParameterSchema schema() {
    ParameterSchema s;
    s.add({"seconds", ParameterType::floating, ParameterValue(0.0)});
    return s;
  }
  class Run final : public TaskRun<R> {
  public:
    Run(const RobotModel<R>& m, double seconds) : from_(m.constant(0)), seconds_(seconds) {}
    StepResult start(TaskContext<R>& context, Outbox&) override {
      from_ = context.robot.position;
      began_ = context.time;
      return StepResult::running();
    }
    StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox&) override {
      const double t = context.time - began_;
      const double w = 2 * M_PI * 0.5;
      context.granted.for_each([&](ChainId id) {
        const auto& chain = context.model.chains[id];
        for (int joint : chain.joints) {  // at most half the joint's speed limit, inside its limits
          const auto& m = context.model;
          const double amplitude = std::min(0.05, 0.5 * static_cast<double>(m.max_velocity(joint)) / w);
          const double q = std::clamp(static_cast<double>(from_(joint)) + amplitude * std::sin(w * t),
                                      static_cast<double>(m.lower(joint)), static_cast<double>(m.upper(joint)));
          command.set(joint, q, amplitude * w * std::cos(w * t));
        }
        if (chain.base) command.set_base(BaseVelocity{0, 0, 0.1 * std::sin(w * t)});
      });
      return seconds_ > 0 && t >= seconds_ ? StepResult::completed() : StepResult::running();
    }

  private:
    JointVector<R> from_;
    double seconds_, began_ = 0;
  };
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& m, const Parameters& p) const override {
    return std::make_unique<Run>(m, p.number("seconds"));
  }
};

double seconds_to_run() {
  const char* text = std::getenv("TASKMATRIX_CONTROL_LOOP_SECONDS");
  const double s = text ? std::atof(text) : 60.0;
  return s > 0 ? s : 60.0;
}

// The left arm's part of a posture file.
Posture<R> left_arm(const Posture<R>& posture, const std::string& name) {
  const auto& m = model();
  Posture<R> out;
  out.name = name;
  out.chains = ChainSet::of(m.chains.at("leftarm"));
  out.joints = m.chains[m.chains.at("leftarm")].joints;
  out.position = posture.position;
  return out;
}

void BM_ControlLoop(benchmark::State& state, bool fifo) {
  const auto& m = model();
  const std::string postures = io::robots_directory() + "/humanoid26/postures/";
  const Posture<R> rest = io::read_posture(m, postures + "rest.xml");
  RobotState<R> initial(m);
  rest.apply_to(initial.position);
  io::read_posture(m, postures + "wave-posture.xml").apply_to(initial.position);
  KinematicSimulator<R> sim(m, 0.001, initial);
  SimulatedRobot<KinematicSimulator<R>> robot(sim);
  WorldState world;
  ControlLoopOptions options;
  options.realtime = fifo;
  options.max_state_age = 0.050;  // a plan's admission must never starve the loop this long

  planning::PlannerOptions planner_options;
  planner_options.time_budget = 2.0;
  auto planner = std::make_shared<planning::PlanningSkill<R>>(m, installed_robot("humanoid26"), planner_options);
  std::shared_ptr<const Task<R>> ready[2] = {
      std::make_shared<PosturalTask<R>>("left-ready", "leftarm",
                                        mirror_posture(m, io::read_posture(m, postures + "wave-posture.xml")), planner),
      std::make_shared<PosturalTask<R>>("left-rest", "leftarm", left_arm(rest, "left-rest"), planner)};
  auto wave = std::make_shared<CannedTask<R>>("wave",
                                              std::make_shared<const TrajectorySet<R>>(io::read_trajectory_set(
                                                  m, io::robots_directory() + "/humanoid26/motions/wave.xml")),
                                              true, "rightarm");
  auto hand = std::make_shared<Sway>("left-hand", "lefthand");

  const double seconds = seconds_to_run();
  ControlLoopStats stats;
  int plans_posted = 0, plans_done = 0, additions_posted = 0, additions_done = 0;
  std::string label, trouble;
  for (auto _ : state) {
    ControlLoop<R, SimulatedRobot<KinematicSimulator<R>>> loop(m, robot, world, options);
    auto& manager = loop.manager();
    std::vector<TaskId> always, plans, additions;
    for (const char* chains : {"head", "rightleg", "leftleg", "righthand", "base"})
      always.push_back(manager.post(std::make_shared<Sway>(std::string("sway-") + chains, chains)));
    Parameters waving;
    waving.set("duration", seconds + 10);
    waving.set("period", 1.0);
    always.push_back(manager.post(wave, waving));
    loop.start();
    label = loop.realtime();
    const auto began = std::chrono::steady_clock::now();
    Parameters brief;
    brief.set("seconds", 0.05);
    for (int k = 1;; ++k) {  // every 100 ms: an online addition; every 5 s: a plan
      const auto at = began + std::chrono::milliseconds(100 * k);
      if (std::chrono::duration<double>(at - began).count() > seconds) break;
      std::this_thread::sleep_until(at);
      if (k % 50 == 1) plans.push_back(manager.post(ready[plans.size() % 2]));
      additions.push_back(manager.post(hand, brief));
    }
    loop.stop();
    stats = loop.stats();
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count());
    if (loop.tripped()) trouble = "the watchdog tripped: " + loop.watchdog();
    plans_posted = static_cast<int>(plans.size());
    for (std::size_t i = 0; i < plans.size(); ++i) {
      const auto s = manager.status(plans[i]);
      if (s == TaskStatus::completed)
        ++plans_done;
      else if (i + 1 < plans.size() && trouble.empty())
        trouble = "plan " + std::to_string(i) + " ended " + status_name(s) + ": " + manager.reason(plans[i]);
    }
    additions_posted = static_cast<int>(additions.size());
    for (TaskId id : additions) additions_done += manager.status(id) == TaskStatus::completed ? 1 : 0;
    for (TaskId id : always)
      if (manager.status(id) != TaskStatus::running && trouble.empty())
        trouble = "a task that runs throughout ended: " + manager.reason(id);
  }
  if (additions_done < additions_posted - 2 && trouble.empty())
    trouble = "only " + std::to_string(additions_done) + " of " + std::to_string(additions_posted) +
              " online additions completed";
  if (!trouble.empty()) return bench::fail(state, trouble);
  state.SetLabel(label);
  state.counters["periods"] = static_cast<double>(stats.periods);
  state.counters["missed"] = static_cast<double>(stats.missed);
  state.counters["worst_tick_us"] = stats.worst_tick * 1e6;
  state.counters["worst_service_us"] = stats.worst_service * 1e6;
  state.counters["worst_wake_us"] = stats.worst_wake_late * 1e6;
  state.counters["worst_period_us"] = stats.worst_period * 1e6;
  state.counters["p999_period_us"] = stats.p999_period * 1e6;
  state.counters["plans"] = plans_done;
  state.counters["plans_posted"] = plans_posted;
  state.counters["additions"] = additions_done;
  state.counters["fifo"] = label.rfind("SCHED_FIFO", 0) == 0 ? 1 : 0;
}

// The platform's own floor (see the file's comment).
void BM_PlatformFloor(benchmark::State& state) {
  const double seconds = seconds_to_run();
  long missed = 0, periods = 0;
  double worst_wake = 0;
  taskmatrix::detail::IntervalHistogram histogram;  // the one ControlLoop::stats() reads
  bool fifo = false;
  for (auto _ : state) {
    std::thread sleeper([&] {
      sched_param param{};
      param.sched_priority = 80;
      fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
      const bool locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
      const long long period = 1000000;
      auto now = [] {
        timespec t{};
        clock_gettime(CLOCK_MONOTONIC, &t);
        return static_cast<long long>(t.tv_sec) * 1000000000LL + t.tv_nsec;
      };
      long long wake = now(), last = 0;
      const long long end = wake + static_cast<long long>(seconds * 1e9);
      while (wake < end) {
        wake += period;
        timespec at{static_cast<time_t>(wake / 1000000000LL), static_cast<long>(wake % 1000000000LL)};
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {}
        const long long woke = now();
        ++periods;
        if (woke > wake + period) ++missed;
        worst_wake = std::max(worst_wake, static_cast<double>(woke - wake) * 1e-9);
        if (last != 0) histogram.add(woke - last);
        last = woke;
      }
      if (locked) munlockall();
    });
    sleeper.join();
    state.SetIterationTime(seconds);
  }
  state.SetLabel(fifo ? "SCHED_FIFO priority 80" : "SCHED_FIFO refused");
  state.counters["periods"] = static_cast<double>(periods);
  state.counters["missed"] = static_cast<double>(missed);
  state.counters["worst_wake_us"] = worst_wake * 1e6;
  state.counters["worst_period_us"] = histogram.worst() * 1e6;
  state.counters["p999_period_us"] = histogram.quantile(0.999) * 1e6;
  state.counters["fifo"] = fifo ? 1 : 0;
}

}  // namespace

BENCHMARK(BM_PlatformFloor)->Name("BM_PlatformFloor/fifo")->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_ControlLoop, fifo, true)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_ControlLoop, normal, false)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

TASKMATRIX_BENCHMARK_MAIN()
