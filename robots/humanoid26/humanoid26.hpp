#pragma once
/// \file humanoid26.hpp
/// Traits of the paper's 26-degree-of-freedom humanoid: head 2, arms 5 + 5, hands 1 + 1, legs 6 + 6,
/// on a planar base. Its tables come from humanoid26.urdf and humanoid26.chains.xml beside this file.

#include <taskmatrix/collision/fwd.hpp>
#include <taskmatrix/core/robot_resources.hpp>
#include <taskmatrix/core/robot_traits.hpp>
#include <taskmatrix/simbody/fwd.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <array>
#include <string_view>

namespace taskmatrix::robots {

/// The 26-DOF humanoid of the paper (after the Honda robot of its time).
struct Humanoid26 {
  /// State scalar.
  using scalar = double;
  /// Actuated joints; the planar base is the root pose, not a joint.
  static constexpr int dof = 26;
  /// Robot name, as in its URDF.
  static constexpr std::string_view name = "humanoid26";
  /// Its files: the folder the install keeps it in (URDF, chain map, exclusions, postures, motions).
  static RobotResources resources() { return installed_robot(name); }
  /// The joint-vector order, grouped by chain (the URDF lists the hands with the arms).
  static constexpr std::array<std::string_view, dof> joint_names = {
      "neck_pan",         "neck_tilt",                                                                       // head
      "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow", "r_wrist",                         // rightarm
      "l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw", "l_elbow", "l_wrist",                         // leftarm
      "r_gripper",        "l_gripper",                                                                       // hands
      "r_hip_yaw",        "r_hip_roll",      "r_hip_pitch",    "r_knee",  "r_ankle_pitch", "r_ankle_roll",   // rightleg
      "l_hip_yaw",        "l_hip_roll",      "l_hip_pitch",    "l_knee",  "l_ankle_pitch", "l_ankle_roll"};  // leftleg
  /// Forward kinematics in fixed-size Eigen.
  using kinematics_policy = EigenKinematics<Humanoid26>;
  /// Collision geometry in FCL, from the URDF's collision primitives.
  using collision_policy = collision::CollisionModel<Humanoid26>;
  /// Dynamics in Simbody, from the URDF's inertias.
  using dynamics_policy = simbody::DynamicModel<Humanoid26>;
};

}  // namespace taskmatrix::robots
