// Planning off the control thread (issue 15): with planning workers, a postural task plans while
// another task runs, and the control loop, paced by the wall clock, keeps ticking every period;
// the planned task then completes. Without workers the same loop waits for the plan (the
// simulation mode), which shows the test can fail. A plan that comes back after its run was
// preempted is dropped; a reach plans its searches on the worker too; a manager destroyed while
// a worker plans waits for it. These run under ThreadSanitizer (scripts/long-checks.sh).
#include "../test_robots.hpp"

#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/task/canned.hpp>
#include <taskmatrix/task/postural.hpp>
#include <taskmatrix/task/reach.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>

using namespace taskmatrix;
using Robot = test::DualArm;
using Clock = std::chrono::steady_clock;

namespace {

// OMPL's planner (a 2 s budget), made to take at least `hold` s, as a hard problem would: the
// path is OMPL's, the delay only makes the plan long enough that a blocked loop cannot hide.
class SlowPlanner final : public MotionPlanningSkill<Robot> {
public:
  explicit SlowPlanner(double hold)
      : hold_(hold), skill_(test::model<Robot>(), installed_robot("dualarm"), options()) {}
  PlannedPath<Robot> plan(ChainSet chains, const JointVector<Robot>& start, const JointVector<Robot>& goal,
                          const BasePose& base, const WorldState& world) override {
    planning = true;
    const auto began = Clock::now();
    auto path = skill_.plan(chains, start, goal, base, world);
    std::this_thread::sleep_until(began + std::chrono::duration<double>(hold_));
    ++plans;
    planning = false;
    return path;
  }
  bool valid(const JointVector<Robot>& q, const BasePose& base, const WorldState& world, std::string* why) override {
    return skill_.valid(q, base, world, why);
  }
  std::atomic<bool> planning{false};  // a plan is in progress
  std::atomic<int> plans{0};          // plans finished

private:
  static planning::PlannerOptions options() {
    planning::PlannerOptions o;
    o.time_budget = 2.0;
    return o;
  }
  double hold_;
  planning::PlanningSkill<Robot> skill_;
};

std::shared_ptr<const TrajectorySet<Robot>> wave_motion() {
  return std::make_shared<const TrajectorySet<Robot>>(
      io::read_trajectory_set(test::model<Robot>(), io::robots_directory() + "/dualarm/motions/wave.xml"));
}

// At rest, the right arm where waving starts.
RobotState<Robot> at_rest() {
  RobotState<Robot> state(test::model<Robot>());
  state.position = test::posture_vector<Robot>("rest.xml");
  test::posture<Robot>("wave-posture.xml").apply_to(state.position);
  return state;
}

// A simulator, a world and a manager with `threads` planning workers, stepped at the wall
// clock's pace: one period every `period` s, the wake-up on an absolute clock.
struct WallClockLoop {
  explicit WallClockLoop(std::size_t threads, double period = 0.002)
      : sim(test::model<Robot>(), period, at_rest()),
        manager(test::model<Robot>(), sim, world, with(threads)),
        command(sim.hold()) {}
  static ManagerOptions with(std::size_t threads) {
    ManagerOptions options;
    options.planning_threads = threads;
    return options;
  }
  // Runs until `done()` or `limit` s of wall time; calls `each(gap)` after every period with the
  // wall time since the previous tick began.
  template <class Done, class Each>
  bool run(Done&& done, Each&& each, double limit) {
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sim.step_size()));
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit));
    auto wake = Clock::now();
    auto last = wake;
    while (Clock::now() < until) {
      if (done()) return true;
      wake += period;
      std::this_thread::sleep_until(wake);
      const auto now = Clock::now();
      manager.service();
      manager.tick(sim.time(), command);
      sim.step(command);
      each(std::chrono::duration<double>(now - last).count());
      last = now;
    }
    return done();
  }
  WorldState world;
  KinematicSimulator<Robot> sim;
  ExecutionManager<Robot> manager;
  RobotCommand<Robot> command;
};

}  // namespace

TEST_CASE("with a planning worker, a task waving keeps its commands coming every period while another plans",
          "[exec][async]") {
  const auto& m = test::model<Robot>();
  const double hold = 0.5;
  auto planner = std::make_shared<SlowPlanner>(hold);
  auto wave = std::make_shared<CannedTask<Robot>>("wave", wave_motion(), true, "rightarm");
  auto ready =
      std::make_shared<PosturalTask<Robot>>("get-ready", "leftarm", test::posture<Robot>("wave-posture.xml"), planner);
  const auto& right = m.chains[m.chains.at("rightarm")].joints;

  for (const std::size_t threads : {std::size_t{1}, std::size_t{0}}) {
    DYNAMIC_SECTION((threads ? "a worker plans" : "no worker: service() plans, and the loop waits")) {
      WallClockLoop loop(threads);
      Parameters waving;
      waving.set("duration", 30.0);
      waving.set("period", 1.0);
      const auto waved = loop.manager.request(wave, waving);
      REQUIRE(waved);
      loop.run([] { return false; }, [](double) {}, 0.1);  // waving
      const auto readied = loop.manager.request(ready);
      REQUIRE(readied);
      // Until it completes: the longest wait between two ticks; while the plan is out: the ticks,
      // and whether the waving arm's commands changed.
      double worst = 0;
      int ticks = 0;
      std::vector<double> lowest(right.size(), 1e9), highest(right.size(), -1e9);
      const bool done = loop.run([&] { return ended(loop.manager.status(readied.id)); },
                                 [&](double gap) {
                                   worst = std::max(worst, gap);
                                   if (!planner->planning) return;
                                   ++ticks;
                                   for (std::size_t k = 0; k < right.size(); ++k) {
                                     const double q = loop.command.position(right[k]);
                                     lowest[k] = std::min(lowest[k], q);
                                     highest[k] = std::max(highest[k], q);
                                   }
                                 },
                                 20.0);
      REQUIRE(done);
      CHECK(loop.manager.status(readied.id) == TaskStatus::completed);
      CHECK(loop.manager.status(waved.id) == TaskStatus::running);
      CHECK(planner->plans == 1);
      INFO("longest wait between ticks " << worst * 1e3 << " ms; " << ticks << " ticks while planning");
      if (threads > 0) {
        CHECK(worst < 0.1);                                    // a period is 2 ms; a blocked loop waits 500 ms
        CHECK(ticks > static_cast<int>(0.25 * hold / 0.002));  // the loop went on (about) at its pace
        double moved = 0;
        for (std::size_t k = 0; k < right.size(); ++k) moved = std::max(moved, highest[k] - lowest[k]);
        CHECK(moved > 0.05);  // and the waving arm kept moving
      } else {
        CHECK(worst > 0.9 * hold);  // the loop stood still until the plan was back
        CHECK(ticks == 0);
      }
    }
  }
}

TEST_CASE("a plan that comes back after its run was preempted is dropped, and its arm never moves", "[exec][async]") {
  const auto& m = test::model<Robot>();
  auto planner = std::make_shared<SlowPlanner>(0.3);
  auto ready =
      std::make_shared<PosturalTask<Robot>>("get-ready", "leftarm", test::posture<Robot>("wave-posture.xml"), planner);
  WallClockLoop loop(1);
  const auto left = m.chains.at("leftarm");
  const JointVector<Robot> before = loop.command.position;
  const auto readied = loop.manager.request(ready);
  REQUIRE(readied);
  REQUIRE(loop.run([&] { return planner->planning.load(); }, [](double) {}, 5.0));
  REQUIRE(loop.manager.preempt(readied.id));
  loop.run([] { return false; }, [](double) {}, 0.01);
  CHECK(loop.manager.status(readied.id) == TaskStatus::preempted);
  CHECK_FALSE(loop.manager.chains_in_use().contains(left));  // free at once, the plan still out
  CHECK(planner->planning);
  REQUIRE(loop.run([&] { return planner->plans == 1; }, [](double) {}, 5.0));
  loop.run([] { return false; }, [](double) {}, 0.2);  // the plan is taken back, and dropped
  CHECK(loop.manager.status(readied.id) == TaskStatus::preempted);
  CHECK(loop.manager.running() == 0);
  CHECK(loop.manager.idle());
  for (int joint : m.chains[left].joints) CHECK(loop.command.position(joint) == before(joint));
}

TEST_CASE("a reach searches and plans on the worker, and reaches", "[exec][async]") {
  const auto& m = test::model<Robot>();
  auto planner = std::make_shared<SlowPlanner>(0.0);
  auto reach = std::make_shared<ReachTask<Robot>>(planner);
  WallClockLoop loop(1);
  JointVector<Robot> q = test::posture_vector<Robot>("rest.xml");
  const auto& arm = m.chains[m.chains.at("rightarm")].joints;
  q(arm[0]) = -0.8;
  q(arm[3]) = -0.7;
  const Eigen::Vector3d point =
      link_pose(m, *m.description.find_link(m.chains[m.chains.at("rightarm")].tip_link), q, BasePose{}).translation();
  Parameters target;
  target.set("target", point);
  const auto reached = loop.manager.request(reach, target);
  REQUIRE(reached);
  REQUIRE(loop.run([&] { return ended(loop.manager.status(reached.id)); }, [](double) {}, 30.0));
  INFO(loop.manager.reason(reached.id));
  CHECK(loop.manager.status(reached.id) == TaskStatus::completed);
  const auto out = loop.manager.outputs(reached.id);
  CHECK((out.get<Eigen::Vector3d>("reached") - point).norm() < 0.01);
}

TEST_CASE("a manager destroyed while its worker plans waits for the plan, and nothing is left running",
          "[exec][async]") {
  auto planner = std::make_shared<SlowPlanner>(0.3);
  auto ready =
      std::make_shared<PosturalTask<Robot>>("get-ready", "leftarm", test::posture<Robot>("wave-posture.xml"), planner);
  const auto began = Clock::now();
  {
    WallClockLoop loop(2);
    REQUIRE(loop.manager.request(ready));
    REQUIRE(loop.run([&] { return planner->planning.load(); }, [](double) {}, 5.0));
  }
  CHECK_FALSE(planner->planning);
  CHECK(planner->plans == 1);
  CHECK(std::chrono::duration<double>(Clock::now() - began).count() >= 0.3);
}
