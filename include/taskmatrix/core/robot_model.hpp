#pragma once
/// \file robot_model.hpp
/// RobotModel<R>: the immutable, loaded description of one robot (the Pinocchio `Model`): joint
/// names and limits in the order the traits fix, the kinematic tree, chains, mirror map and base.

#include <taskmatrix/core/chain_table.hpp>
#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/mirror.hpp>
#include <taskmatrix/core/robot_description.hpp>
#include <taskmatrix/core/robot_traits.hpp>

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace taskmatrix {

/// The planar base: the robot's root pose in the plane, moved by the locomotion skill.
struct BaseSpec {
  std::string root_link;            ///< the link the base pose places
  double height = 0;                ///< height of the root link frame above the floor, m
  double max_linear_velocity = 0;   ///< m/s in the plane
  double max_angular_velocity = 0;  ///< rad/s about the vertical
  /// m/s^2 in the plane: how fast the safety filter lets the commanded base velocity change
  /// (infinite, the default: not bounded).
  double max_linear_acceleration = std::numeric_limits<double>::infinity();
  /// rad/s^2 about the vertical, likewise (infinite, the default: not bounded).
  double max_angular_acceleration = std::numeric_limits<double>::infinity();
};

/// A URDF `mimic` joint in joint-vector indices: `follower = multiplier * leader + offset`.
struct MimicJoint {
  int follower = -1;      ///< the mimic joint's joint-vector index
  int leader = -1;        ///< the joint it follows (never itself a follower)
  double multiplier = 1;  ///< follower per unit of leader
  double offset = 0;      ///< rad or m
};

/// A hand of many joints (the chain map's `<hand>`): the link a grasp places, and the line it
/// closes along. A one-joint gripper needs none (its open and closed ends are its limits).
struct HandSpec {
  ChainId chain = 0;           ///< the hand chain
  int palm_link = -1;          ///< the palm: the link whose pose a grasp gives (description index)
  std::vector<double> open;    ///< the chain's joints, in the chain's order, fully open
  std::vector<double> closed;  ///< the same joints fully closed (each finger closes from open towards it)
};

/// A loaded robot. Build one with io::load_robot_model<R>() or fill it by hand and call finalize().
template <class R>
struct RobotModel {
  TASKMATRIX_CHECK_ROBOT(R);
  /// The robot's scalar type.
  using scalar = robot_scalar<R>;
  /// One value per joint.
  using Vector = JointVector<R>;

  std::string name;                                      ///< robot name
  RobotDescription description;                          ///< the kinematic tree
  std::vector<std::string> joint_names;                  ///< in joint-vector order
  std::vector<int> joint_of_index;                       ///< description joint index for each joint-vector index
  Vector lower;                                          ///< position lower limits
  Vector upper;                                          ///< position upper limits
  Vector max_velocity;                                   ///< |velocity| limits
  Vector max_acceleration;                               ///< |acceleration| limits
  Vector max_effort;                                     ///< |effort| limits
  ChainTable chains;                                     ///< specific and abstract chains
  MirrorMap mirror;                                      ///< left/right joint correspondence
  BaseSpec base;                                         ///< the planar base
  MeshCollision mesh_collision = MeshCollision::convex;  ///< how collision meshes are checked
  /// The mimic joints, from the description's (collect_mimics() fills it; the loader calls it).
  std::vector<MimicJoint> mimics;
  /// The hands of many joints the chain map describes (`<hand>`), in its order.
  std::vector<HandSpec> hands;

  /// The `<hand>` of chain `chain`, or nullptr when the chain map gives none.
  const HandSpec* hand_of(ChainId chain) const noexcept {
    for (const auto& hand : hands)
      if (hand.chain == chain) return &hand;
    return nullptr;
  }

  /// Fills `mimics` from the description's joints (after the joint-vector indices are final).
  void collect_mimics() {
    mimics.clear();
    for (const auto& joint : description.joints)
      if (joint.follows())
        mimics.push_back({joint.index, joint.mimic_index, joint.mimic_multiplier, joint.mimic_offset});
  }

  /// The rule of joint-vector index `joint` when it is a mimic joint; nullptr otherwise.
  const MimicJoint* mimic_of(int joint) const noexcept {
    for (const auto& mimic : mimics)
      if (mimic.follower == joint) return &mimic;
    return nullptr;
  }
  /// True when joint-vector index `joint` is a mimic joint (it follows a leader; no task drives it).
  bool is_follower(int joint) const noexcept { return mimic_of(joint) != nullptr; }

  /// Sets every mimic joint of `q` from its leader, within its own limits. Allocation-free.
  template <class Derived>
  void follow_mimics(Eigen::MatrixBase<Derived>& q) const noexcept {
    for (const auto& mimic : mimics) {
      const double value = mimic.multiplier * static_cast<double>(q(mimic.leader)) + mimic.offset;
      q(mimic.follower) = std::clamp(static_cast<scalar>(value), lower(mimic.follower), upper(mimic.follower));
    }
  }

  /// Number of joints (the joint-vector size).
  int dof() const noexcept { return static_cast<int>(joint_names.size()); }

  /// A joint vector of this robot's size, filled with `value`.
  Vector constant(scalar value) const { return Vector::Constant(dof(), value); }

  /// Index of the joint called `name` in the joint vector.
  std::optional<int> find_joint(std::string_view joint) const noexcept {
    for (std::size_t i = 0; i < joint_names.size(); ++i)
      if (joint_names[i] == joint) return static_cast<int>(i);
    return std::nullopt;
  }

  /// Index of the joint called `name`; throws ModelError when the robot has no such joint.
  int joint_index(std::string_view joint) const {
    if (auto index = find_joint(joint)) return *index;
    throw ModelError("robot '" + name + "' has no joint '" + std::string(joint) + "'");
  }

  /// Checks that the tables agree with each other and with the traits; throws ModelError.
  void validate() const {
    const int n = dof();
    if constexpr (has_fixed_dof<R>) {
      if (n != robot_dof<R>)
        throw ModelError("robot '" + name + "': the traits fix " + std::to_string(robot_dof<R>) +
                         " joints, the model has " + std::to_string(n));
      for (int i = 0; i < n; ++i)
        if (joint_names[static_cast<std::size_t>(i)] != R::joint_names[static_cast<std::size_t>(i)])
          throw ModelError("robot '" + name + "': joint " + std::to_string(i) + " is '" +
                           joint_names[static_cast<std::size_t>(i)] + "', the traits expect '" +
                           std::string(R::joint_names[static_cast<std::size_t>(i)]) + "'");
    }
    for (const Vector* v : {&lower, &upper, &max_velocity, &max_acceleration, &max_effort})
      if (v->size() != n) throw ModelError("robot '" + name + "': a limit vector has the wrong size");
    if (static_cast<int>(joint_of_index.size()) != n || mirror.size() != n)
      throw ModelError("robot '" + name + "': joint tables have the wrong size");
    if (static_cast<int>(mimics.size()) != description.follower_count())
      throw ModelError("robot '" + name + "': " + std::to_string(description.follower_count()) +
                       " mimic joints in the description, " + std::to_string(mimics.size()) +
                       " in `mimics`: call collect_mimics()");
    for (const auto& mimic : mimics)
      if (mimic.follower < 0 || mimic.follower >= n || mimic.leader < 0 || mimic.leader >= n ||
          is_follower(mimic.leader))
        throw ModelError("robot '" + name + "': a mimic joint's indices are out of range or follow a follower");
    for (int i = 0; i < n; ++i) {
      if (!(lower(i) <= upper(i)))
        throw ModelError("robot '" + name + "': joint '" + joint_names[static_cast<std::size_t>(i)] +
                         "' has lower limit above upper limit");
      if (!(max_velocity(i) > 0) || !(max_acceleration(i) > 0))
        throw ModelError("robot '" + name + "': joint '" + joint_names[static_cast<std::size_t>(i)] +
                         "' needs positive velocity and acceleration limits");
    }
  }
};

}  // namespace taskmatrix
