#pragma once
/// \file dualarm.hpp
/// Traits of the project's second robot: a legless dual-arm mobile manipulator with 7-joint arms,
/// a torso lift and a 2-joint neck, whose chains carry its own names (arm_r, gripper_l, neck, ...)
/// mapped to the standard ones by role. Tables from dualarm.urdf and dualarm.chains.xml.

#include <taskmatrix/collision/fwd.hpp>
#include <taskmatrix/core/robot_resources.hpp>
#include <taskmatrix/core/robot_traits.hpp>
#include <taskmatrix/simbody/fwd.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <array>
#include <string_view>

namespace taskmatrix::robots {

/// A 19-joint dual-arm mobile manipulator: lift 1, neck 2, arms 7 + 7, grippers 1 + 1.
struct DualArm {
  /// State scalar.
  using scalar = double;
  /// Actuated joints.
  static constexpr int dof = 19;
  /// Robot name, as in its URDF.
  static constexpr std::string_view name = "dualarm";
  /// Its files: the folder the install keeps it in (URDF, chain map, exclusions, postures, motions).
  static RobotResources resources() { return installed_robot(name); }
  /// The joint-vector order (the URDF's).
  static constexpr std::array<std::string_view, dof> joint_names = {
      "torso_lift", "neck_yaw", "neck_pitch", "arm_r_j1",         "arm_r_j2",        "arm_r_j3", "arm_r_j4",
      "arm_r_j5",   "arm_r_j6", "arm_r_j7",   "gripper_r_finger", "arm_l_j1",        "arm_l_j2", "arm_l_j3",
      "arm_l_j4",   "arm_l_j5", "arm_l_j6",   "arm_l_j7",         "gripper_l_finger"};
  /// Forward kinematics in fixed-size Eigen.
  using kinematics_policy = EigenKinematics<DualArm>;
  /// Collision geometry in FCL.
  using collision_policy = collision::CollisionModel<DualArm>;
  /// Dynamics in Simbody.
  using dynamics_policy = simbody::DynamicModel<DualArm>;
};

}  // namespace taskmatrix::robots
