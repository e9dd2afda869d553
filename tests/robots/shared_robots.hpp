#pragma once
// What the tests of the shared robots (../shared/robots: the Unitree H1 and G1, never copied into
// the project) have in common: where each robot's URDF is, and a random configuration within the
// joint limits. One executable runs both robots' files (shared_robots_main.cpp).
#include <taskmatrix_demo/instances.hpp>  // first: the compiled instances (declared extern)

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/runtime_robot.hpp>

#include <random>
#include <string>

namespace shared_robots {

/// The Unitree H1's URDF in the shared folder.
inline std::string h1_urdf() { return std::string(TASKMATRIX_SHARED_ROBOTS_DIR) + "/unitree_h1/h1.urdf"; }
/// The Unitree G1's folder in the shared folder (URDF and meshes, as published).
inline std::string g1_folder() { return std::string(TASKMATRIX_SHARED_ROBOTS_DIR) + "/unitree_g1"; }
/// The Unitree G1's URDF (29 joints and the Dex3 hands).
inline std::string g1_urdf() { return g1_folder() + "/g1_29dof_with_hand_rev_1_0.urdf"; }

/// A configuration drawn uniformly within every joint's limits.
inline taskmatrix::JointVector<taskmatrix::RuntimeRobot> random_configuration(
    const taskmatrix::RobotModel<taskmatrix::RuntimeRobot>& m, std::mt19937& rng) {
  taskmatrix::JointVector<taskmatrix::RuntimeRobot> q(m.dof());
  for (int i = 0; i < m.dof(); ++i) q(i) = std::uniform_real_distribution<double>(m.lower(i), m.upper(i))(rng);
  return q;
}

}  // namespace shared_robots
