// The kinematics skill: Jacobians (Eigen and Simbody agree; they match finite differences) and
// inverse kinematics for position, pose and position-plus-approach goals, on every robot.
#include "../test_robots.hpp"

#include <taskmatrix/simbody/kinematics.hpp>
#include <taskmatrix/skill/inverse_kinematics.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace taskmatrix;

namespace {
template <class R>
bool ik_moves(const RobotModel<R>& m, ChainId chain, int joint) {
  const auto& joints = m.chains[chain].joints;
  return std::find(joints.begin(), joints.end(), joint) != joints.end();
}
}  // namespace

TEMPLATE_TEST_CASE("Eigen and Simbody kinematics policies agree to 1e-9 (poses and Jacobians)", "[kinematics][simbody]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  using Eigen = EigenKinematics<TestType>;
  using Simbody = simbody::SimbodyKinematics<TestType>;
  typename Eigen::Data eigen_data(m);
  typename Simbody::Data simbody_data(m);
  LinkJacobian<TestType> eigen_jacobian, simbody_jacobian;
  std::mt19937 rng(42);
  double worst_pose = 0, worst_jacobian = 0;
  const ::Eigen::Vector3d point(0.01, -0.02, 0.05);
  for (int trial = 0; trial < 50; ++trial) {
    const auto q = test::random_configuration(m, rng);
    const BasePose base{0.5, -0.3, 0.7};
    Eigen::forward(m, eigen_data, q, base);
    Simbody::forward(m, simbody_data, q, base);
    for (int l = 0; l < static_cast<int>(m.description.links.size()); ++l)
      worst_pose = std::max(
          worst_pose,
          (Eigen::frame(eigen_data, l).matrix() - Simbody::frame(simbody_data, l).matrix()).cwiseAbs().maxCoeff());
    for (const auto& chain : m.chains.chains()) {
      if (chain.tip_link.empty()) continue;
      const int link = *m.description.find_link(chain.tip_link);
      Eigen::jacobian(m, eigen_data, link, point, eigen_jacobian);
      Simbody::jacobian(m, simbody_data, link, point, simbody_jacobian);
      worst_jacobian = std::max(worst_jacobian, (eigen_jacobian - simbody_jacobian).cwiseAbs().maxCoeff());
      // One link alone, forward kinematics included: the same numbers.
      const auto eigen_pose = Eigen::pose_and_jacobian(m, eigen_data, link, point, q, base, eigen_jacobian);
      const auto simbody_pose = Simbody::pose_and_jacobian(m, simbody_data, link, point, q, base, simbody_jacobian);
      worst_pose = std::max(worst_pose, (eigen_pose.matrix() - simbody_pose.matrix()).cwiseAbs().maxCoeff());
      worst_pose =
          std::max(worst_pose,
                   (Eigen::pose(m, eigen_data, link, q, base).matrix() - simbody_pose.matrix()).cwiseAbs().maxCoeff());
      worst_jacobian = std::max(worst_jacobian, (eigen_jacobian - simbody_jacobian).cwiseAbs().maxCoeff());
    }
  }
  INFO("worst pose entry " << worst_pose << ", worst Jacobian entry " << worst_jacobian);
  CHECK(worst_pose < 1e-9);
  CHECK(worst_jacobian < 1e-9);
}

TEMPLATE_TEST_CASE("one link's pose alone equals its pose from the whole-body pass", "[kinematics]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  KinematicsData<TestType> data(m);
  std::mt19937 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const auto q = test::random_configuration(m, rng);
    const BasePose base{1.0, 2.0, -0.4};
    forward_kinematics(m, data, q, base);
    for (int l = 0; l < static_cast<int>(m.description.links.size()); ++l)
      CHECK((link_pose(m, l, q, base).matrix() - data.link_pose[static_cast<std::size_t>(l)].matrix())
                .cwiseAbs()
                .maxCoeff() < 1e-12);
  }
}

TEMPLATE_TEST_CASE("the Jacobian is the derivative of forward kinematics", "[kinematics]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  KinematicsData<TestType> data(m), plus(m), minus(m);
  LinkJacobian<TestType> jacobian;
  std::mt19937 rng(8);
  const auto q = test::random_configuration(m, rng);
  const int link = *m.description.find_link(m.chains[m.chains.at("rightarm")].tip_link);
  const Eigen::Vector3d point(0.0, 0.0, -0.05);
  forward_kinematics(m, data, q, BasePose{});
  link_jacobian(m, data, link, point, jacobian);
  const double h = 1e-6;
  for (int i = 0; i < m.dof(); ++i) {
    auto qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    forward_kinematics(m, plus, qp, BasePose{});
    forward_kinematics(m, minus, qm, BasePose{});
    const Eigen::Vector3d velocity = (plus.link_pose[static_cast<std::size_t>(link)] * point -
                                      minus.link_pose[static_cast<std::size_t>(link)] * point) /
                                     (2 * h);
    const Eigen::Matrix3d dR = (plus.link_pose[static_cast<std::size_t>(link)].linear() -
                                minus.link_pose[static_cast<std::size_t>(link)].linear()) /
                               (2 * h);
    const Eigen::Matrix3d omega_hat = dR * data.link_pose[static_cast<std::size_t>(link)].linear().transpose();
    const Eigen::Vector3d omega(omega_hat(2, 1), omega_hat(0, 2), omega_hat(1, 0));
    CHECK((velocity - jacobian.template block<3, 1>(0, i)).norm() < 1e-6);
    CHECK((omega - jacobian.template block<3, 1>(3, i)).norm() < 1e-6);
    CHECK((joint_moves_link(m, i, link) || jacobian.col(i).norm() == 0));
  }
}

TEMPLATE_TEST_CASE("IK reaches reachable goals of every kind, within limits, from a warm start", "[kinematics][ik]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const ChainId arm = m.chains.at("rightarm");
  const int tip = *m.description.find_link(m.chains[arm].tip_link);
  InverseKinematics<TestType> ik(m, ChainSet::of(arm));
  KinematicsData<TestType> data(m);
  std::mt19937 rng(17);
  const auto rest = test::posture<TestType>("rest.xml");
  JointVector<TestType> seed = m.constant(0);
  rest.apply_to(seed);
  int converged[3] = {0, 0, 0};
  const int trials = 30;
  for (int trial = 0; trial < trials; ++trial) {
    // A goal that is reachable by construction: the pose of a random arm configuration.
    JointVector<TestType> target = seed;
    const auto random = test::random_configuration(m, rng);
    for (int joint : m.chains[arm].joints) target(joint) = random(joint);
    forward_kinematics(m, data, target, BasePose{});
    const auto& pose = data.link_pose[static_cast<std::size_t>(tip)];
    for (auto kind : {IkGoalKind::position, IkGoalKind::pose, IkGoalKind::position_approach}) {
      IkGoal goal;
      goal.kind = kind;
      goal.link = tip;
      goal.position = pose.translation();
      goal.orientation = pose.linear();
      goal.approach_axis = -Eigen::Vector3d::UnitZ();
      goal.approach_direction = pose.linear() * goal.approach_axis;
      // Warm start: near the answer, as a servoing task would be.
      JointVector<TestType> near = target;
      for (int joint : m.chains[arm].joints)
        near(joint) = std::clamp(target(joint) + 0.2 * (static_cast<double>(rng() % 1000) / 1000.0 - 0.5),
                                 m.lower(joint), m.upper(joint));
      const auto result = ik.solve(goal, near);
      for (int i = 0; i < m.dof(); ++i) {
        REQUIRE(result.position(i) >= m.lower(i));
        REQUIRE(result.position(i) <= m.upper(i));
        if (!ik_moves(m, arm, i)) REQUIRE(result.position(i) == near(i));
      }
      if (result.converged) {
        ++converged[static_cast<int>(kind)];
        forward_kinematics(m, data, result.position, BasePose{});
        CHECK((data.link_pose[static_cast<std::size_t>(tip)].translation() - goal.position).norm() <= 1e-5);
      }
    }
  }
  INFO("converged: position " << converged[0] << ", pose " << converged[1] << ", approach " << converged[2] << " of "
                              << trials);
  CHECK(converged[0] >= trials * 9 / 10);
  CHECK(converged[1] >= trials * 8 / 10);
  CHECK(converged[2] >= trials * 8 / 10);
}

TEST_CASE("a 6-D pose a 5-joint arm cannot reach gives the closest solution and how far off", "[kinematics][ik]") {
  using test::Humanoid26;
  const auto& m = test::model<Humanoid26>();
  const ChainId arm = m.chains.at("rightarm");
  const int tip = *m.description.find_link(m.chains[arm].tip_link);
  InverseKinematics<Humanoid26> ik(m, ChainSet::of(arm));
  KinematicsData<Humanoid26> data(m);
  JointVector<Humanoid26> q = m.constant(0);
  q(m.joint_index("r_elbow")) = -1.0;
  forward_kinematics(m, data, q, BasePose{});
  IkGoal goal;
  goal.kind = IkGoalKind::pose;
  goal.link = tip;
  goal.position = data.link_pose[static_cast<std::size_t>(tip)].translation();
  // The same position with the hand rolled about the forward axis: 5 joints cannot do both.
  goal.orientation = Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                     data.link_pose[static_cast<std::size_t>(tip)].linear();
  const auto result = ik.solve(goal, q);
  INFO("position error " << result.position_error << " m, angle error " << result.angle_error << " rad");
  CHECK_FALSE(result.converged);
  CHECK(std::isfinite(result.position_error));
  CHECK(result.angle_error < 1.2);   // closer than where it started
  CHECK(result.angle_error > 1e-3);  // and honest that it is not there
  // Out of reach entirely: two metres away.
  goal.kind = IkGoalKind::position;
  goal.position = Eigen::Vector3d(2.0, -0.5, 1.0);
  const auto far = ik.solve(goal, q);
  CHECK_FALSE(far.converged);
  CHECK(far.position_error > 1.0);
  CHECK(far.position_error < (goal.position - data.link_pose[static_cast<std::size_t>(tip)].translation()).norm());
}
