#pragma once
/// \file runtime_robot.hpp
/// RuntimeRobot: the traits of a robot known only at run time (a URDF loaded by path), with
/// Eigen::Dynamic sizes through the same machinery as the compile-time robots.

#include <taskmatrix/collision/fwd.hpp>
#include <taskmatrix/core/robot_traits.hpp>
#include <taskmatrix/simbody/fwd.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <string_view>

namespace taskmatrix {

/// Traits for any robot loaded at run time: dynamic-size vectors, joint order from its URDF.
struct RuntimeRobot {
  /// State scalar.
  using scalar = double;
  /// Joint count decided by the file.
  static constexpr int dof = dynamic_dof;
  /// Generic name; the model carries the URDF's.
  static constexpr std::string_view name = "runtime";
  /// Forward kinematics in dynamic-size Eigen.
  using kinematics_policy = EigenKinematics<RuntimeRobot>;
  /// Collision geometry in FCL.
  using collision_policy = collision::CollisionModel<RuntimeRobot>;
  /// Dynamics in Simbody.
  using dynamics_policy = simbody::DynamicModel<RuntimeRobot>;
};

}  // namespace taskmatrix
