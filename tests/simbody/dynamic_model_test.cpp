// The Simbody model is built from the same description as the kinematics, and agrees with it.
#include "../test_robots.hpp"

#include <taskmatrix/simbody/dynamic_model.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace taskmatrix;

TEMPLATE_TEST_CASE("forward kinematics of the Eigen policy agrees with Simbody to 1e-9", "[simbody][kinematics]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  typename TestType::dynamics_policy dynamics(m);
  KinematicsData<TestType> data(m);
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> plane(-3.0, 3.0), heading(-M_PI, M_PI);
  double worst_position = 0, worst_rotation = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const JointVector<TestType> q = test::random_configuration(m, rng);
    const BasePose base{plane(rng), plane(rng), heading(rng)};
    TestType::kinematics_policy::forward(m, data, q, base);
    dynamics.set_positions(q, base);
    for (int l = 0; l < static_cast<int>(m.description.links.size()); ++l) {
      const Eigen::Isometry3d simbody = dynamics.link_pose(l);
      const Eigen::Isometry3d& eigen = data.link_pose[static_cast<std::size_t>(l)];
      worst_position = std::max(worst_position, (simbody.translation() - eigen.translation()).norm());
      worst_rotation = std::max(worst_rotation, (simbody.linear() - eigen.linear()).cwiseAbs().maxCoeff());
    }
  }
  INFO("worst position error " << worst_position << " m, worst rotation entry error " << worst_rotation);
  CHECK(worst_position < 1e-9);
  CHECK(worst_rotation < 1e-9);
}

TEMPLATE_TEST_CASE("the Simbody model carries the description's masses", "[simbody]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  simbody::DynamicModel<TestType> dynamics(m);
  CHECK(dynamics.total_mass() == Approx(m.description.total_mass()).epsilon(1e-12));
  // Links joined by fixed joints are one body: one body per moving joint, plus the base.
  CHECK(dynamics.body_count() == m.dof() + 1);
}

TEST_CASE("a free-falling arm in Simbody conserves energy (the inertias are physical)", "[simbody]") {
  using test::Humanoid26;
  const auto& m = test::model<Humanoid26>();
  simbody::DynamicModel<Humanoid26> dynamics(m);
  RobotState<Humanoid26> state(m);
  state.position(m.joint_index("r_shoulder_pitch")) = -1.2;
  state.position(m.joint_index("r_elbow")) = -0.8;
  dynamics.set_state(state);
  auto& system = dynamics.system();
  system.realize(dynamics.state(), SimTK::Stage::Dynamics);
  const double energy0 = system.calcEnergy(dynamics.state());
  SimTK::RungeKuttaMersonIntegrator integrator(system);
  integrator.setAccuracy(1e-8);
  SimTK::TimeStepper stepper(system, integrator);
  stepper.initialize(dynamics.state());
  stepper.stepTo(0.5);
  const SimTK::State& end = integrator.getState();
  system.realize(end, SimTK::Stage::Dynamics);
  const double energy1 = system.calcEnergy(end);
  CHECK(energy1 == Approx(energy0).margin(1e-4 * std::abs(energy0) + 1e-6));
  // And the arm did swing under gravity.
  CHECK(std::abs(dynamics.joint_body(m.joint_index("r_shoulder_pitch")).getOneQ(end, 0) + 1.2) > 0.05);
}
