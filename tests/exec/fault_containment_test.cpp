// Fault containment: while the facing-and-waving demo runs (from robots/demos.matrix.xml), a task
// on the head misbehaves in every way a task can: it throws from start or step, commands NaN, a
// set-point past a joint limit or a velocity past its limit, overruns its step budget, or cannot
// be constructed; a plugin fails to load. Each time the manager ends the faulty task as failed
// with the reason, holds the head at its last safe set-point, releases it, and the demo's result
// is exactly what it is without the fault.
#include "../test_robots.hpp"
#include <taskmatrix/scenario/scenario.hpp>

#include <catch2/catch.hpp>

#include <chrono>
#include <thread>

using namespace taskmatrix;
using R = test::Humanoid26;

namespace {

enum class Fault { none, throw_start, throw_step, nan, past_limit, too_fast, overrun, unmakeable };

// A head task that turns the head slowly, then misbehaves at its 50th step as told.
class FaultyTask final : public Task<R> {
public:
  explicit FaultyTask(Fault fault)
      : Task<R>("faulty", TaskClass::procedural, "head", ParameterSchema{}), fault_(fault) {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>&, const Parameters&) const override {
    if (fault_ == Fault::unmakeable) throw ModelError("the faulty task's library could not make it");
    return std::make_unique<Run>(fault_);
  }

private:
  class Run final : public TaskRun<R> {
  public:
    explicit Run(Fault fault) : fault_(fault) {}
    StepResult start(TaskContext<R>&, Outbox&) override {
      if (fault_ == Fault::throw_start) throw std::runtime_error("start went wrong");
      return StepResult::running();
    }
    StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox&) override {
      const int pan = context.model.chains[context.model.chains.at("head")].joints.front();
      ++count_;
      double q = 0.001 * count_, v = 0.2;
      if (count_ == 50) {
        switch (fault_) {
          case Fault::throw_step:
            throw std::runtime_error("step went wrong");
          case Fault::nan:
            q = std::nan("");
            break;
          case Fault::past_limit:
            q = static_cast<double>(context.model.upper(pan)) + 0.5;
            break;
          case Fault::too_fast:
            v = 10 * static_cast<double>(context.model.max_velocity(pan));
            break;
          case Fault::overrun:
            std::this_thread::sleep_for(std::chrono::milliseconds(30));
            break;
          default:
            break;
        }
      }
      command.set(pan, q, v);
      return count_ < 400 ? StepResult::running() : StepResult::completed();
    }

  private:
    Fault fault_;
    int count_ = 0;
  };
  Fault fault_;
};

struct Outcome {
  TaskStatus demo = TaskStatus::unknown;
  double ended = 0;
  std::vector<std::pair<std::string, TaskStatus>> states;
  TaskStatus faulty = TaskStatus::unknown;
  std::string reason;
  double head_after = 0, head_at_fault = 0;
  bool head_released = false;
};

Outcome run_with(Fault fault) {
  const auto& m = test::model<R>();
  static const scenario::Library<R> lib(m, installed_robot(m.name));
  static const auto machine = lib.machine("facing-and-waving", installed_robots_directory() + "/demos.matrix.xml");
  RobotState<R> start(m);
  start.position = test::posture_vector<R>("rest.xml");
  KinematicSimulator<R> sim(m, 0.005, start);
  WorldState world;
  world.people.push_back({"alice", Eigen::Vector3d(2.0, 2.5, 1.7)});
  ManagerOptions options{64, 16384, sim.step_size()};
  options.step_budget = 0.010;  // 10 ms: far above what any of these steps takes, below the overrun
  ExecutionManager<R> manager(m, sim.state(), world, options);
  auto command = sim.hold();
  Parameters who;
  who.set("person", std::string("alice"));
  const auto demo = manager.request(machine, who);
  REQUIRE(demo);
  Outcome out;
  TaskId faulty = 0;
  const int pan = m.chains[m.chains.at("head")].joints.front();
  if (fault != Fault::none) {
    const auto a = manager.request(std::make_shared<FaultyTask>(fault));
    faulty = a.id;
    if (!a) {
      out.faulty = a.status;
      out.reason = a.reason;
    }
  }
  double before = 0;
  for (int i = 0; i < 20000 && !ended(manager.status(demo.id)); ++i) {
    manager.service();
    before = command.position(pan);
    manager.tick(sim.time(), command);
    if (faulty && ended(manager.status(faulty)) && out.reason.empty()) {
      out.faulty = manager.status(faulty);
      out.reason = manager.reason(faulty);
      out.head_at_fault = before;
      out.head_after = command.position(pan);
      out.head_released = manager.holder(m.chains.at("head")) == 0;
    }
    sim.step(command);
    world.people[0].position.y() = 2.5 - 0.25 * sim.time();
  }
  manager.service();
  out.demo = manager.status(demo.id);
  manager.log().for_each([&](const LogEntry& e) {
    if (e.event == LogEvent::ended && e.parent == demo.id) {
      out.states.emplace_back(e.name.str(), e.status);
      out.ended = e.time;
    }
  });
  if (faulty && out.reason.empty()) {
    out.faulty = manager.status(faulty);
    out.reason = manager.reason(faulty);
  }
  return out;
}

}  // namespace

TEST_CASE("a failing task is ended, its chains held safe and released, and the demo runs on unchanged",
          "[exec][faults]") {
  const Outcome clean = run_with(Fault::none);
  REQUIRE(clean.demo == TaskStatus::completed);
  struct Case {
    Fault fault;
    const char* reason;
  };
  for (const Case c : {Case{Fault::throw_start, "start threw: start went wrong"},
                       Case{Fault::throw_step, "step threw: step went wrong"},
                       Case{Fault::nan, "commanded joint 'neck_pan' a value that is not a number"},
                       Case{Fault::past_limit, "commanded joint 'neck_pan' to"},
                       Case{Fault::too_fast, "commanded joint 'neck_pan' a velocity of"},
                       Case{Fault::overrun, "over its budget of 10000 us"},
                       Case{Fault::unmakeable, "could not be prepared: the faulty task's library could not make it"}}) {
    const Outcome faulty = run_with(c.fault);
    INFO("fault " << static_cast<int>(c.fault) << ": " << faulty.reason);
    CHECK_THAT(faulty.reason, Catch::Contains(c.reason));
    CHECK((faulty.faulty == TaskStatus::failed || faulty.faulty == TaskStatus::refused));
    // The demo's result is unchanged: the same states ended the same way at the same time.
    CHECK(faulty.demo == clean.demo);
    CHECK(faulty.states == clean.states);
    CHECK(faulty.ended == Approx(clean.ended).margin(1e-9));
    if (c.fault != Fault::throw_start && c.fault != Fault::unmakeable) {
      // Brought to rest from where it was last safely told to be (a period's braking move at most),
      // not where the fault would have sent it; released.
      const int pan = test::model<R>().chains[test::model<R>().chains.at("head")].joints.front();
      CHECK(std::abs(faulty.head_after - faulty.head_at_fault) <=
            1.05 * test::model<R>().max_velocity(pan) * 0.005 + 1e-12);
      CHECK(faulty.head_released);
    }
  }
}

TEST_CASE("a plugin that cannot be loaded is refused with the reason, and the matrix is unchanged",
          "[exec][faults][plugin]") {
  const auto& m = test::model<R>();
  TaskMatrix<R> matrix(m);
  io::MatrixContext<R> context(m, taskmatrix::installed_robot(m.name));
  io::add_builtin_procedures(context);
  io::load_matrix_string(matrix, "good",
                         "<tasks><procedural name=\"face\" library=\"facing.so\" kinematic-chain=\"base\"/></tasks>",
                         context);
  const auto before = matrix.snapshot();
  try {
    io::load_matrix_string(matrix, "bad.xml",
                           "<tasks>\n  <procedural name=\"broken\" library=\"/nonexistent/broken.so\" "
                           "kinematic-chain=\"head\"/>\n</tasks>",
                           context);
    FAIL("expected a LoadError");
  } catch (const LoadError& error) {
    CHECK(error.file() == "bad.xml");
    CHECK(error.line() == 2);
    CHECK_THAT(error.what(), Catch::Contains("/nonexistent/broken.so"));
  }
  CHECK(matrix.snapshot() == before);
}

namespace {
// Strays just past a limit, within what is clamped rather than refused.
class Overshoot final : public Task<R> {
public:
  Overshoot() : Task<R>("overshoot", TaskClass::procedural, "head", ParameterSchema{}) {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>&, const Parameters&) const override {
    return std::make_unique<Run>();
  }

private:
  class Run final : public TaskRun<R> {
    StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox&) override {
      const int pan = context.model.chains[context.model.chains.at("head")].joints.front();
      command.set(pan, static_cast<double>(context.model.upper(pan)) + 0.0005,
                  1.005 * static_cast<double>(context.model.max_velocity(pan)));
      return StepResult::running();
    }
  };
};
}  // namespace

// The robot at rest in the kinematic simulator at `period`, and a manager made from it.
struct FilterRig {
  explicit FilterRig(double period)
      : sim(test::model<R>(), period, rest()), manager(test::model<R>(), sim, world), command(sim.hold()) {}
  static RobotState<R> rest() {
    RobotState<R> start(test::model<R>());
    start.position = test::posture_vector<R>("rest.xml");
    return start;
  }
  KinematicSimulator<R> sim;
  WorldState world;
  ExecutionManager<R> manager;
  RobotCommand<R> command;
};

TEST_CASE("the safety filter clamps what leaves the manager to the limits, one period's move at a time",
          "[exec][faults][filter]") {
  const auto& m = test::model<R>();
  const double period = 0.005;
  FilterRig rig(period);
  auto& [sim, world, manager, command] = rig;
  const auto run = manager.request(std::make_shared<Overshoot>());
  REQUIRE(run);
  const int pan = m.chains[m.chains.at("head")].joints.front();
  const double most = 1.05 * m.max_velocity(pan) * period;  // what one period may move it
  double was = command.position(pan);
  int ticks = 0;
  for (; ticks < 2000 && command.position(pan) != m.upper(pan); ++ticks) {
    manager.tick(ticks * period, command);
    CHECK(std::abs(command.position(pan) - was) <= most + 1e-12);
    was = command.position(pan);
  }
  CHECK(manager.status(run.id) == TaskStatus::running);  // within tolerance: clamped, not ended
  CHECK(command.position(pan) == m.upper(pan));          // and there in the end
  CHECK(ticks > 1);                                      // not in one jump
  CHECK(command.velocity(pan) == m.max_velocity(pan));
  // Set-points nobody writes are brought inside the limits, and start towards them no faster than
  // the acceleration limit allows from rest, too.
  const int wrist = m.chains[m.chains.at("rightarm")].joints.back();
  const double wrist_was = command.position(wrist);
  command.position(wrist) = m.upper(wrist) + 1.0;
  manager.tick(ticks * period, command);
  CHECK(command.position(wrist) <= m.upper(wrist));
  CHECK(command.position(wrist) - wrist_was ==
        Approx(std::min(1.05 * m.max_velocity(wrist) * period, 1.05 * m.max_acceleration(wrist) * period * period)));
}

namespace {
// Commands the right elbow half a radian from where it stands, inside its limits, in one step.
class Jump final : public Task<R> {
public:
  Jump() : Task<R>("jump", TaskClass::procedural, "rightarm", ParameterSchema{}) {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& m, const Parameters&) const override {
    return std::make_unique<Run>(m.chains[m.chains.at("rightarm")].joints[3]);
  }

private:
  class Run final : public TaskRun<R> {
  public:
    explicit Run(int joint) : joint_(joint) {}
    StepResult start(TaskContext<R>& context, Outbox&) override {
      goal_ = static_cast<double>(context.robot.position(joint_)) - 0.5;
      return StepResult::running();
    }
    StepResult step(TaskContext<R>&, GuardedCommand<R>& command, Outbox&) override {
      command.set(joint_, goal_);
      return StepResult::running();
    }

  private:
    int joint_;
    double goal_ = 0;
  };
};
}  // namespace

TEST_CASE(
    "a jump within the limits reaches the robot as a ramp and a slew within the velocity and acceleration "
    "limits, without overshoot; stopped mid-way, it brakes",
    "[exec][faults][filter]") {
  const auto& m = test::model<R>();
  const double period = 0.002;
  FilterRig rig(period);
  auto& [sim, world, manager, command] = rig;
  const int elbow = m.chains[m.chains.at("rightarm")].joints[3];
  const double from = sim.state().position(elbow), goal = from - 0.5;
  REQUIRE(goal > m.lower(elbow));  // the jump is inside the limits
  const auto jump = manager.request(std::make_shared<Jump>());
  REQUIRE(jump);
  const double most = 1.05 * m.max_velocity(elbow) * period;                 // a period's move
  const double change = 1.05 * m.max_acceleration(elbow) * period * period;  // its change from the last
  double was = from, moved = 0, lowest = from, fastest_move = 0;
  int ticks = 0;
  const bool stop_midway = GENERATE(false, true);
  bool stopped = false;
  for (; ticks < 5000; ++ticks) {
    manager.tick(sim.time(), command);
    sim.step(command);
    const double move = command.position(elbow) - was;
    CHECK(std::abs(move) <= most + 1e-12);
    CHECK(std::abs(move - moved) <= change + 1e-12);
    lowest = std::min(lowest, static_cast<double>(command.position(elbow)));
    was = command.position(elbow);
    moved = move;
    fastest_move = std::max(fastest_move, std::abs(move));
    if (stop_midway && !stopped && ticks == 50) {  // 0.1 s in, well on its way: stop it there
      manager.force_quit(jump.id);
      stopped = true;
    }
    if (ticks > 10 && std::abs(move) < 1e-12 && std::abs(sim.state().position(elbow) - was) < 1e-12) break;
  }
  const double vmax = 1.05 * m.max_velocity(elbow), amax = 1.05 * m.max_acceleration(elbow);
  if (!stop_midway) {
    CHECK(sim.state().position(elbow) == Approx(goal));  // it gets there
    INFO("went past by " << goal - lowest);
    CHECK(lowest >= goal - 1e-6);  // without going past (but by rounding)
    // No faster than the limits allow: a ramp up, a slew at the velocity limit and a ramp down.
    const double fastest = 0.5 >= vmax * vmax / amax ? 0.5 / vmax + vmax / amax : 2 * std::sqrt(0.5 / amax);
    CHECK(ticks * period >= fastest - 2 * period);
    CHECK(ticks * period <= 1.2 * fastest + 0.05);  // and not much slower
  } else {
    INFO("fastest move " << fastest_move << " of " << most);
    REQUIRE(stopped);
    CHECK(manager.status(jump.id) == TaskStatus::force_quit);
    CHECK(lowest < from - 0.02);  // it was moving
    CHECK(lowest > goal);         // at rest before the goal: braked, not driven on
    CHECK(std::abs(moved) < 1e-12);
  }
}

namespace {
// Drives the right elbow down at its velocity limit, into its lower limit, where the set-point
// stops dead.
class IntoLimit final : public Task<R> {
public:
  explicit IntoLimit(double period)
      : Task<R>("into-limit", TaskClass::procedural, "rightarm", ParameterSchema{}), period_(period) {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& m, const Parameters&) const override {
    return std::make_unique<Run>(m.chains[m.chains.at("rightarm")].joints[3], period_);
  }

private:
  class Run final : public TaskRun<R> {
  public:
    Run(int joint, double period) : joint_(joint), period_(period) {}
    StepResult start(TaskContext<R>& context, Outbox&) override {
      from_ = static_cast<double>(context.robot.position(joint_));
      return StepResult::running();
    }
    StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox&) override {
      const auto& m = context.model;
      const double speed = static_cast<double>(m.max_velocity(joint_));
      ++steps_;
      command.set(joint_, std::max(static_cast<double>(m.lower(joint_)), from_ - speed * period_ * steps_));
      return StepResult::running();
    }

  private:
    int joint_;
    double period_, from_ = 0;
    int steps_ = 0;
  };
  double period_;
};

// Commands the base a step in velocity: forward, sideways and turning at once.
class Drive final : public Task<R> {
public:
  Drive() : Task<R>("drive", TaskClass::procedural, "base", ParameterSchema{}) {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>&, const Parameters&) const override {
    return std::make_unique<Run>();
  }

private:
  class Run final : public TaskRun<R> {
    StepResult step(TaskContext<R>&, GuardedCommand<R>& command, Outbox&) override {
      command.set_base(BaseVelocity{0.4, 0.1, 0.8});
      return StepResult::running();
    }
  };
};
}  // namespace

TEST_CASE("a set-point driven into a joint limit brakes ahead of it, at rest on the limit, never past it",
          "[exec][faults][filter]") {
  const auto& m = test::model<R>();
  const double period = 0.002;
  FilterRig rig(period);
  auto& [sim, world, manager, command] = rig;
  const int elbow = m.chains[m.chains.at("rightarm")].joints[3];
  const double lower = m.lower(elbow);
  REQUIRE(sim.state().position(elbow) - lower > 0.3);  // room to get up to speed on the way
  const auto run = manager.request(std::make_shared<IntoLimit>(period));
  REQUIRE(run);
  const double most = 1.05 * m.max_velocity(elbow) * period;
  const double change = 1.05 * m.max_acceleration(elbow) * period * period;
  double was = sim.state().position(elbow), moved = 0, fastest = 0;
  int ticks = 0, at_limit = 0;
  for (; ticks < 5000 && at_limit < 10; ++ticks) {
    manager.tick(sim.time(), command);
    sim.step(command);
    const double q = command.position(elbow), move = q - was;
    CHECK(q >= lower);
    CHECK(std::abs(move) <= most + 1e-12);
    CHECK(std::abs(move - moved) <= change + 1e-12);  // no stop dead at the limit either
    fastest = std::max(fastest, std::abs(move));
    was = q;
    moved = move;
    at_limit = q == lower ? at_limit + 1 : 0;
  }
  CHECK(manager.status(run.id) == TaskStatus::running);
  CHECK(at_limit == 10);         // it got there, and stays there
  CHECK(moved == 0);             // at rest
  CHECK(fastest >= 0.9 * most);  // it was going at its velocity limit on the way
}

TEST_CASE("the base's velocity changes no faster than its acceleration limits, starting and stopping",
          "[exec][faults][filter]") {
  RobotModel<R> m = test::model<R>();
  m.base.max_linear_acceleration = 0.5;   // m/s^2
  m.base.max_angular_acceleration = 1.0;  // rad/s^2
  const double period = 0.005;
  KinematicSimulator<R> sim(m, period, FilterRig::rest());
  WorldState world;
  ExecutionManager<R> manager(m, sim, world);
  auto command = sim.hold();
  const auto drive = manager.request(std::make_shared<Drive>());
  REQUIRE(drive);
  BaseVelocity was{};
  double worst_linear = 0, worst_turn = 0;
  auto tick = [&] {
    manager.tick(sim.time(), command);
    sim.step(command);
    const BaseVelocity& b = command.base_velocity;
    worst_linear = std::max(worst_linear, std::hypot(b.forward - was.forward, b.left - was.left) / period);
    worst_turn = std::max(worst_turn, std::abs(b.turn - was.turn) / period);
    was = b;
  };
  int ticks = 0;
  for (; ticks < 1000 && !(command.base_velocity.forward == 0.4 && command.base_velocity.turn == 0.8); ++ticks) tick();
  // A step to (0.4, 0.1) m/s takes hypot(0.4, 0.1) / 0.5 = 0.82 s; to 0.8 rad/s takes 0.8 s.
  CHECK(ticks * period == Approx(std::hypot(0.4, 0.1) / 0.5).margin(2 * period));
  CHECK(command.base_velocity.left == Approx(0.1));
  manager.force_quit(drive.id);
  int stopping = 0;
  for (; stopping < 1000 && !(command.base_velocity.forward == 0 && command.base_velocity.turn == 0); ++stopping)
    tick();
  CHECK(manager.status(drive.id) == TaskStatus::force_quit);
  CHECK(stopping * period == Approx(std::hypot(0.4, 0.1) / 0.5).margin(2 * period));  // it brakes, not stops dead
  CHECK(worst_linear <= 0.5 * (1 + 1e-9));
  CHECK(worst_turn <= 1.0 * (1 + 1e-9));
}
