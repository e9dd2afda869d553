#pragma once
/// \file hand_grasp.hpp
/// Grasps for hands of many joints (the Unitree G1's Dex3, any hand the chain map describes with a
/// `<hand>`): the palm pose, and every joint of the hand where its fingers touch the object.
///
/// How a grasp is found, from the robot's collision geometry alone (FCL, meshes as the robot
/// checks them):
/// - The hand is read once: the links under the palm, each finger (the links past one joint that
///   hangs from the palm, and its joints), and the line it closes along, from the `<hand>`'s open
///   posture to its closed one.
/// - Where the object goes in the hand: the middle of the fingers half closed, pushed along the
///   direction from the palm towards it; the object's axis (its z) along the fingers' mean joint
///   axis, so that they wrap around it.
/// - Candidates turn the hand about the object's axis (the side it comes from), nearest the way
///   from the palm's current position to the object first (the hand comes straight at it), both
///   ways up. For each, the object is taken as deep into the open
///   hand as it goes without touching it (within `contact`), then each finger closes on its own
///   along its share of the closing line until it touches (FCL distance of its links: `contact`),
///   or meets another part of the hand (the palm, a finger already closed or one still open:
///   FCL collision, minus the robot's allowed pairs and the pairs touching already when open),
///   or closes fully without touching.
/// - The contacts (every link within 1.5 mm past the contact gap, as the point nearest it on the
///   object, with the inward normal) are scored with the Ferrari–Canny measure
///   (grasp_quality.hpp). The first force-closure candidate wins. Without one there is no grasp:
///   a hand of many fingers that cannot close around an object does not hold it (the reason
///   says what the best candidate lacked).
/// Boxes, cylinders and spheres; a mesh object has no grasp yet.

#include <taskmatrix/collision/allowed_collisions.hpp>
#include <taskmatrix/collision/grasp.hpp>
#include <taskmatrix/core/robot_model.hpp>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace taskmatrix::collision {

/// Grasp configurations for one hand of many joints (a `<hand>` in the chain map) of robot `R`.
template <class R>
class HandGraspPlanner {
public:
  /// Reads the hand chain `hand`'s links and fingers; throws ModelError when the chain map gives no
  /// `<hand>` for it, or the hand has no finger with collision geometry. A finger closing stops
  /// where it would touch another part of the hand, except for the link pairs `allowed` excludes
  /// (the robot's collision exclusions; adjacent links are always excluded) and those touching
  /// already in the open posture.
  HandGraspPlanner(const RobotModel<R>& model, ChainId hand, const AllowedCollisions& allowed)
      : model_(&model), hand_(hand) {
    const auto& chain = model.chains[hand];
    who_ = "grasp skill, hand '" + chain.name + "'";
    const HandSpec* spec = model.hand_of(hand);
    if (!spec)
      throw ModelError(who_ + ": has " + std::to_string(chain.joints.size()) +
                       " joints and its chain map gives no <hand chain=\"" + chain.name +
                       "\" palm-link=... open=... closed=...> saying how it closes (docs/file-formats.md)");
    open_ = spec->open;
    closed_ = spec->closed;
    palm_link_ = spec->palm_link;
    read_links(chain);
    if (fingers_ < 1) throw ModelError(who_ + ": no finger under palm link '" + link_name(palm_link_) + "' moves");
    // The mean finger axis: the joints' axes in the palm frame, each turned to agree with the first.
    const auto open_poses = poses(open_);
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    for (const auto& link : links_) {
      if (link.joint < 0 || link.slot < 0) continue;
      const auto& joint = model.description.joints[static_cast<std::size_t>(link.joint)];
      if (joint.type != JointType::revolute) continue;
      Eigen::Vector3d a =
          open_poses[static_cast<std::size_t>(link.parent_index())].linear() * joint.origin.linear() * joint.axis;
      if (!axis.isZero() && a.dot(axis) < 0) a = -a;
      axis += a;
    }
    if (!(axis.norm() > 1e-6)) throw ModelError(who_ + ": its fingers have no revolute joint to wrap around an object");
    axis_ = axis.normalized();
    // The middle of the fingers half closed, and the way from the palm to it.
    const auto half_poses = poses(mix(0.5));
    Eigen::Vector3d middle = Eigen::Vector3d::Zero();
    int pieces = 0;
    for (std::size_t l = 0; l < links_.size(); ++l)
      if (links_[l].finger >= 0)
        for (const auto& piece : links_[l].pieces) {
          middle += half_poses[l] * piece.centre;
          ++pieces;
        }
    if (pieces == 0) throw ModelError(who_ + ": its fingers have no collision geometry");
    middle /= pieces;
    Eigen::Vector3d palm = Eigen::Vector3d::Zero();
    int palm_pieces = 0;
    for (std::size_t l = 0; l < links_.size(); ++l)
      if (links_[l].finger < 0)
        for (const auto& piece : links_[l].pieces) {
          palm += open_poses[l] * piece.centre;
          ++palm_pieces;
        }
    if (palm_pieces > 0) palm /= palm_pieces;
    Eigen::Vector3d inward = middle - palm;
    inward -= axis_ * axis_.dot(inward);
    if (!(inward.norm() > 1e-6)) throw ModelError(who_ + ": its fingers do not close in front of the palm");
    inward_ = inward.normalized();
    middle_ = middle;
    palm_centre_ = palm;
    read_hand_pairs(allowed, open_poses);
  }
  /// The same, excluding only adjacent links from the hand's check against itself.
  HandGraspPlanner(const RobotModel<R>& model, ChainId hand)
      : HandGraspPlanner(model, hand, adjacent_link_pairs(model.description)) {}

  /// The palm link (the `<hand>`'s palm-link).
  int palm_link() const noexcept { return palm_link_; }
  /// The Coulomb friction of the hand on objects (default 0.5), for grasp quality.
  void set_friction(double friction) {
    if (!(friction >= 0) || !std::isfinite(friction)) throw ModelError("grasp friction must be a finite number >= 0");
    friction_ = friction;
  }
  /// How many fingers the hand has (moving subtrees under the palm).
  int fingers() const noexcept { return fingers_; }

  /// The grasp of `object`, the hand coming at it as straight as it can from `palm_now` (the palm's
  /// current pose), the way up it is now. Contact means a gap of `contact` metres (see the file comment).
  GraspConfiguration configure(const WorldObject& object, const Eigen::Isometry3d& palm_now,
                               double contact = 5e-4) const {
    GraspConfiguration out;
    out.palm_link = palm_link_;
    if (object.shape.kind == Shape::Kind::mesh) {
      out.reason = "mesh objects have no grasp configuration yet";
      return out;
    }
    const fcl::CollisionObjectd target(
        detail::make_geometry(object.shape, "object '" + object.name + "'", model_->mesh_collision).fcl,
        detail::fcl_transform(object.pose));
    const Eigen::Matrix3d axes = object.pose.linear();
    // The way the hand would come: from where the palm is now straight to the object (across its
    // axis), else the way the palm faces now; as an angle about the object's axis. From the middle
    // of the palm's geometry, so that at a grasp's own palm pose this gives that grasp's heading.
    Eigen::Vector3d heading = object.pose.translation() - palm_now * palm_centre_;
    heading -= axes.col(2) * axes.col(2).dot(heading);
    if (heading.norm() < 1e-3) heading = palm_now.linear() * inward_;
    const double now = std::atan2(heading.dot(axes.col(1)), heading.dot(axes.col(0)));
    const double up = (palm_now.linear() * axis_).dot(axes.col(2)) >= 0 ? 1 : -1;
    const double step = object.shape.kind == Shape::Kind::box ? M_PI / 2 : M_PI / 6;
    const double first = object.shape.kind == Shape::Kind::box ? std::round(now / step) * step : now;
    Candidate best;
    int tried = 0, fitting = 0;
    const int turns = static_cast<int>(std::round(2 * M_PI / step));
    for (int k = 0; k < 2 * turns && !best.quality.force_closure; ++k) {
      const int n = k % turns;
      const int turn = (n + 1) / 2 * (n % 2 == 1 ? 1 : -1);  // 0, +1, -1, +2, -2, ...: nearest first
      ++tried;
      Candidate c = attempt(object, target, first + turn * step, k < turns ? up : -up, contact);
      if (c.fits) ++fitting;
      if (c.better_than(best)) best = std::move(c);
    }
    if (!best.quality.force_closure) {
      const std::string cannot = "hand '" + model_->chains[hand_].name + "' cannot hold object '" + object.name + "': ";
      if (fitting == 0)
        out.reason = cannot + "it does not fit in the open hand from any of " + std::to_string(tried) + " sides";
      else if (!best.found)
        out.reason = cannot + "closing, fewer than two parts of the hand touch it (from " + std::to_string(fitting) +
                     " sides it fits)";
      else
        out.reason = cannot + "no grasp from " + std::to_string(fitting) +
                     " sides is force-closure (the best: " + std::to_string(best.contacts.size()) + " contacts from " +
                     std::to_string(best.touching) + " parts of the hand; " + best.quality.reason + ")";
      return out;
    }
    out.success = true;
    out.palm_pose = best.palm;
    out.hand_positions = best.positions;
    out.contacts = best.contacts;
    out.quality = best.quality;
    out.finger_distance = best.gap;
    out.jaw_distance = best.gap;
    out.gripper_position = best.closure;
    return out;
  }

private:
  struct Piece {
    Eigen::Isometry3d origin;  // in the link frame
    Eigen::Vector3d centre;    // of its bounding box, in the link frame
    Shape shape;
    std::shared_ptr<fcl::CollisionGeometryd> fcl;
  };
  struct Link {
    int link = -1;    // description index
    int parent = -1;  // index in links_ (-1: the palm, which is links_[0])
    int joint = -1;   // the description joint from the parent (-1 for the palm)
    int slot = -1;    // the chain slot that moves it (its own, or its leader's for a mimic joint); -1: fixed
    int finger = -1;  // which finger it is part of; -1: fixed to the palm
    std::vector<Piece> pieces;
    int parent_index() const noexcept { return parent < 0 ? 0 : parent; }
  };
  struct Candidate {
    bool fits = false, found = false;
    Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
    std::vector<double> positions;
    std::vector<GraspContact> contacts;
    GraspQuality quality;
    int touching = 0;  // parts of the hand (fingers, the palm) in contact
    double gap = 0, closure = 0;
    bool better_than(const Candidate& other) const {
      if (!found) return false;
      if (!other.found) return true;
      if (quality.force_closure != other.quality.force_closure) return quality.force_closure;
      if (quality.force_closure) return quality.epsilon > other.quality.epsilon;
      return touching > other.touching;
    }
  };

  std::string link_name(int link) const { return model_->description.links[static_cast<std::size_t>(link)].name; }

  // The links under the palm that the hand's joints (or fixed joints) carry, parents first.
  void read_links(const ChainInfo& chain) {
    const auto& d = model_->description;
    auto slot_of = [&](int joint_vector_index) {
      for (std::size_t i = 0; i < chain.joints.size(); ++i)
        if (chain.joints[i] == joint_vector_index) return static_cast<int>(i);
      return -1;
    };
    Link palm;
    palm.link = palm_link_;
    links_.push_back(palm);
    for (std::size_t l = 0; l < links_.size(); ++l) {
      for (const auto& joint : d.joints) {
        if (joint.parent_link != links_[l].link) continue;
        Link child;
        child.link = joint.child_link;
        child.parent = static_cast<int>(l);
        child.joint = static_cast<int>(&joint - d.joints.data());
        if (joint.type != JointType::fixed) {
          child.slot = slot_of(joint.driver());
          if (child.slot < 0) continue;  // moved by a joint that is not the hand's: not part of it
        }
        child.finger = links_[l].finger >= 0 ? links_[l].finger : child.slot >= 0 ? fingers_++ : -1;
        links_.push_back(child);
      }
    }
    for (auto& link : links_)
      for (const auto& geometry : d.links[static_cast<std::size_t>(link.link)].collision) {
        const auto made = detail::make_geometry(geometry.shape, who_ + ", link '" + link_name(link.link) + "'",
                                                model_->mesh_collision);
        link.pieces.push_back({geometry.origin, geometry.origin * made.center, geometry.shape, made.fcl});
      }
  }

  // The pairs of hand pieces a finger closing must not bring together: one piece of each finger
  // against every piece of the palm and of the other fingers, unless the robot allows the links'
  // contact or the pieces touch already when the hand is open.
  void read_hand_pairs(const AllowedCollisions& allowed, const std::vector<Eigen::Isometry3d>& open_poses) {
    const bool sized = allowed.link_count() == static_cast<int>(model_->description.links.size());
    const AllowedCollisions adjacent = adjacent_link_pairs(model_->description);
    for (std::size_t a = 0; a < links_.size(); ++a) {
      if (links_[a].finger < 0) continue;
      for (std::size_t b = 0; b < links_.size(); ++b) {
        if (links_[b].finger == links_[a].finger || (links_[b].finger >= 0 && b < a)) continue;  // each pair once
        const int la = links_[a].link, lb = links_[b].link;
        if (adjacent.allowed(la, lb) || (sized && allowed.allowed(la, lb))) continue;
        for (std::size_t i = 0; i < links_[a].pieces.size(); ++i)
          for (std::size_t j = 0; j < links_[b].pieces.size(); ++j)
            if (!touching(a, i, open_poses[a], b, j, open_poses[b]))
              pairs_.push_back({static_cast<int>(a), static_cast<int>(i), static_cast<int>(b), static_cast<int>(j)});
      }
    }
    checked_.assign(static_cast<std::size_t>(fingers_), 0);
    for (const auto& pair : pairs_)
      for (int l : {pair.a, pair.b})
        if (links_[static_cast<std::size_t>(l)].finger >= 0)
          checked_[static_cast<std::size_t>(links_[static_cast<std::size_t>(l)].finger)] = 1;
  }
  // Whether piece `i` of hand link `a` at `pose_a` touches piece `j` of link `b` at `pose_b` (palm frame).
  bool touching(std::size_t a, std::size_t i, const Eigen::Isometry3d& pose_a, std::size_t b, std::size_t j,
                const Eigen::Isometry3d& pose_b) const {
    const Piece& p = links_[a].pieces[i];
    const Piece& q = links_[b].pieces[j];
    const fcl::CollisionObjectd first(p.fcl, detail::fcl_transform(pose_a * p.origin));
    const fcl::CollisionObjectd second(q.fcl, detail::fcl_transform(pose_b * q.origin));
    if (!first.getAABB().overlap(second.getAABB())) return false;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    return fcl::collide(&first, &second, request, result) > 0;
  }
  // Whether finger `f`, with the hand at `q`, touches another part of the hand (see read_hand_pairs()).
  bool meets_hand(int f, const std::vector<double>& q) const {
    if (!checked_[static_cast<std::size_t>(f)]) return false;
    const auto at = poses(q);
    for (const auto& pair : pairs_) {
      const auto a = static_cast<std::size_t>(pair.a), b = static_cast<std::size_t>(pair.b);
      if (links_[a].finger != f && links_[b].finger != f) continue;
      if (touching(a, static_cast<std::size_t>(pair.i), at[a], b, static_cast<std::size_t>(pair.j), at[b])) return true;
    }
    return false;
  }

  // The hand's joints (chain slots) on the closing line: `s` of the way from open to closed.
  std::vector<double> mix(double s) const {
    std::vector<double> q(open_.size());
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = open_[i] + s * (closed_[i] - open_[i]);
    return q;
  }
  // Every hand link's pose in the palm frame at chain positions `q`.
  std::vector<Eigen::Isometry3d> poses(const std::vector<double>& q) const {
    const auto& d = model_->description;
    std::vector<Eigen::Isometry3d> out(links_.size(), Eigen::Isometry3d::Identity());
    for (std::size_t l = 1; l < links_.size(); ++l) {
      const auto& joint = d.joints[static_cast<std::size_t>(links_[l].joint)];
      Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
      if (links_[l].slot >= 0) {
        double value = q[static_cast<std::size_t>(links_[l].slot)];
        if (joint.follows())
          value = std::clamp(joint.mimic_multiplier * value + joint.mimic_offset, joint.lower, joint.upper);
        if (joint.type == JointType::prismatic)
          motion.translate(joint.axis * value);
        else
          motion.rotate(Eigen::AngleAxisd(value, joint.axis));
      }
      out[l] = out[static_cast<std::size_t>(links_[l].parent_index())] * joint.origin * motion;
    }
    return out;
  }

  // The smallest gap between the object and the hand's links that `which` selects (-1: overlap),
  // with the palm at `palm` and the hand at `q`.
  template <class Which>
  double gap(const fcl::CollisionObjectd& target, const Eigen::Isometry3d& palm, const std::vector<double>& q,
             Which which) const {
    const auto at = poses(q);
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t l = 0; l < links_.size(); ++l) {
      if (!which(links_[l])) continue;
      for (const auto& piece : links_[l].pieces) {
        nearest = std::min(nearest, distance_to(target, palm * at[l] * piece.origin, piece));
        if (nearest < 0) return nearest;
      }
    }
    return nearest;
  }

  // One candidate: the hand turned `angle` about the object's axis (`sign`: which way up).
  Candidate attempt(const WorldObject& object, const fcl::CollisionObjectd& target, double angle, double sign,
                    double contact) const {
    Candidate c;
    const Eigen::Matrix3d axes = object.pose.linear();
    const Eigen::Vector3d along = sign * axes.col(2);
    const Eigen::Vector3d heading = std::cos(angle) * axes.col(0) + std::sin(angle) * axes.col(1);
    Eigen::Matrix3d hand_basis, world_basis;
    hand_basis << axis_, inward_, axis_.cross(inward_);
    world_basis << along, heading, along.cross(heading);
    const Eigen::Matrix3d rotation = world_basis * hand_basis.transpose();
    // The object's centre on the line through the fingers' middle, `depth` along the way in.
    auto palm_at = [&](double depth) {
      Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
      palm.linear() = rotation;
      palm.translation() = object.pose.translation() - rotation * (middle_ + depth * inward_);
      return palm;
    };
    auto any = [](const Link&) { return true; };
    // As deep as it goes into the open hand: from the fingers' middle, out until it fits, or in
    // towards the palm until it touches, in 4 mm steps, then bisected.
    auto fits = [&](double depth) { return gap(target, palm_at(depth), open_, any) >= contact; };
    const double reach = 0.25, deepest = -(middle_ - palm_centre_).norm();
    double free = 0, blocked = 0;
    if (fits(0)) {
      for (blocked = -4e-3; blocked >= deepest && fits(blocked); blocked -= 4e-3) free = blocked;
      if (blocked < deepest) blocked = free;  // nothing in the way down to the palm's centre
    } else {
      for (free = 4e-3; free <= reach && !fits(free); free += 4e-3) blocked = free;
      if (free > reach) return c;
    }
    for (int i = 0; i < 30 && blocked != free; ++i) {
      const double mid = 0.5 * (blocked + free);
      (fits(mid) ? free : blocked) = mid;
    }
    c.fits = true;
    c.palm = palm_at(free);
    // Each finger closes on its own until it touches.
    c.positions = open_;
    std::vector<char> touched(static_cast<std::size_t>(fingers_) + 1, 0);
    double closure = 0;
    for (int f = 0; f < fingers_; ++f) {
      auto finger = [f](const Link& link) { return link.finger == f; };
      auto with = [&](double s) {
        std::vector<double> q = c.positions;
        for (std::size_t l = 0; l < links_.size(); ++l)
          if (links_[l].finger == f && links_[l].slot >= 0) {
            const auto i = static_cast<std::size_t>(links_[l].slot);
            q[i] = open_[i] + s * (closed_[i] - open_[i]);
          }
        return q;
      };
      // Free: clear of the object by `contact`, and of the rest of the hand.
      auto free = [&](double s) {
        const auto q = with(s);
        return gap(target, c.palm, q, finger) >= contact && !meets_hand(f, q);
      };
      double open = 0, shut = -1;
      for (int k = 1; k <= 32; ++k) {
        const double s = k / 32.0;
        if (!free(s)) {
          shut = s;
          break;
        }
        open = s;
      }
      if (shut > 0) {
        for (int i = 0; i < 30; ++i) {
          const double mid = 0.5 * (open + shut);
          (free(mid) ? open : shut) = mid;
        }
        // Stopped by the object (not by the hand): it touches.
        if (gap(target, c.palm, with(shut), finger) < contact) touched[static_cast<std::size_t>(f)] = 1;
      }
      c.positions = with(open);
      closure += open / fingers_;
    }
    c.closure = closure;
    // The contacts, from every part of the hand near the object.
    const auto at = poses(c.positions);
    c.gap = std::numeric_limits<double>::infinity();
    for (std::size_t l = 0; l < links_.size(); ++l)
      for (const auto& piece : links_[l].pieces) {
        const Eigen::Isometry3d pose = c.palm * at[l] * piece.origin;
        Eigen::Vector3d on_piece;
        const double d = distance_to(target, pose, piece, &on_piece);
        if (d < 0) return c;  // closing one finger pushed another part into it: not a grasp
        if (!(d <= contact + 1.5e-3)) continue;
        Eigen::Vector3d nearest, outward;
        const double surface = surface_distance(object.shape, object.pose, on_piece, nearest, outward);
        if (!(std::abs(surface) <= contact + 1.5e-3)) continue;
        c.contacts.push_back({nearest, -outward, friction_});
        touched[links_[l].finger >= 0 ? static_cast<std::size_t>(links_[l].finger) : touched.size() - 1] = 1;
        c.gap = std::min(c.gap, d);
      }
    c.touching = static_cast<int>(std::count(touched.begin(), touched.end(), 1));
    if (c.touching < 2) return c;
    c.quality = grasp_quality(c.contacts, object.pose.translation(), torque_scale_of(object.shape));
    c.found = true;
    return c;
  }

  // Distance from `piece` at world pose `pose` to `object`; -1 when they overlap. `on_piece`
  // (optional) gets the piece's point nearest the object.
  static double distance_to(const fcl::CollisionObjectd& object, const Eigen::Isometry3d& pose, const Piece& piece,
                            Eigen::Vector3d* on_piece = nullptr) {
    fcl::CollisionObjectd a(piece.fcl, detail::fcl_transform(pose));
    fcl::CollisionRequestd collision_request;
    fcl::CollisionResultd collision_result;
    if (fcl::collide(&a, &object, collision_request, collision_result) > 0) return -1;
    fcl::DistanceRequestd request(on_piece != nullptr);
    fcl::DistanceResultd result;
    fcl::distance(&a, &object, request, result);
    if (on_piece) *on_piece = result.nearest_points[0];
    return result.min_distance;
  }

  const RobotModel<R>* model_;
  ChainId hand_;
  std::string who_;
  int palm_link_ = -1;
  std::vector<double> open_, closed_;
  std::vector<Link> links_;  // links_[0] is the palm
  // Hand pieces that must not meet: piece i of links_[a] (a finger's) and piece j of links_[b].
  struct PiecePair {
    int a, i, b, j;
  };
  std::vector<PiecePair> pairs_;
  std::vector<char> checked_;  // by finger: it has pairs to check
  int fingers_ = 0;
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();        // the fingers' mean joint axis (palm frame)
  Eigen::Vector3d inward_ = Eigen::Vector3d::UnitX();      // from the palm towards the fingers' middle
  Eigen::Vector3d middle_ = Eigen::Vector3d::Zero();       // the fingers' middle, half closed
  Eigen::Vector3d palm_centre_ = Eigen::Vector3d::Zero();  // the middle of the palm's own geometry
  double friction_ = 0.5;
};

}  // namespace taskmatrix::collision
