// Operational-space trajectories: key poses met, velocities consistent, mirroring, and a hand
// motion played on each robot through inverse kinematics.
#include "../test_robots.hpp"

#include <taskmatrix/motion/operational_trajectory.hpp>
#include <taskmatrix/skill/inverse_kinematics.hpp>

#include <catch2/catch.hpp>

using namespace taskmatrix;

namespace {
Eigen::Isometry3d pose_of(const Eigen::Vector3d& p, double roll, double pitch, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = p;
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}
}  // namespace

TEST_CASE("operational trajectories meet their key poses with consistent velocities", "[motion][operational]") {
  const OperationalTrajectory trajectory("r_hand", {0.0, 1.0, 2.5},
                                         {pose_of({0.3, -0.2, 1.0}, 0, 0, 0), pose_of({0.4, -0.3, 1.2}, 0.5, 0.2, -0.3),
                                          pose_of({0.35, -0.1, 1.1}, -0.4, 0.1, 2.9)});
  for (std::size_t k = 0; k < 3; ++k) {
    const auto pose = trajectory.pose(trajectory.times()[k]);
    CHECK((pose.matrix() - trajectory.poses()[k].matrix()).cwiseAbs().maxCoeff() < 1e-12);
  }
  const double h = 1e-6;
  for (double t : {0.3, 1.7, 2.2}) {
    Eigen::Vector3d v, w;
    trajectory.pose(t, &v, &w);
    const auto before = trajectory.pose(t - h), after = trajectory.pose(t + h);
    CHECK(((after.translation() - before.translation()) / (2 * h) - v).norm() < 1e-5);
    const Eigen::AngleAxisd turn(after.linear() * before.linear().transpose());
    CHECK((turn.angle() * turn.axis() / (2 * h) - w).norm() < 1e-5);
  }
  // At rest at the ends.
  Eigen::Vector3d v, w;
  trajectory.pose(0.0, &v, &w);
  CHECK(v.norm() < 1e-12);
  CHECK(w.norm() < 1e-12);

  const auto left = trajectory.mirrored("l_hand");
  CHECK(left.link() == "l_hand");
  const auto r = trajectory.pose(1.3), l = left.pose(1.3);
  CHECK(l.translation().y() == Approx(-r.translation().y()));
  CHECK(l.linear().determinant() == Approx(1.0));
  CHECK(trajectory.time_scaled(2).duration() == Approx(5.0));
}

TEMPLATE_TEST_CASE("a hand motion described in operational space plays on each robot through IK",
                   "[motion][operational][ik]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const ChainId arm = m.chains.at("rightarm");
  const int tip = *m.description.find_link(m.chains[arm].tip_link);
  // Start from a comfortable arm pose and describe a 10 cm square in front of it, as positions:
  // robot-independent, since the link is found through the chain's tip.
  JointVector<TestType> q = m.constant(0);
  q(m.chains[arm].joints[0]) = -0.6;
  q(m.chains[arm].joints[3]) = -1.0;
  KinematicsData<TestType> data(m);
  forward_kinematics(m, data, q, BasePose{});
  const Eigen::Isometry3d start = data.link_pose[static_cast<std::size_t>(tip)];
  std::vector<Eigen::Isometry3d> keys;
  for (const Eigen::Vector3d& offset :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, -0.1, 0), Eigen::Vector3d(0, -0.1, 0.1),
        Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0, 0, 0)}) {
    Eigen::Isometry3d key = start;
    key.translation() += offset;
    keys.push_back(key);
  }
  const OperationalTrajectory square(m.chains[arm].tip_link, {0, 1, 2, 3, 4}, keys);
  InverseKinematics<TestType> ik(m, ChainSet::of(arm));
  IkGoal goal;
  goal.kind = IkGoalKind::position;
  goal.link = *m.description.find_link(square.link());
  double worst = 0;
  for (int k = 0; k <= 400; ++k) {
    goal.position = square.pose(square.duration() * k / 400.0).translation();
    const auto result = ik.solve(goal, q);  // warm start from the previous tick
    q = result.position;
    worst = std::max(worst, result.position_error);
  }
  INFO("worst position error along the square: " << worst << " m");
  CHECK(worst < 1e-4);
}
