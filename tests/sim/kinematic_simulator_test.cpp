// The kinematic simulator: set-points reached without leaving position, velocity or acceleration
// limits; the base moved by commanded velocity within its limits.
#include "../test_robots.hpp"

#include <taskmatrix/condition/postural.hpp>
#include <taskmatrix/runtime_robot.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace taskmatrix;

TEMPLATE_TEST_CASE("joints reach their set-points within every limit", "[sim]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const double dt = 0.001;
  KinematicSimulator<TestType> sim(m, dt);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    auto command = sim.hold();
    command.position = test::random_configuration(m, rng);
    double worst_velocity = 0, worst_acceleration = 0;
    for (int step = 0; step < 6000; ++step) {
      sim.step(command);
      const auto& s = sim.state();
      for (int i = 0; i < m.dof(); ++i) {
        REQUIRE(s.position(i) >= m.lower(i));
        REQUIRE(s.position(i) <= m.upper(i));
        worst_velocity = std::max(worst_velocity, std::abs(s.velocity(i)) / m.max_velocity(i));
        worst_acceleration = std::max(worst_acceleration, std::abs(s.acceleration(i)) / m.max_acceleration(i));
      }
    }
    CHECK(worst_velocity <= 1.0 + 1e-9);
    CHECK(worst_acceleration <= 1.0 + 1e-9);
    CHECK(worst_velocity > 0.5);  // it did move, near its limit
    const auto& s = sim.state();
    for (int i = 0; i < m.dof(); ++i) {
      CHECK(s.position(i) == Approx(command.position(i)).margin(1e-9));
      CHECK(s.velocity(i) == Approx(0).margin(1e-9));
    }
  }
}

TEMPLATE_TEST_CASE("set-points beyond the limits stop at the limit", "[sim]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  KinematicSimulator<TestType> sim(m, 0.002);
  auto command = sim.hold();
  command.position = m.upper + m.constant(10);
  for (int step = 0; step < 10000; ++step) sim.step(command);
  for (int i = 0; i < m.dof(); ++i) CHECK(sim.state().position(i) == Approx(m.upper(i)));
}

TEMPLATE_TEST_CASE("the base follows commanded velocity, capped by its limits", "[sim]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const double dt = 0.01;
  KinematicSimulator<TestType> sim(m, dt);
  auto command = sim.hold();
  command.base_velocity = {10.0, 0.0, 0.0};                  // far beyond the limit
  for (int step = 0; step < 100; ++step) sim.step(command);  // one second
  CHECK(sim.state().base.x == Approx(m.base.max_linear_velocity).epsilon(1e-9));
  CHECK(sim.state().base.y == Approx(0).margin(1e-12));
  CHECK(sim.time() == Approx(1.0));

  SECTION("a constant forward speed and turn rate drive a circle") {
    const double v = 0.5 * m.base.max_linear_velocity, w = 0.5 * m.base.max_angular_velocity;
    command.base_velocity = {v, 0.0, w};
    const auto start = sim.state().base;
    const int steps = static_cast<int>(std::round(2 * M_PI / w / dt));
    for (int step = 0; step < steps; ++step) sim.step(command);
    const double travelled = steps * dt * w;  // close to 2 pi
    const double radius = v / w;
    // After a full turn the base is back where it started (up to the last partial step).
    CHECK(std::hypot(sim.state().base.x - start.x, sim.state().base.y - start.y) <=
          radius * std::abs(2 * M_PI - travelled) + 1e-9);
  }
}

TEST_CASE("replaying a posture change makes the postural condition true", "[sim][condition]") {
  using test::Humanoid26;
  const auto& m = test::model<Humanoid26>();
  const auto wave = test::posture<Humanoid26>("wave-posture.xml");
  const auto ready = postural_condition<Humanoid26>("ready-to-wave", wave);
  KinematicSimulator<Humanoid26> sim(m, 0.001);
  const WorldState world;
  auto command = sim.hold();
  wave.apply_to(command.position);
  CHECK_FALSE(ready.holds({m, sim.state(), world}));
  double became_true = -1;
  for (int step = 0; step < 10000 && became_true < 0; ++step) {
    sim.step(command);
    if (ready.holds({m, sim.state(), world})) became_true = sim.time();
  }
  REQUIRE(became_true > 0);
  CHECK(became_true < 5.0);
}

TEST_CASE("a command of the wrong size is refused, and an unset feed-forward means none", "[sim]") {
  using test::Humanoid26;
  const auto& m = test::model<Humanoid26>();
  KinematicSimulator<Humanoid26> sim(m, 0.001);
  RobotCommand<Humanoid26> command;  // fixed size: set-points and feed-forward start at zero
  CHECK(command.velocity.isZero());
  command.position(m.joint_index("r_elbow")) = -0.5;
  for (int i = 0; i < 2000; ++i) sim.step(command);
  CHECK(sim.state().position(m.joint_index("r_elbow")) == Approx(-0.5));

  const auto h1_like = io::load_robot_model<RuntimeRobot>(io::robots_directory() + "/dualarm/dualarm.chains.xml");
  KinematicSimulator<RuntimeRobot> runtime(h1_like, 0.001);
  RobotCommand<RuntimeRobot> empty;  // run-time robot: empty vectors
  CHECK_THROWS_WITH(runtime.step(empty), Catch::Contains("start from hold()"));
  auto held = runtime.hold();
  held.velocity.resize(0);  // no feed-forward given
  CHECK_NOTHROW(runtime.step(held));
}
