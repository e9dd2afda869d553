#pragma once
/// \file kinematics.hpp
/// The fast kinematics policy: forward kinematics of every link in one pass over the tree, in
/// plain Eigen, allocation-free once its data is sized.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/skill/detail/kinematics_math.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

namespace taskmatrix {

/// Mutable results of the kinematics algorithms for one robot (the Pinocchio `Data`), sized once,
/// with the model's joints compiled for them: each joint's motion specialised by axis, and for the
/// one-chain algorithms the fixed joints folded into the next moving one.
template <class R>
struct KinematicsData {
  /// A rigid transform in the robot's scalar.
  using Transform = Eigen::Transform<robot_scalar<R>, 3, Eigen::Isometry>;
  std::vector<Transform> link_pose;  ///< world pose of every link, indexed like the description

  /// One link's joint, compiled: how the link's frame follows from its parent's, and from its anchor's.
  struct Step {
    using Matrix3 = Eigen::Matrix<robot_scalar<R>, 3, 3>;
    using Vector3 = Eigen::Matrix<robot_scalar<R>, 3, 1>;
    Matrix3 rotation = Matrix3::Identity();                   ///< joint origin in the parent link's frame
    Vector3 translation = Vector3::Zero();                    ///< joint origin in the parent link's frame
    Matrix3 folded_rotation = Matrix3::Identity();            ///< joint origin in the anchor's frame
    Vector3 folded_translation = Vector3::Zero();             ///< joint origin in the anchor's frame
    Vector3 axis = Vector3::UnitZ();                          ///< unit joint axis, child frame
    robot_scalar<R> sign = 1;                                 ///< +-1 when the axis is a coordinate axis
    detail::JointMotion motion = detail::JointMotion::fixed;  ///< how the joint moves
    int column_a = 0, column_b = 1;                           ///< the rotation columns a coordinate-axis turn mixes
    int origin_a = -1, origin_b = -1;                  ///< the same for an origin rotation about one axis (-1: other)
    int folded_a = -1, folded_b = -1;                  ///< the same for the folded origin
    bool turns = false, shifts = false;                ///< the origin's rotation is not identity; it translates
    bool folded_turns = false, folded_shifts = false;  ///< the same for the folded origin
    int index = -1;   ///< joint-vector index that moves it (a mimic joint's leader; -1: fixed)
    int parent = -1;  ///< parent link
    int anchor = -1;  ///< nearest ancestor link that a moving joint (or nothing: the root) carries
    // Last, so that the fields every pass reads keep their places: only robots with mimic joints read these.
    bool follows = false;                        ///< a mimic joint: its value is multiplier * q(index) + offset
    robot_scalar<R> multiplier = 1, offset = 0;  ///< a mimic joint's rule
  };
  std::vector<Step> steps;      ///< one per link, indexed like the description (steps[0]: the root)
  std::vector<int> turning;     ///< the links whose joints turn, in order
  std::vector<int> paths;       ///< each link's path of anchors up to the root (root excluded), the link first
  std::vector<int> path_start;  ///< where each link's path starts in `paths` (one more: the end)
  std::vector<robot_scalar<R>> angles, sines, cosines;  ///< forward_kinematics' scratch (per link)
  bool any_follows = false;  ///< some step is a mimic joint (else the passes skip the mimic rules)

  /// Sizes the data for `model`.
  explicit KinematicsData(const RobotModel<R>& model)
      : link_pose(model.description.links.size(), Transform::Identity()),
        steps(model.description.links.size()),
        angles(model.description.links.size(), 0),
        sines(model.description.links.size(), 0),
        cosines(model.description.links.size(), 1) {
    using scalar = robot_scalar<R>;
    const auto& links = model.description.links;
    const auto& joints = model.description.joints;
    for (std::size_t l = 1; l < links.size(); ++l) {
      const auto& joint = joints[static_cast<std::size_t>(links[l].parent_joint)];
      Step& step = steps[l];
      double sign = 1;
      step.motion = detail::joint_motion(joint, sign);
      step.sign = static_cast<scalar>(sign);
      step.index = step.motion == detail::JointMotion::fixed ? -1 : joint.driver();
      step.follows = step.motion != detail::JointMotion::fixed && joint.follows();
      step.multiplier = static_cast<scalar>(joint.mimic_multiplier);
      step.offset = static_cast<scalar>(joint.mimic_offset);
      any_follows = any_follows || step.follows;
      step.parent = joint.parent_link;
      step.rotation = joint.origin.linear().template cast<scalar>();
      step.translation = joint.origin.translation().template cast<scalar>();
      step.axis = joint.axis.template cast<scalar>();
      const Step& parent = steps[static_cast<std::size_t>(step.parent)];
      if (step.parent == 0 || parent.motion != detail::JointMotion::fixed) {
        step.anchor = step.parent;
        step.folded_rotation = step.rotation;
        step.folded_translation = step.translation;
      } else {  // the parent hangs from its anchor by fixed joints only: fold them in
        step.anchor = parent.anchor;
        step.folded_rotation = parent.folded_rotation * step.rotation;
        step.folded_translation = parent.folded_rotation * step.translation + parent.folded_translation;
      }
      if (step.motion == detail::JointMotion::turn_x) {
        step.column_a = 1;
        step.column_b = 2;
      } else if (step.motion == detail::JointMotion::turn_y) {
        step.column_a = 2;
        step.column_b = 0;
      }
      detail::coordinate_turn(step.rotation, step.origin_a, step.origin_b);
      detail::coordinate_turn(step.folded_rotation, step.folded_a, step.folded_b);
      if (step.motion != detail::JointMotion::fixed && step.motion != detail::JointMotion::slide)
        turning.push_back(static_cast<int>(l));
      step.turns = step.rotation != Step::Matrix3::Identity();
      step.shifts = step.translation != Step::Vector3::Zero();
      step.folded_turns = step.folded_rotation != Step::Matrix3::Identity();
      step.folded_shifts = step.folded_translation != Step::Vector3::Zero();
    }
    path_start.reserve(links.size() + 1);
    for (std::size_t l = 0; l < links.size(); ++l) {
      path_start.push_back(static_cast<int>(paths.size()));
      for (int a = static_cast<int>(l); a > 0; a = steps[static_cast<std::size_t>(a)].anchor) paths.push_back(a);
    }
    path_start.push_back(static_cast<int>(paths.size()));
  }
};

namespace detail {
/// The position of a compiled step's joint at `q`: a mimic joint's from its leader. `Mimic` false
/// (a robot without mimic joints: KinematicsData::any_follows) reads q alone.
template <class R, bool Mimic, class Derived>
EIGEN_ALWAYS_INLINE robot_scalar<R> step_value(const typename KinematicsData<R>::Step& step,
                                               const Eigen::MatrixBase<Derived>& q) noexcept {
  const auto value = static_cast<robot_scalar<R>>(q(step.index));
  if constexpr (Mimic)
    return step.follows ? step.multiplier * value + step.offset : value;
  else
    return value;
}

/// The path of anchors from `link` up to the root (root excluded), `link` first, as compiled in
/// `data`, into `path`; its length, or -1 when longer than 64 (the passes' stack arrays).
template <class R>
int anchor_path(const KinematicsData<R>& data, int link, const int*& path) noexcept {
  const auto l = static_cast<std::size_t>(link);
  path = data.paths.data() + data.path_start[l];
  const int length = data.path_start[l + 1] - data.path_start[l];
  return length <= 64 ? length : -1;
}

/// A frame as plain numbers (what the compiled passes compose): rotation column-major, position.
template <class S>
struct Frame {
  S r[9];
  S p[3];
};

template <class S, class Transform>
EIGEN_ALWAYS_INLINE void load(const Transform& t, Frame<S>& f) noexcept {
  const S* d = t.data();  // 4 x 4, column-major
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) f.r[j * 3 + i] = d[j * 4 + i];
  for (int i = 0; i < 3; ++i) f.p[i] = d[12 + i];
}
template <class S, class Transform>
EIGEN_ALWAYS_INLINE void store(const Frame<S>& f, Transform& t) noexcept {
  S* d = t.data();
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) d[j * 4 + i] = f.r[j * 3 + i];
  for (int i = 0; i < 3; ++i) d[12 + i] = f.p[i];
  d[3] = d[7] = d[11] = 0;
  d[15] = 1;
}
template <class S>
EIGEN_ALWAYS_INLINE void base_frame(const BasePose& base, double height, Frame<S>& f) noexcept {
  Eigen::Matrix<S, 3, 3> rotation;
  Eigen::Matrix<S, 3, 1> position;
  base_frame(base, height, rotation, position);
  for (int i = 0; i < 9; ++i) f.r[i] = rotation.data()[i];
  for (int i = 0; i < 3; ++i) f.p[i] = position(i);
}

/// sines[i] (times the axis sign) and cosines[i] of the joint angles at `q` of the turning steps
/// of `path` (others: 0 and 1), computed together.
template <class R, bool Mimic, class Derived>
EIGEN_ALWAYS_INLINE void path_angles(const KinematicsData<R>& data, const int* path, int length,
                                     const Eigen::MatrixBase<Derived>& q, robot_scalar<R>* sines,
                                     robot_scalar<R>* cosines) {
  using S = robot_scalar<R>;
  S angles[64], s[64], c[64];
  int where[64], count = 0;
  angles[0] = 0;
  for (int i = 0; i < length; ++i) {
    const auto& step = data.steps[static_cast<std::size_t>(path[i])];
    if (step.motion == JointMotion::fixed || step.motion == JointMotion::slide) {
      sines[i] = 0;
      cosines[i] = 1;
      continue;
    }
    angles[count] = step_value<R, Mimic>(step, q);
    where[count++] = i;
  }
  sin_cos_n(angles, s, c, count);
  for (int k = 0; k < count; ++k) {
    sines[where[k]] = s[k] * data.steps[static_cast<std::size_t>(path[where[k]])].sign;
    cosines[where[k]] = c[k];
  }
}

/// f = f * (the step's origin) * (its joint's motion: sine `s` (times the axis sign) and cosine `c`
/// of a turn, or the slide at `q`). An identity origin rotation and a zero origin translation are
/// skipped (multiplying by them changes no bit).
template <class R, bool Mimic, class Derived>
EIGEN_ALWAYS_INLINE void compose(const typename KinematicsData<R>::Step& step, bool folded,
                                 const Eigen::MatrixBase<Derived>& q, robot_scalar<R> s, robot_scalar<R> c,
                                 Frame<robot_scalar<R>>& f) {
  using S = robot_scalar<R>;
  if (folded ? step.folded_shifts : step.shifts) {
    const S* t = folded ? step.folded_translation.data() : step.translation.data();
    for (int i = 0; i < 3; ++i) f.p[i] += f.r[i] * t[0] + f.r[3 + i] * t[1] + f.r[6 + i] * t[2];
  }
  const int oa = folded ? step.folded_a : step.origin_a;
  if (!(folded ? step.folded_turns : step.turns)) {
    // an identity: nothing to do
  } else if (oa >= 0) {
    const int ob = folded ? step.folded_b : step.origin_b;
    const auto& o = folded ? step.folded_rotation : step.rotation;
    mix_columns(f.r, oa, ob, o(oa, oa), o(ob, oa));
  } else {
    const S* o = folded ? step.folded_rotation.data() : step.rotation.data();
    S n[9];
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        n[j * 3 + i] = f.r[i] * o[j * 3] + f.r[3 + i] * o[j * 3 + 1] + f.r[6 + i] * o[j * 3 + 2];
    for (int i = 0; i < 9; ++i) f.r[i] = n[i];
  }
  switch (step.motion) {
    case JointMotion::fixed:
      return;
    case JointMotion::slide: {
      const S value = step_value<R, Mimic>(step, q);
      const S a[3] = {step.axis.x() * value, step.axis.y() * value, step.axis.z() * value};
      for (int i = 0; i < 3; ++i) f.p[i] += f.r[i] * a[0] + f.r[3 + i] * a[1] + f.r[6 + i] * a[2];
      return;
    }
    case JointMotion::turn_axis: {
      Eigen::Map<Eigen::Matrix<S, 3, 3>> rotation(f.r);
      const Eigen::Matrix<S, 3, 1>& axis = step.axis;
      rotation = (rotation * rodrigues(axis, c, s)).eval();
      return;
    }
    default:
      mix_columns(f.r, step.column_a, step.column_b, c, s);
  }
}

/// True when `data` was compiled for `model`'s links.
template <class R>
bool compiled_for(const RobotModel<R>& model, const KinematicsData<R>& data) noexcept {
  return data.steps.size() == model.description.links.size() && data.link_pose.size() == data.steps.size() &&
         data.sines.size() == data.steps.size() && data.cosines.size() == data.steps.size() &&
         data.angles.size() == data.steps.size() && data.path_start.size() == data.steps.size() + 1;
}
}  // namespace detail

/// The child link's frame in the parent link's frame for joint `joint` at joint positions `q`.
template <class R, class Derived>
typename KinematicsData<R>::Transform joint_transform(const JointDescription& joint,
                                                      const Eigen::MatrixBase<Derived>& q) {
  using scalar = robot_scalar<R>;
  typename KinematicsData<R>::Transform local = joint.origin.template cast<scalar>();
  double sign = 1;
  const detail::JointMotion motion = detail::joint_motion(joint, sign);
  if (motion == detail::JointMotion::slide) {
    local.translate(joint.axis.template cast<scalar>() * static_cast<scalar>(joint.position_in(q)));
  } else if (motion != detail::JointMotion::fixed) {
    Eigen::Matrix<scalar, 3, 3> rotation = local.linear();
    detail::apply_turn(motion, static_cast<scalar>(sign),
                       Eigen::Matrix<scalar, 3, 1>(joint.axis.template cast<scalar>()),
                       static_cast<scalar>(joint.position_in(q)), rotation);
    local.linear() = rotation;
  }
  return local;
}

namespace detail {
// forward_kinematics() with `data` compiled for `model`: the angles first, all at once
// (independent: they overlap), then the frames parents-first. `Mimic`: some joint follows another.
template <class R, bool Mimic, class Derived>
void forward_pass(const RobotModel<R>& model, KinematicsData<R>& data, const Eigen::MatrixBase<Derived>& q,
                  const BasePose& base) {
  using scalar = robot_scalar<R>;
  const auto& links = model.description.links;
  const std::size_t n = links.size();
  const int turning = static_cast<int>(data.turning.size());
  for (int k = 0; k < turning; ++k)
    data.angles[static_cast<std::size_t>(k)] = detail::step_value<R, Mimic>(
        data.steps[static_cast<std::size_t>(data.turning[static_cast<std::size_t>(k)])], q);
  detail::sin_cos_n(data.angles.data(), data.sines.data(), data.cosines.data(), turning);
  for (int k = turning - 1; k >= 0; --k) {  // to the links' places (k <= link: no overwrite)
    const auto l = static_cast<std::size_t>(data.turning[static_cast<std::size_t>(k)]);
    const scalar sine = data.sines[static_cast<std::size_t>(k)], cosine = data.cosines[static_cast<std::size_t>(k)];
    data.sines[l] = sine * data.steps[l].sign;
    data.cosines[l] = cosine;
  }
  detail::Frame<scalar> frame;
  detail::base_frame(base, model.base.height, frame);
  detail::store(frame, data.link_pose[0]);
  for (std::size_t l = 1; l < n; ++l) {
    const auto& step = data.steps[l];
    detail::load(data.link_pose[static_cast<std::size_t>(step.parent)], frame);
    detail::compose<R, Mimic>(step, false, q, data.sines[l], data.cosines[l], frame);
    detail::store(frame, data.link_pose[l]);
  }
}
}  // namespace detail

/// World poses of every link for joint positions `q` and base pose `base`, into `data.link_pose`.
/// Visits the links parents-first, each joint's motion specialised by axis; no allocation.
template <class R, class Derived>
void forward_kinematics(const RobotModel<R>& model, KinematicsData<R>& data, const Eigen::MatrixBase<Derived>& q,
                        const BasePose& base) {
  using scalar = robot_scalar<R>;
  const auto& links = model.description.links;
  if (!detail::compiled_for(model, data)) {  // data from another model: the description itself
    const auto& joints = model.description.joints;
    data.link_pose[0] = base.transform(model.base.height).template cast<scalar>();
    for (std::size_t l = 1; l < links.size(); ++l) {
      const auto& joint = joints[static_cast<std::size_t>(links[l].parent_joint)];
      data.link_pose[l] = data.link_pose[static_cast<std::size_t>(joint.parent_link)] * joint_transform<R>(joint, q);
    }
    return;
  }
  if (data.any_follows)
    detail::forward_pass<R, true>(model, data, q, base);
  else
    detail::forward_pass<R, false>(model, data, q, base);
}

/// World pose of one link for joint positions `q` and base pose `base`, composing only the joints
/// between it and the root (cheaper than forward_kinematics when one frame is wanted). No allocation.
template <class R, class Derived>
typename KinematicsData<R>::Transform link_pose(const RobotModel<R>& model, int link,
                                                const Eigen::MatrixBase<Derived>& q, const BasePose& base) {
  using scalar = robot_scalar<R>;
  using Transform = typename KinematicsData<R>::Transform;
  const auto& links = model.description.links;
  const auto& joints = model.description.joints;
  Transform pose = Transform::Identity();
  for (int l = link; l > 0;) {
    const auto& joint = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(l)].parent_joint)];
    pose = joint_transform<R>(joint, q) * pose;
    l = joint.parent_link;
  }
  Eigen::Matrix<scalar, 3, 3> rotation;
  Eigen::Matrix<scalar, 3, 1> position;
  detail::base_frame(base, model.base.height, rotation, position);
  Transform root = Transform::Identity();
  root.linear() = rotation;
  root.translation() = position;
  return root * pose;
}

namespace detail {
// The compiled link_pose(): the moving joints of `path` (its `length` anchors) composed from the root.
template <class R, bool Mimic, class Derived>
typename KinematicsData<R>::Transform path_pose(const RobotModel<R>& model, const KinematicsData<R>& data,
                                                const int* path, int length, const Eigen::MatrixBase<Derived>& q,
                                                const BasePose& base) {
  using scalar = robot_scalar<R>;
  scalar sines[64], cosines[64];
  path_angles<R, Mimic>(data, path, length, q, sines, cosines);
  Frame<scalar> frame;
  base_frame(base, model.base.height, frame);
  for (int i = length - 1; i >= 0; --i)
    compose<R, Mimic>(data.steps[static_cast<std::size_t>(path[i])], true, q, sines[i], cosines[i], frame);
  typename KinematicsData<R>::Transform pose;
  store(frame, pose);
  return pose;
}
}  // namespace detail

/// World pose of one link for joint positions `q` and base pose `base`, from the joints compiled
/// in `data` (fixed joints folded, motions specialised by axis): only the moving joints between
/// the link and the root are composed. Leaves `data.link_pose` as it was. No allocation.
template <class R, class Derived>
typename KinematicsData<R>::Transform link_pose(const RobotModel<R>& model, const KinematicsData<R>& data, int link,
                                                const Eigen::MatrixBase<Derived>& q, const BasePose& base) {
  const int* path = nullptr;
  const int length = detail::compiled_for(model, data) ? detail::anchor_path(data, link, path) : -1;
  if (length < 0) return link_pose(model, link, q, base);
  return data.any_follows ? detail::path_pose<R, true>(model, data, path, length, q, base)
                          : detail::path_pose<R, false>(model, data, path, length, q, base);
}

/// A 6 x dof Jacobian: rows 0-2 linear velocity of a point, rows 3-5 angular velocity, world frame.
template <class R>
using LinkJacobian = Eigen::Matrix<robot_scalar<R>, 6, robot_dof<R>>;

/// True when joint-vector index `joint` moves `link` (it, or a mimic joint following it, lies on
/// the path from the root). A mimic joint's own index moves nothing.
template <class R>
bool joint_moves_link(const RobotModel<R>& model, int joint, int link) noexcept {
  const auto& links = model.description.links;
  const auto& joints = model.description.joints;
  for (int l = link; l > 0;) {
    const auto& parent = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(l)].parent_joint)];
    if (parent.type != JointType::fixed && parent.driver() == joint) return true;
    l = parent.parent_link;
  }
  return false;
}

/// Geometric Jacobian of the point `point` (in `link`'s frame) on `link`, in the world frame,
/// from poses already in `data` (run forward_kinematics first). Columns of joints that do not move
/// the link are zero; a mimic joint's motion is in its leader's column (times its multiplier), its
/// own column zero. Allocation-free: walks from the link to the root.
template <class R, class Point>
void link_jacobian(const RobotModel<R>& model, const KinematicsData<R>& data, int link,
                   const Eigen::MatrixBase<Point>& point, LinkJacobian<R>& jacobian) {
  using scalar = robot_scalar<R>;
  using Vector3 = Eigen::Matrix<scalar, 3, 1>;
  jacobian.setZero(6, model.dof());
  const auto& links = model.description.links;
  const auto& joints = model.description.joints;
  const Vector3 p = data.link_pose[static_cast<std::size_t>(link)] * point.template cast<scalar>();
  for (int l = link; l > 0;) {
    const auto& joint = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(l)].parent_joint)];
    if (joint.type != JointType::fixed) {
      // The joint frame is the child link frame: its axis in the world is the child's rotation of it.
      const auto& frame = data.link_pose[static_cast<std::size_t>(joint.child_link)];
      const Vector3 axis = frame.linear() * joint.axis.template cast<scalar>();
      const int column = joint.driver();
      const auto rate = static_cast<scalar>(joint.follows() ? joint.mimic_multiplier : 1.0);
      if (joint.type == JointType::revolute) {
        jacobian.template block<3, 1>(0, column) += rate * axis.cross(p - frame.translation());
        jacobian.template block<3, 1>(3, column) += rate * axis;
      } else {
        jacobian.template block<3, 1>(0, column) += rate * axis;
      }
    }
    l = joint.parent_link;
  }
}

namespace detail {
// chain_pose_and_jacobian() along the compiled `path` (its `length` anchors from `link` up).
template <class R, bool Mimic, class Derived, class Point>
void path_pose_and_jacobian(const RobotModel<R>& model, KinematicsData<R>& data, const int* path, int length,
                            const Eigen::MatrixBase<Point>& point, const Eigen::MatrixBase<Derived>& q,
                            const BasePose& base, LinkJacobian<R>& jacobian) {
  using scalar = robot_scalar<R>;
  using Vector3 = Eigen::Matrix<scalar, 3, 1>;
  scalar sines[64], cosines[64];
  path_angles<R, Mimic>(data, path, length, q, sines, cosines);
  Frame<scalar> frame;
  base_frame(base, model.base.height, frame);
  store(frame, data.link_pose[0]);
  Vector3 axes[64], origins[64];
  for (int i = length - 1; i >= 0; --i) {
    const auto l = static_cast<std::size_t>(path[i]);
    const auto& step = data.steps[l];
    compose<R, Mimic>(step, true, q, sines[i], cosines[i], frame);
    store(frame, data.link_pose[l]);
    const Eigen::Map<const Eigen::Matrix<scalar, 3, 3>> rotation(frame.r);
    switch (step.motion) {  // the joint axis in the world: the child's rotation of it
      case JointMotion::turn_x:
        axes[i] = step.sign * rotation.col(0);
        break;
      case JointMotion::turn_y:
        axes[i] = step.sign * rotation.col(1);
        break;
      case JointMotion::turn_z:
        axes[i] = step.sign * rotation.col(2);
        break;
      case JointMotion::fixed:
        break;
      default:
        axes[i].noalias() = rotation * step.axis;
    }
    origins[i] = Eigen::Map<const Vector3>(frame.p);
  }
  const Eigen::Map<const Eigen::Matrix<scalar, 3, 3>> rotation(frame.r);
  const Eigen::Map<const Vector3> position(frame.p);
  jacobian.setZero(6, model.dof());
  const Vector3 p = rotation * point.template cast<scalar>() + position;
  for (int i = 0; i < length; ++i) {
    const auto& step = data.steps[static_cast<std::size_t>(path[i])];
    if (step.motion == JointMotion::fixed) continue;
    if constexpr (Mimic) {
      if (step.follows) {  // a mimic joint moves with its leader: its motion adds to the leader's column
        if (step.motion == JointMotion::slide) {
          jacobian.template block<3, 1>(0, step.index) += step.multiplier * axes[i];
        } else {
          jacobian.template block<3, 1>(0, step.index) += step.multiplier * axes[i].cross(p - origins[i]);
          jacobian.template block<3, 1>(3, step.index) += step.multiplier * axes[i];
        }
      } else if (step.motion == JointMotion::slide) {  // a leader's column may already hold a follower's
        jacobian.template block<3, 1>(0, step.index) += axes[i];
      } else {
        jacobian.template block<3, 1>(0, step.index) += axes[i].cross(p - origins[i]);
        jacobian.template block<3, 1>(3, step.index) += axes[i];
      }
    } else if (step.motion == JointMotion::slide) {
      jacobian.template block<3, 1>(0, step.index) = axes[i];
    } else {
      jacobian.template block<3, 1>(0, step.index) = axes[i].cross(p - origins[i]);
      jacobian.template block<3, 1>(3, step.index) = axes[i];
    }
  }
}
}  // namespace detail

/// Geometric Jacobian of `point` (in `link`'s frame) on `link` at joint positions `q`, base `base`,
/// forward kinematics included and computed only along the path from the root to the link (no
/// whole-body pass), from the joints compiled in `data`: fixed joints folded, motions specialised
/// by axis. The poses of the link and of the links its path's moving joints carry are written
/// into `data.link_pose` (the other entries, fixed links of the path included, are left as they
/// were). Returns the link's world pose. Allocation-free.
template <class R, class Derived, class Point>
typename KinematicsData<R>::Transform chain_pose_and_jacobian(const RobotModel<R>& model, KinematicsData<R>& data,
                                                              int link, const Eigen::MatrixBase<Point>& point,
                                                              const Eigen::MatrixBase<Derived>& q, const BasePose& base,
                                                              LinkJacobian<R>& jacobian) {
  const int* path = nullptr;
  const int length = detail::compiled_for(model, data) ? detail::anchor_path(data, link, path) : -1;
  if (length < 0) {  // a chain deeper than the stack path, or data of another model: the whole-body pass
    forward_kinematics(model, data, q, base);
    link_jacobian(model, data, link, point, jacobian);
    return data.link_pose[static_cast<std::size_t>(link)];
  }
  if (data.any_follows)
    detail::path_pose_and_jacobian<R, true>(model, data, path, length, point, q, base, jacobian);
  else
    detail::path_pose_and_jacobian<R, false>(model, data, path, length, point, q, base, jacobian);
  return data.link_pose[static_cast<std::size_t>(link)];
}

/// The kinematics policy over plain Eigen: the default for every robot. A robot's traits choose
/// their kinematics policy with `using kinematics_policy = ...;`; every algorithm reaches it
/// through robot_kinematics<R>. What a policy must provide is checked by check_kinematics_policy
/// (see docs/adding-a-robot.md, "Policies").
template <class R>
struct EigenKinematics {
  /// The policy's mutable data, sized once from the model.
  using Data = KinematicsData<R>;
  /// A rigid transform in the robot's scalar.
  using Transform = typename Data::Transform;
  /// A point in a link's frame.
  using Point = Eigen::Matrix<robot_scalar<R>, 3, 1>;

  /// World poses of every link at `q` and `base`, into `data` (read them with frame()).
  static void forward(const RobotModel<R>& model, Data& data, const JointVector<R>& q, const BasePose& base) {
    forward_kinematics(model, data, q, base);
  }
  /// The world pose of `link` as of the last forward() (or pose_and_jacobian(), for its path).
  static const Transform& frame(const Data& data, int link) { return data.link_pose[static_cast<std::size_t>(link)]; }
  /// The world pose of one link at `q` and `base`, composing only the joints on its path.
  static Transform pose(const RobotModel<R>& model, Data& data, int link, const JointVector<R>& q,
                        const BasePose& base) {
    return link_pose(model, data, link, q, base);
  }
  /// Jacobian of `point` (link frame) on `link` from the poses of the last forward().
  static void jacobian(const RobotModel<R>& model, const Data& data, int link, const Point& point,
                       LinkJacobian<R>& out) {
    link_jacobian(model, data, link, point, out);
  }
  /// The link's pose and the Jacobian of `point` on it at `q` and `base`, forward kinematics
  /// included, along the link's path only.
  static Transform pose_and_jacobian(const RobotModel<R>& model, Data& data, int link, const Point& point,
                                     const JointVector<R>& q, const BasePose& base, LinkJacobian<R>& out) {
    return chain_pose_and_jacobian(model, data, link, point, q, base, out);
  }
};

}  // namespace taskmatrix

// The policy check and the accessors every algorithm uses (robot_kinematics<R>).
#include <taskmatrix/skill/kinematics_policy.hpp>
