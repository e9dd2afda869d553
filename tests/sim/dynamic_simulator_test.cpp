// The dynamic simulator (Simbody multibody system, Simbody integrator, computed-torque control)
// and the tracking skill in both modes: a wave is followed within a stated error bound.
#include "../test_robots.hpp"

#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/motion/retiming.hpp>
#include <taskmatrix/sim/dynamic_simulator.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/skill/tracking.hpp>

#include <catch2/catch.hpp>

using namespace taskmatrix;

namespace {
template <class R>
RobotState<R> at_posture(const Posture<R>& posture, RobotState<R> state) {
  posture.apply_to(state.position);
  return state;
}
}  // namespace

TEMPLATE_TEST_CASE("the dynamic simulator holds a posture against gravity", "[sim][dynamic][simbody]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const auto start = at_posture(test::posture<TestType>("wave-posture.xml"), RobotState<TestType>(m));
  DynamicSimulator<TestType> sim(m, 0.001, start);
  const auto command = sim.hold();
  for (int i = 0; i < 1000; ++i) sim.step(command);
  CHECK(sim.time() == Approx(1.0));
  const double drift = (sim.state().position - start.position).cwiseAbs().maxCoeff();
  INFO("largest drift " << drift << " rad");
  CHECK(drift < 1e-4);
  // Holding the raised arm takes real torque at the shoulder: gravity is in the model.
  CHECK(sim.torque().cwiseAbs().maxCoeff() > 1.0);

  // Knocked 0.05 rad off on every arm joint, the feedback brings it back (40 rad/s, critically damped).
  auto knocked = start;
  for (int joint : m.chains[m.chains.at("rightarm")].joints) knocked.position(joint) += 0.05;
  DynamicSimulator<TestType> recovering(m, 0.001, knocked);
  for (int i = 0; i < 500; ++i) recovering.step(command);
  const double left_over = (recovering.state().position - start.position).cwiseAbs().maxCoeff();
  INFO("error left after 0.5 s: " << left_over << " rad");
  CHECK(left_over < 1e-4);
  CHECK(left_over > 0);  // it was really simulated, not copied
}

TEMPLATE_TEST_CASE("a wave is tracked in dynamic and in kinematic mode within the error bound",
                   "[sim][tracking][simbody]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const auto wave =
      io::read_trajectory_set(m, io::robots_directory() + "/" + std::string(TestType::name) + "/motions/wave.xml");
  const auto start = at_posture(test::posture<TestType>("wave-posture.xml"), RobotState<TestType>(m));
  simbody::DynamicModel<TestType> inverse(m);
  // Retimed to the robot's limits, then with 25% headroom as a canned task would leave.
  const auto feasible =
      retime_to_limits(m, wave, start.position, inverse.inverse_dynamics_function()).motion.time_scaled(1.25);
  const double period = feasible.duration();
  const TrajectoryTracker<TestType> tracker(feasible, 0.0);

  // The wave starts moving while the arm is still: the first period is the transient, the second
  // is tracking, where the bound holds.
  DynamicSimulator<TestType> dynamic(m, 0.001, start);
  const double dynamic_error = track(dynamic, tracker, 3 * period, period);
  KinematicSimulator<TestType> kinematic(m, 0.001, start);
  const double kinematic_error = track(kinematic, tracker, 3 * period, period);
  INFO("period " << period << " s; worst error after the first period: dynamic " << dynamic_error << " rad, kinematic "
                 << kinematic_error << " rad");
  CHECK(dynamic_error < 2e-3);
  CHECK(kinematic_error < 1e-3);
  CHECK(dynamic.time() == Approx(3 * period).margin(1e-3));
  // It moved: the wave swings the elbow by 0.4 rad either way, and the state shows it.
  CHECK(dynamic.state().velocity.cwiseAbs().maxCoeff() + kinematic.state().velocity.cwiseAbs().maxCoeff() > 0.1);
}

TEST_CASE("torques are saturated at the effort limits", "[sim][dynamic][simbody]") {
  using test::Humanoid26;
  const auto& m = test::model<Humanoid26>();
  DynamicSimulator<Humanoid26> sim(m, 0.001, RobotState<Humanoid26>(m));
  auto command = sim.hold();
  command.position(m.joint_index("r_shoulder_pitch")) = -2.0;  // a big step: the controller asks for more than it may
  double peak = 0;
  for (int i = 0; i < 50; ++i) {
    sim.step(command);
    for (int j = 0; j < m.dof(); ++j) REQUIRE(std::abs(sim.torque()(j)) <= m.max_effort(j) + 1e-9);
    peak = std::max(peak, std::abs(sim.torque()(m.joint_index("r_shoulder_pitch"))));
  }
  CHECK(peak == Approx(m.max_effort(m.joint_index("r_shoulder_pitch"))));
}
