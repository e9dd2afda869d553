#pragma once
/// \file robot_description.hpp
/// The kinematic tree of a robot as read from its description: links, joints, inertias, geometry.
/// Read-only once loaded; shared by the kinematics, collision and dynamics policies.

#include <taskmatrix/core/geometry.hpp>

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace taskmatrix {

/// The joint kinds the library drives. URDF `continuous` joints are revolute without limits.
enum class JointType { revolute, prismatic, fixed };

/// Mass properties of a link, about its centre of mass, axes of the link frame.
struct Inertial {
  double mass = 0;                                    ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the com, link-frame axes, kg m^2
};

/// One rigid link.
struct LinkDescription {
  std::string name;                          ///< URDF link name
  int parent_joint = -1;                     ///< the joint whose child this link is; -1 for the root
  Inertial inertial;                         ///< mass properties (zero mass for frames)
  std::vector<CollisionGeometry> collision;  ///< collision primitives in the link frame
};

/// One joint between two links.
struct JointDescription {
  std::string name;                                          ///< URDF joint name
  JointType type = JointType::fixed;                         ///< revolute, prismatic or fixed
  int parent_link = -1;                                      ///< index of the parent link
  int child_link = -1;                                       ///< index of the child link
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< child frame in the parent frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           ///< unit axis in the child (joint) frame
  int index = -1;                                         ///< position in the robot's joint vector; -1 for fixed joints
  double lower = 0, upper = 0, velocity = 0, effort = 0;  ///< limits (rad or m, per s, N or Nm)
  /// For a URDF `mimic` joint (a follower): the description index of the joint it follows, its
  /// leader, which is never itself a follower (a mimic of a mimic is composed to the first
  /// leader); -1 for every other joint. A follower keeps its place in the joint vector, but its
  /// position is always `mimic_multiplier * q(leader) + mimic_offset`: the kinematics read it so,
  /// whatever the vector holds there, and the execution manager writes it so.
  int mimic_joint = -1;
  int mimic_index = -1;         ///< the leader's joint-vector index (-1: not a follower)
  double mimic_multiplier = 1;  ///< follower = multiplier * leader + offset
  double mimic_offset = 0;      ///< rad or m

  /// True for a mimic joint.
  bool follows() const noexcept { return mimic_index >= 0; }
  /// The joint-vector index whose value moves this joint: its leader's for a follower, its own
  /// otherwise (-1 for a fixed joint).
  int driver() const noexcept { return follows() ? mimic_index : index; }
  /// This joint's position in the joint vector `q` (a follower's from its leader's).
  template <class Vector>
  auto position_in(const Vector& q) const {
    using S = std::decay_t<decltype(q(0))>;
    return follows() ? static_cast<S>(mimic_multiplier * static_cast<double>(q(mimic_index)) + mimic_offset)
                     : static_cast<S>(q(index));
  }
};

/// The whole tree. Links are stored parents first, so one forward pass visits every link after
/// its parent.
struct RobotDescription {
  std::string name;                      ///< robot name from the file
  std::string source;                    ///< the file it was read from (for messages)
  std::vector<LinkDescription> links;    ///< parents before children; links[0] is the root
  std::vector<JointDescription> joints;  ///< every joint, fixed ones included
  /// The URDF's `floating` or `planar` root joint taken as the base (its pose is the base pose, so
  /// it is not among `joints` and its world link not among `links`); empty when the file has none.
  std::string base_joint;
  /// What the loader assumed rather than read, one sentence each (a floating root taken as the
  /// base, a missing velocity or effort limit defaulted and to what). Empty for a complete file.
  std::vector<std::string> warnings;

  /// Index of the link called `name`.
  std::optional<int> find_link(std::string_view name) const noexcept {
    for (std::size_t i = 0; i < links.size(); ++i)
      if (links[i].name == name) return static_cast<int>(i);
    return std::nullopt;
  }
  /// Index of the joint called `name`.
  std::optional<int> find_joint(std::string_view name) const noexcept {
    for (std::size_t i = 0; i < joints.size(); ++i)
      if (joints[i].name == name) return static_cast<int>(i);
    return std::nullopt;
  }
  /// Number of actuated (non-fixed) joints.
  int actuated_joint_count() const noexcept {
    int n = 0;
    for (const auto& joint : joints) n += joint.type != JointType::fixed;
    return n;
  }
  /// Number of mimic joints (followers).
  int follower_count() const noexcept {
    int n = 0;
    for (const auto& joint : joints) n += joint.follows();
    return n;
  }
  /// Total mass of all links.
  double total_mass() const noexcept {
    double m = 0;
    for (const auto& link : links) m += link.inertial.mass;
    return m;
  }
};

}  // namespace taskmatrix
