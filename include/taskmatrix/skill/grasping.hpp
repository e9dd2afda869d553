#pragma once
/// \file grasping.hpp
/// The grasp-configuration skill as tasks see it (robot-independent): the palm pose and opening
/// for an object, and whether a hand is in contact with it. The FCL adapter provides it
/// (collision::GraspSkill). Also: carrying held objects along with the hand.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <string>
#include <vector>

namespace taskmatrix {

/// Where the palm goes and how far the gripper opens to touch an object.
struct GraspPlan {
  bool success = false;                                         ///< a configuration exists
  std::string reason;                                           ///< why not
  int palm_link = -1;                                           ///< the link `palm_pose` is for
  Eigen::Isometry3d palm_pose = Eigen::Isometry3d::Identity();  ///< world pose of the palm
  double gripper_position = 0;                                  ///< the hand joint at contact (one-joint grippers)
  /// Every joint of the hand chain at contact, in the chain's order: where the grasp task closes
  /// the hand to (one value for a one-joint gripper, `gripper_position`).
  std::vector<double> hand_positions;
  bool force_closure = false;  ///< the contacts can resist any wrench on the object (collision/grasp_quality.hpp)
  double quality = 0;          ///< the Ferrari–Canny epsilon of the contacts (0: not force-closure)
};

/// Grasp configurations and contact checks for robot `R`.
template <class R>
class GraspingSkill {
public:
  virtual ~GraspingSkill() = default;
  /// The grasp of `object` by `hand`, turning the wrist as little as possible from `palm_now`.
  virtual GraspPlan configure(ChainId hand, const WorldObject& object, const Eigen::Isometry3d& palm_now) = 0;
  /// Smallest distance between `hand`'s links and `object` with the robot at `q`, `base`
  /// (negative when they penetrate).
  virtual double clearance(ChainId hand, const JointVector<R>& q, const BasePose& base, const WorldObject& object) = 0;
};

/// The link a hand chain hangs from (its palm): the chain map's `<hand palm-link>` where it gives
/// one, else the parent of the chain's first joint.
template <class R>
int palm_link(const RobotModel<R>& model, ChainId hand) {
  if (const HandSpec* spec = model.hand_of(hand)) return spec->palm_link;
  const auto& joints = model.chains[hand].joints;
  if (joints.empty()) throw ModelError("chain '" + model.chains[hand].name + "' has no joints: it is not a hand");
  return model.description
      .joints[static_cast<std::size_t>(model.joint_of_index[static_cast<std::size_t>(joints.front())])]
      .parent_link;
}

/// Moves every held object with its hand: pose = palm pose * grip, the palm pose from `data` (after
/// robot_kinematics<R>::forward). Call after each step.
template <class R>
void carry_held_objects(const RobotModel<R>& model, const robot_kinematics_data<R>& data, WorldState& world) {
  for (auto& object : world.objects) {
    if (!object.held_by) continue;
    const int palm = palm_link(model, *object.held_by);
    object.pose = robot_kinematics<R>::frame(data, palm).template cast<double>() * object.grip;
  }
}

}  // namespace taskmatrix
