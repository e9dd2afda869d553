#pragma once
/// \file grasp.hpp
/// The grasp configuration skill (paper III-D and V-E): for an object and a hand, the palm pose and
/// gripper opening that put the finger and the jaw opposite it in contact with the object (FCL
/// distance near zero, no penetration). One configuration per object type, as the paper assumes:
/// the hand comes down the object's z axis, closing across its narrow side (boxes) or across any
/// diameter (cylinders, spheres), turned as little as possible from where the palm is now.
///
/// Works for one-joint parallel grippers whose finger slides along the joint axis towards a jaw:
/// fixed on the palm, or a second finger that follows the first by a URDF mimic joint (as most
/// two-finger grippers are published); the finger, jaw and palm are read off the robot's
/// collision geometry.

#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/grasp_quality.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace taskmatrix::collision {

namespace detail {
/// `t` as FCL's transform.
inline fcl::Transform3d fcl_transform(const Eigen::Isometry3d& t) {
  fcl::Transform3d out = fcl::Transform3d::Identity();
  out.linear() = t.linear();
  out.translation() = t.translation();
  return out;
}
}  // namespace detail

/// A grasp: where the palm goes and how far the gripper opens.
struct GraspConfiguration {
  bool success = false;                                         ///< a configuration was found
  std::string reason;                                           ///< why not
  int palm_link = -1;                                           ///< the link the pose is for
  Eigen::Isometry3d palm_pose = Eigen::Isometry3d::Identity();  ///< world pose of the palm link
  double gripper_position = 0;  ///< the hand joint's position at contact (a many-jointed hand: its mean closure, 0..1)
  /// Every joint of the hand chain at contact, in the chain's order (a one-joint gripper: its one).
  std::vector<double> hand_positions;
  double finger_distance = 0;          ///< finger to object, m (>= 0)
  double jaw_distance = 0;             ///< jaw to object, m (>= 0)
  std::vector<GraspContact> contacts;  ///< where finger and jaw touch the object
  GraspQuality quality;                ///< how well those contacts hold it
};

/// Grasp configurations for one hand of robot `R`.
template <class R>
class GraspPlanner {
public:
  /// Reads the hand's geometry; throws ModelError when `hand` is not a one-joint prismatic gripper
  /// with a finger and a jaw.
  GraspPlanner(const RobotModel<R>& model, ChainId hand) : model_(&model), hand_(hand) {
    const auto& chain = model.chains[hand];
    const std::string who = "grasp skill, hand '" + chain.name + "'";
    if (chain.joints.size() != 1)
      throw ModelError(
          who + ": has " + std::to_string(chain.joints.size()) +
          " joints and no <hand> in its chain map: the grasp planner needs a one-joint (prismatic) gripper, "
          "or a <hand chain=... palm-link=... open=... closed=...> saying how a hand of many joints closes "
          "(docs/file-formats.md)");
    joint_ = model.joint_of_index[static_cast<std::size_t>(chain.joints.front())];
    const auto& joint = model.description.joints[static_cast<std::size_t>(joint_)];
    if (joint.type != JointType::prismatic) throw ModelError(who + ": the gripper joint must be prismatic");
    palm_link_ = joint.parent_link;
    const auto& links = model.description.links;
    // The finger: collision primitives of the link the joint moves. The palm side: primitives of
    // links fixed to the palm (the palm itself included).
    for (const auto& geometry : links[static_cast<std::size_t>(joint.child_link)].collision)
      finger_.push_back({Eigen::Isometry3d::Identity(), geometry,
                         detail::make_geometry(geometry.shape, who, model.mesh_collision).fcl});
    std::vector<Eigen::Isometry3d> fixed_pose(links.size(), Eigen::Isometry3d::Identity());
    std::vector<char> on_palm(links.size(), 0);
    on_palm[static_cast<std::size_t>(palm_link_)] = 1;
    for (std::size_t l = 0; l < links.size(); ++l) {
      const int j = links[l].parent_joint;
      if (j < 0) continue;
      const auto& parent_joint = model.description.joints[static_cast<std::size_t>(j)];
      if (parent_joint.type == JointType::fixed && on_palm[static_cast<std::size_t>(parent_joint.parent_link)]) {
        on_palm[l] = 1;
        fixed_pose[l] = fixed_pose[static_cast<std::size_t>(parent_joint.parent_link)] * parent_joint.origin;
      }
    }
    for (std::size_t l = 0; l < links.size(); ++l)
      if (on_palm[l])
        for (const auto& geometry : links[l].collision)
          palm_.push_back(
              {fixed_pose[l], geometry, detail::make_geometry(geometry.shape, who, model.mesh_collision).fcl});
    if (finger_.empty()) throw ModelError(who + ": the finger link has no collision geometry");
    closing_axis_ = (joint.origin.linear() * joint.axis).normalized();
    const Eigen::Vector3d finger_centre = joint.origin * finger_.front().geometry.origin.translation();
    // The jaw: a second finger on the palm that follows this one (URDF mimic) ...
    for (const auto& mimic : model.mimics) {
      const int follower = model.joint_of_index[static_cast<std::size_t>(mimic.follower)];
      const auto& other = model.description.joints[static_cast<std::size_t>(follower)];
      const auto& geometry = links[static_cast<std::size_t>(other.child_link)].collision;
      if (mimic.leader != joint.index || other.type != JointType::prismatic || geometry.empty() ||
          !on_palm[static_cast<std::size_t>(other.parent_link)])
        continue;
      jaw_joint_ = follower;
      jaw_parent_frame_ = fixed_pose[static_cast<std::size_t>(other.parent_link)];
      jaw_finger_ = {Eigen::Isometry3d::Identity(), geometry.front(),
                     detail::make_geometry(geometry.front().shape, who, model.mesh_collision).fcl};
      break;
    }
    // ... else the palm-side primitive nearest the closed finger.
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < palm_.size() && jaw_joint_ < 0; ++k) {
      const double d = (palm_[k].frame * palm_[k].geometry.origin.translation() - finger_centre).norm();
      if (d < nearest) {
        nearest = d;
        jaw_ = static_cast<int>(k);
      }
    }
    if (jaw_ < 0 && jaw_joint_ < 0) throw ModelError(who + ": no jaw on the palm for the finger to close against");
    const Eigen::Vector3d along = finger_centre - closing_axis_ * closing_axis_.dot(finger_centre);
    if (!(along.norm() > 1e-9)) throw ModelError(who + ": the finger does not stick out of the palm");
    finger_direction_ = along.normalized();
    finger_length_ = 2 * (finger_direction_.cwiseAbs().dot(detail::half_extents(finger_.front().geometry.shape)));
  }

  /// The palm link.
  int palm_link() const noexcept { return palm_link_; }
  /// The Coulomb friction of the finger and jaw pads on objects (default 0.5), for grasp quality.
  void set_friction(double friction) {
    if (!(friction >= 0) || !std::isfinite(friction)) throw ModelError("grasp friction must be a finite number >= 0");
    friction_ = friction;
  }
  /// The way the fingers point, in the palm frame.
  const Eigen::Vector3d& finger_direction() const noexcept { return finger_direction_; }

  /// The grasp of `object` (the hand comes down its z axis). `palm_now` is the palm's current pose,
  /// to turn the wrist as little as possible. Contact means a gap of `contact` metres on both sides.
  GraspConfiguration configure(const WorldObject& object, const Eigen::Isometry3d& palm_now,
                               double contact = 5e-4) const {
    GraspConfiguration out;
    out.palm_link = palm_link_;
    const auto& m = *model_;
    const auto& joint = m.description.joints[static_cast<std::size_t>(joint_)];
    const Eigen::Matrix3d& axes = object.pose.linear();
    const Eigen::Vector3d down = -axes.col(2);  // fingers point down the object's axis
    const Eigen::Vector3d half = detail::half_extents(object.shape);
    if (object.shape.kind == Shape::Kind::mesh) {
      out.reason = "mesh objects have no grasp configuration yet";
      return out;
    }
    // Closing across the narrow side of a box; across any diameter of a round object, the one the
    // palm's closing axis is nearest to now.
    Eigen::Vector3d close = palm_now.linear() * closing_axis_;
    if (object.shape.kind == Shape::Kind::box) {
      const Eigen::Vector3d narrow = half.x() <= half.y() ? axes.col(0) : axes.col(1);
      close = narrow.dot(close) >= 0 ? narrow : Eigen::Vector3d(-narrow);
    } else {
      close -= down * down.dot(close);
      if (close.norm() < 1e-9) close = down.unitOrthogonal();
    }
    close.normalize();
    // Rotation taking the hand's (closing axis, finger direction) to the world's (close, down).
    Eigen::Matrix3d hand_basis, world_basis;
    hand_basis << closing_axis_, finger_direction_.cross(closing_axis_), finger_direction_;
    world_basis << close, down.cross(close), down;
    const Eigen::Matrix3d rotation = world_basis * hand_basis.transpose();
    // The grasp point: a little below the top, so the palm stays clear of the object.
    const double top = object.shape.kind == Shape::Kind::box        ? half.z()
                       : object.shape.kind == Shape::Kind::cylinder ? half.z()
                                                                    : object.shape.radius;
    const Eigen::Vector3d target = object.pose.translation() - down * (top - 0.45 * finger_length_);
    auto palm_at = [&](double q) {
      // Midway between the finger (at q) and the jaw, placed on the target.
      const Eigen::Vector3d finger_centre =
          joint.origin * (joint.axis * q) + joint.origin.linear() * finger_.front().geometry.origin.translation();
      const Eigen::Vector3d middle = 0.5 * (finger_centre + jaw_frame(q) * jaw_piece().geometry.origin.translation());
      Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
      palm.linear() = rotation;
      palm.translation() = target - rotation * middle;
      return palm;
    };
    // The object's FCL geometry, made once for the whole search.
    const fcl::CollisionObjectd target_object(
        detail::make_geometry(object.shape, "object '" + object.name + "'", m.mesh_collision).fcl,
        detail::fcl_transform(object.pose));
    auto clearance = [&](double q, double& finger, double& jaw) {
      const Eigen::Isometry3d palm = palm_at(q);
      Eigen::Isometry3d finger_frame = palm * joint.origin;
      finger_frame.translate(joint.axis * q);
      finger = distance_to(target_object, finger_frame, finger_.front());
      jaw = distance_to(target_object, palm * jaw_link(q), jaw_piece());
      double palm_gap = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < palm_.size(); ++k)
        if (static_cast<int>(k) != jaw_) palm_gap = std::min(palm_gap, distance_to(target_object, palm, palm_[k]));
      return std::min({finger, jaw, palm_gap});
    };
    double lo = static_cast<double>(m.lower(joint.index)), hi = static_cast<double>(m.upper(joint.index));
    // Which end of the range is open: the one with more room between finger and jaw.
    double f_lo, j_lo, f_hi, j_hi;
    clearance(lo, f_lo, j_lo);
    clearance(hi, f_hi, j_hi);
    double open = f_hi + j_hi >= f_lo + j_lo ? hi : lo, closed = open == hi ? lo : hi;
    double f, j;
    if (clearance(open, f, j) < contact) {
      out.reason = "object '" + object.name + "' does not fit in hand '" + m.chains[hand_].name + "' even fully open";
      return out;
    }
    if (clearance(closed, f, j) >= contact) {
      out.reason = "object '" + object.name + "' is too thin for hand '" + m.chains[hand_].name +
                   "': it closes without touching it";
      return out;
    }
    // The closed side of the contact: bisect on the opening until both gaps are `contact`.
    for (int iteration = 0; iteration < 60; ++iteration) {
      const double q = 0.5 * (open + closed);
      (clearance(q, f, j) >= contact ? open : closed) = q;
    }
    out.gripper_position = open;
    out.hand_positions = {open};
    out.palm_pose = palm_at(open);
    clearance(open, out.finger_distance, out.jaw_distance);
    // Where the pads touch (within 1.5 mm past the contact gap), and how well that holds.
    Eigen::Isometry3d finger_frame = out.palm_pose * joint.origin;
    finger_frame.translate(joint.axis * open);
    for (const auto& [piece, frame] :
         {std::pair<const Piece*, Eigen::Isometry3d>{&finger_.front(), finger_frame},
          std::pair<const Piece*, Eigen::Isometry3d>{&jaw_piece(), out.palm_pose * jaw_frame(open)}}) {
      const auto touched = touching(detail::half_extents(piece->geometry.shape), frame * piece->geometry.origin,
                                    object.shape, object.pose, contact + 1.5e-3, friction_);
      out.contacts.insert(out.contacts.end(), touched.begin(), touched.end());
    }
    out.quality = grasp_quality(out.contacts, object.pose.translation(), torque_scale_of(object.shape));
    out.success = true;
    return out;
  }

private:
  struct Piece {
    Eigen::Isometry3d
        frame;  // of the link carrying it: in the palm frame (identity for the finger, placed per opening)
    CollisionGeometry geometry;
    std::shared_ptr<fcl::CollisionGeometryd> shape;
  };

  // The jaw's piece: a primitive fixed on the palm, or the following finger's first one.
  const Piece& jaw_piece() const { return jaw_joint_ < 0 ? palm_[static_cast<std::size_t>(jaw_)] : jaw_finger_; }
  // In the palm frame at gripper opening `q`: the link pose distance_to() takes for the jaw's
  // piece (the palm itself for a fixed jaw, whose piece carries its frame), and the frame the
  // piece's origin is given in.
  Eigen::Isometry3d jaw_link(double q) const { return jaw_joint_ < 0 ? Eigen::Isometry3d::Identity() : jaw_frame(q); }
  Eigen::Isometry3d jaw_frame(double q) const {
    if (jaw_joint_ < 0) return palm_[static_cast<std::size_t>(jaw_)].frame;
    const auto& joint = model_->description.joints[static_cast<std::size_t>(jaw_joint_)];
    const double position = std::clamp(joint.mimic_multiplier * q + joint.mimic_offset, joint.lower, joint.upper);
    Eigen::Isometry3d frame = jaw_parent_frame_ * joint.origin;
    frame.translate(joint.axis * position);
    return frame;
  }

  // Distance from `piece` to `object` when the frame it is given in sits at `link_pose`; -1 when they overlap.
  static double distance_to(const fcl::CollisionObjectd& object, const Eigen::Isometry3d& link_pose,
                            const Piece& piece) {
    fcl::CollisionObjectd a(piece.shape, detail::fcl_transform(link_pose * piece.frame * piece.geometry.origin));
    fcl::CollisionRequestd collision_request;
    fcl::CollisionResultd collision_result;
    if (fcl::collide(&a, &object, collision_request, collision_result) > 0) return -1;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(&a, &object, request, result);
    return result.min_distance;
  }

  const RobotModel<R>* model_;
  ChainId hand_;
  int joint_ = -1;
  int palm_link_ = -1;
  int jaw_ = -1;        // the fixed jaw's index in palm_, or -1
  int jaw_joint_ = -1;  // the following finger's joint (description index), or -1
  Eigen::Isometry3d jaw_parent_frame_ = Eigen::Isometry3d::Identity();  // its parent link, palm frame
  Piece jaw_finger_;
  std::vector<Piece> finger_;
  std::vector<Piece> palm_;
  Eigen::Vector3d closing_axis_, finger_direction_;
  double finger_length_ = 0;
  double friction_ = 0.5;
};

}  // namespace taskmatrix::collision
