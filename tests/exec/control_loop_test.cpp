// The ControlLoop (issue 15): the manager run against a robot interface on its own thread at a
// fixed period, paced by the clock; its watchdog, which stops every task and holds when the
// measured state goes stale, a read fails or a write fails. Under ThreadSanitizer too.
#include "../test_robots.hpp"

#include <taskmatrix/exec/control_loop.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/task/canned.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <utility>

using namespace taskmatrix;
using Arm = test::DualArm;

namespace {

RobotState<Arm> ready_to_wave() {
  RobotState<Arm> state(test::model<Arm>());
  state.position = test::posture_vector<Arm>("rest.xml");
  test::posture<Arm>("wave-posture.xml").apply_to(state.position);
  return state;
}

std::shared_ptr<CannedTask<Arm>> waving() {
  return std::make_shared<CannedTask<Arm>>(
      "wave",
      std::make_shared<const TrajectorySet<Arm>>(
          io::read_trajectory_set(test::model<Arm>(), io::robots_directory() + "/dualarm/motions/wave.xml")),
      true, "rightarm");
}

Parameters wave_for(double seconds) {
  Parameters p;
  p.set("duration", seconds);
  p.set("period", 1.0);
  return p;
}

// A driver that goes wrong after `good` periods: its state stops coming (stale: the stamp stays,
// or lost: read() fails), or its writes fail.
enum class Breaks { never, stale, lost, write };
class FlakyDriver {
public:
  FlakyDriver(KinematicSimulator<Arm>& sim, Breaks breaks, int good) : robot_(sim), breaks_(breaks), good_(good) {}
  double period() const noexcept { return robot_.period(); }
  bool read(RobotState<Arm>& state, double& stamp) {
    if (broken() && breaks_ == Breaks::lost) return false;
    if (broken() && breaks_ == Breaks::stale) {
      state = robot_.simulator().state();
      stamp = last_;
      return true;
    }
    robot_.read(state, stamp);
    last_ = stamp;
    return true;
  }
  bool write(const RobotCommand<Arm>& command) {
    ++writes;
    if (broken() && breaks_ == Breaks::write) return false;
    return robot_.write(command);
  }
  std::atomic<int> writes{0};

private:
  bool broken() const noexcept { return breaks_ != Breaks::never && writes >= good_; }
  SimulatedRobot<KinematicSimulator<Arm>> robot_;
  Breaks breaks_;
  int good_;
  double last_ = 0;
};

static_assert(is_robot_interface<SimulatedRobot<KinematicSimulator<Arm>>, Arm>::value);
static_assert(is_robot_interface<FlakyDriver, Arm>::value);
static_assert(!is_robot_interface<KinematicSimulator<Arm>, Arm>::value);

}  // namespace

TEST_CASE("the control loop runs the manager on its own thread at the robot's period", "[exec][loop]") {
  const auto& m = test::model<Arm>();
  KinematicSimulator<Arm> sim(m, 0.002, ready_to_wave());
  SimulatedRobot<KinematicSimulator<Arm>> robot(sim);
  WorldState world;
  ControlLoopOptions options;
  options.max_state_age = 0.050;  // this machine stalls a real-time thread for milliseconds now and then
  ControlLoop<Arm, SimulatedRobot<KinematicSimulator<Arm>>> loop(m, robot, world, options);
  CHECK(loop.period() == 0.002);
  const JointVector<Arm> before = sim.state().position;  // the loop's own once it starts
  loop.start();
  const TaskId id = loop.manager().post(waving(), wave_for(30.0));  // from this thread, while it runs
  INFO(loop.realtime());
  CHECK_FALSE(loop.realtime().empty());
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  loop.stop();
  const ControlLoopStats stats = loop.stats();
  INFO("periods " << stats.periods << ", missed " << stats.missed << ", worst period " << stats.worst_period * 1e3
                  << " ms, p99.9 " << stats.p999_period * 1e3 << " ms, worst tick " << stats.worst_tick * 1e6 << " us");
  CHECK(stats.periods >= 200);  // 300 in 0.6 s at 2 ms; a loaded machine may lose some
  CHECK(stats.periods <= 310);  // but it never runs faster than its period
  CHECK(stats.mean_period == Approx(0.002).epsilon(0.2));
  CHECK(stats.p999_period >= 0.0015);
  CHECK(stats.worst_period >= stats.p999_period);
  CHECK(loop.manager().status(id) == TaskStatus::running);
  CHECK_FALSE(loop.tripped());
  double moved = 0;
  for (int joint : m.chains[m.chains.at("rightarm")].joints)
    moved = std::max(moved, std::abs(sim.state().position(joint) - before(joint)));
  CHECK(moved > 0.01);  // the wave ran on the simulated robot
  CHECK(sim.time() == Approx(stats.periods * 0.002));

  // Restarted, the manager's clock goes on from where it stopped: the wave keeps its timing and
  // the manager sees no jump back in time.
  const double stopped_at = loop.manager().now();
  loop.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  loop.stop();
  CHECK(loop.manager().now() > stopped_at);
  CHECK(loop.manager().period_fault().empty());
  CHECK(loop.manager().status(id) == TaskStatus::running);
}

TEST_CASE("the watchdog stops every task and holds when the robot's state or command fails", "[exec][loop]") {
  const auto& m = test::model<Arm>();
  for (const Breaks breaks : {Breaks::stale, Breaks::lost, Breaks::write}) {
    DYNAMIC_SECTION("breaks: " << static_cast<int>(breaks)) {
      KinematicSimulator<Arm> sim(m, 0.002, ready_to_wave());
      FlakyDriver driver(sim, breaks, 100);
      WorldState world;
      ControlLoopOptions options;
      options.max_state_age = 0.030;  // well above this machine's worst stall (about 6 ms)
      ControlLoop<Arm, FlakyDriver> loop(m, driver, world, options);
      const TaskId id = loop.manager().post(waving(), wave_for(30.0));
      loop.start();
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
      while (!loop.tripped() && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      REQUIRE(loop.tripped());
      const int at_trip = driver.writes;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const RobotCommand<Arm> held = loop.command();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const RobotCommand<Arm> later = loop.command();
      loop.stop();
      INFO(loop.watchdog());
      if (breaks == Breaks::stale) CHECK_THAT(loop.watchdog(), Catch::Contains("ms old"));
      if (breaks == Breaks::lost) CHECK_THAT(loop.watchdog(), Catch::Contains("gave no state"));
      if (breaks == Breaks::write) CHECK_THAT(loop.watchdog(), Catch::Contains("could not be written"));
      CHECK_THAT(loop.watchdog(), Catch::Contains("every task stopped"));
      CHECK(loop.manager().status(id) == TaskStatus::force_quit);
      CHECK(loop.manager().running() == 0);
      CHECK(held.position == later.position);  // holding still
      // It tripped soon after the driver broke: within the state's age limit and a few periods.
      CHECK(at_trip < 100 + 20);
    }
  }
}

namespace {
// A task on the head that moves nothing and, in its `at`-th step, sleeps `hang` s: a step that hangs.
class Hanging final : public Task<Arm> {
public:
  Hanging(double hang, int at)
      : Task<Arm>("stuck", TaskClass::procedural, "head", ParameterSchema{}), hang_(hang), at_(at) {}
  std::unique_ptr<TaskRun<Arm>> instantiate(const RobotModel<Arm>&, const Parameters&) const override {
    return std::make_unique<Run>(hang_, at_);
  }

private:
  class Run final : public TaskRun<Arm> {
  public:
    Run(double hang, int at) : hang_(hang), at_(at) {}
    StepResult step(TaskContext<Arm>&, GuardedCommand<Arm>&, Outbox&) override {
      if (++steps_ == at_) std::this_thread::sleep_for(std::chrono::duration<double>(hang_));
      return StepResult::running();
    }

  private:
    double hang_;
    int at_, steps_ = 0;
  };
  double hang_;
  int at_;
};

// A simulated robot that keeps the last command written to it, for the test's thread to look at.
class WatchedRobot {
public:
  explicit WatchedRobot(KinematicSimulator<Arm>& sim) : robot_(sim) {}
  double period() const noexcept { return robot_.period(); }
  bool read(RobotState<Arm>& state, double& stamp) { return robot_.read(state, stamp); }
  bool write(const RobotCommand<Arm>& command) {
    robot_.write(command);
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = command.position;
    ++writes_;
    return true;
  }
  // (writes so far, the last written set-points)
  std::pair<long, JointVector<Arm>> written() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return {writes_, last_};
  }

private:
  SimulatedRobot<KinematicSimulator<Arm>> robot_;
  mutable std::mutex mutex_;
  JointVector<Arm> last_;
  long writes_ = 0;
};
}  // namespace

TEST_CASE("a step that hangs: the supervisor holds the robot every period, and every task ends when it returns",
          "[exec][loop][supervisor]") {
  const auto& m = test::model<Arm>();
  KinematicSimulator<Arm> sim(m, 0.002, ready_to_wave());
  WatchedRobot robot(sim);
  WorldState world;
  ControlLoopOptions options;
  options.max_busy = 0.030;
  options.max_state_age = 0.050;
  ControlLoop<Arm, WatchedRobot> loop(m, robot, world, options);
  const TaskId wave = loop.manager().post(waving(), wave_for(30.0));
  const TaskId stuck = loop.manager().post(std::make_shared<Hanging>(0.5, 100));  // hangs 0.5 s, 0.2 s in
  loop.start();
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!loop.tripped() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  REQUIRE(loop.tripped());
  const auto [at_trip, held] = robot.written();
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // the step still hangs
  const auto [later, still] = robot.written();
  CHECK(loop.manager().status(stuck) == TaskStatus::running);   // it is still in its step
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // it has returned
  const auto [after, last] = robot.written();
  loop.stop();
  INFO(loop.watchdog());
  CHECK_THAT(loop.watchdog(), Catch::Contains("task 'stuck'") && Catch::Contains("in its step()") &&
                                  Catch::Contains("the supervisor holds the robot"));
  // Commands kept coming during the hang (a 2 ms period: 75 in 150 ms), all the same set-points.
  CHECK(later - at_trip >= 30);
  CHECK(held == still);
  CHECK(still == last);
  CHECK(after > later);
  CHECK(loop.stats().supervised >= 30);
  // When the step returned the loop ended it (over its budget) and stopped the wave.
  CHECK(loop.manager().status(stuck) == TaskStatus::failed);
  CHECK_THAT(loop.manager().reason(stuck), Catch::Contains("its step took"));
  CHECK(loop.manager().status(wave) == TaskStatus::force_quit);
  CHECK(loop.manager().running() == 0);
}
