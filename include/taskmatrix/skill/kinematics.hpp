#pragma once
/// \file kinematics.hpp
/// The fast kinematics policy: forward kinematics of every link in one pass over the tree, in
/// plain Eigen, allocation-free once its data is sized.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

namespace taskmatrix {

namespace detail {
/// sin and cos of `x` together, inlined, to within an ulp or two: Cephes' polynomials on
/// [-pi/4, pi/4] after a three-part reduction by pi/4 (exact enough for joint angles; beyond
/// |x| = 1e5, and for other scalars, std::sin and std::cos).
EIGEN_ALWAYS_INLINE void sin_cos(double x, double& s, double& c) noexcept {
  const double ax = x < 0 ? -x : x;
  if (!(ax < 1e5)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  long j = static_cast<long>(ax * 1.27323954473516268615);  // 4 / pi
  double y = static_cast<double>(j);
  if (j & 1) {
    ++j;
    y += 1;
  }
  j &= 7;
  const double z = ((ax - y * 7.85398125648498535156e-1) - y * 3.77489470793079817668e-8) - y * 2.69515142907905952645e-15;
  const double zz = z * z;
  const double z2 = zz * zz, z4 = z2 * z2;  // Estrin's scheme: a shorter dependency chain than Horner's
  const double ps = z + z * zz *
                            ((8.33333333332211858878e-3 * zz - 1.66666666666666307295e-1) +
                             z2 * (2.75573136213857245213e-6 * zz - 1.98412698295895385996e-4) +
                             z4 * (1.58962301576546568060e-10 * zz - 2.50507477628578072866e-8));
  const double pc = 1.0 - 0.5 * zz +
                    z2 * ((-1.38888888888730564116e-3 * zz + 4.16666666666665929218e-2) +
                          z2 * (-2.75573141792967388112e-7 * zz + 2.48015872888517045348e-5) +
                          z4 * (-1.13585365213876817300e-11 * zz + 2.08757008419747316778e-9));
  double sv, cv;
  if (j & 2) {  // octants 2 and 6: sin is the cosine polynomial
    sv = pc;
    cv = -ps;
  } else {
    sv = ps;
    cv = pc;
  }
  if (j > 3) {
    sv = -sv;
    cv = -cv;
  }
  s = x < 0 ? -sv : sv;
  c = cv;
}
template <class S>
void sin_cos(S x, S& s, S& c) noexcept {
  s = std::sin(x);
  c = std::cos(x);
}

/// How a joint moves its child: fixed, turning about +-x, +-y, +-z, about another axis, sliding.
enum class JointMotion : int { fixed, turn_x, turn_y, turn_z, turn_axis, slide };

/// The motion of `joint`, and the sign of its axis when it is a coordinate axis.
inline JointMotion joint_motion(const JointDescription& joint, double& sign) noexcept {
  sign = 1;
  if (joint.type == JointType::fixed || joint.index < 0) return JointMotion::fixed;
  if (joint.type == JointType::prismatic) return JointMotion::slide;
  const Eigen::Vector3d& a = joint.axis;
  for (int k = 0; k < 3; ++k) {
    if (a((k + 1) % 3) == 0 && a((k + 2) % 3) == 0 && (a(k) == 1 || a(k) == -1)) {
      sign = a(k);
      return static_cast<JointMotion>(static_cast<int>(JointMotion::turn_x) + k);
    }
  }
  return JointMotion::turn_axis;
}

/// rotation = rotation * (the joint's rotation by `angle`), in place: a coordinate axis mixes two
/// columns; another axis multiplies by Rodrigues' matrix.
template <class S>
EIGEN_ALWAYS_INLINE void apply_turn(JointMotion motion, S sign, const Eigen::Matrix<S, 3, 1>& axis, S angle,
                       Eigen::Matrix<S, 3, 3>& rotation) noexcept {
  S s, c;
  sin_cos(angle, s, c);
  s *= sign;
  int a = 0, b = 1;  // the columns mixed: turning about z mixes x and y
  switch (motion) {
    case JointMotion::turn_x:
      a = 1;
      b = 2;
      break;
    case JointMotion::turn_y:
      a = 2;
      b = 0;
      break;
    case JointMotion::turn_z:
      break;
    default: {
      const Eigen::Matrix<S, 3, 1> u = axis * (S(1) - c);
      Eigen::Matrix<S, 3, 3> turn;
      turn << c + u.x() * axis.x(), u.x() * axis.y() - s * axis.z(), u.x() * axis.z() + s * axis.y(),
          u.y() * axis.x() + s * axis.z(), c + u.y() * axis.y(), u.y() * axis.z() - s * axis.x(),
          u.z() * axis.x() - s * axis.y(), u.z() * axis.y() + s * axis.x(), c + u.z() * axis.z();
      rotation = (rotation * turn).eval();
      return;
    }
  }
  const Eigen::Matrix<S, 3, 1> ca = rotation.col(a), cb = rotation.col(b);
  rotation.col(a) = c * ca + s * cb;
  rotation.col(b) = c * cb - s * ca;
}

/// The root link's world rotation and position for `base` (no trigonometry when yaw is 0).
template <class S>
inline void base_frame(const BasePose& base, double height, Eigen::Matrix<S, 3, 3>& rotation,
                       Eigen::Matrix<S, 3, 1>& position) noexcept {
  rotation.setIdentity();
  if (base.yaw != 0) {
    const double c = std::cos(base.yaw), s = std::sin(base.yaw);
    rotation(0, 0) = static_cast<S>(c);
    rotation(0, 1) = static_cast<S>(-s);
    rotation(1, 0) = static_cast<S>(s);
    rotation(1, 1) = static_cast<S>(c);
  }
  position << static_cast<S>(base.x), static_cast<S>(base.y), static_cast<S>(height);
}
}  // namespace detail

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
    Matrix3 rotation = Matrix3::Identity();         ///< joint origin in the parent link's frame
    Vector3 translation = Vector3::Zero();          ///< joint origin in the parent link's frame
    Matrix3 folded_rotation = Matrix3::Identity();  ///< joint origin in the anchor's frame
    Vector3 folded_translation = Vector3::Zero();   ///< joint origin in the anchor's frame
    Vector3 axis = Vector3::UnitZ();                ///< unit joint axis, child frame
    robot_scalar<R> sign = 1;                       ///< +-1 when the axis is a coordinate axis
    detail::JointMotion motion = detail::JointMotion::fixed;  ///< how the joint moves
    int column_a = 0, column_b = 1;                    ///< the rotation columns a coordinate-axis turn mixes
    bool turns = false, shifts = false;                ///< the origin's rotation is not identity; it translates
    bool folded_turns = false, folded_shifts = false;  ///< the same for the folded origin
    int index = -1;   ///< joint-vector index (-1: fixed)
    int parent = -1;  ///< parent link
    int anchor = -1;  ///< nearest ancestor link that a moving joint (or nothing: the root) carries
  };
  std::vector<Step> steps;  ///< one per link, indexed like the description (steps[0]: the root)
  std::vector<robot_scalar<R>> sines, cosines;  ///< forward_kinematics' scratch: each link's joint angle's


  /// Sizes the data for `model`.
  explicit KinematicsData(const RobotModel<R>& model)
      : link_pose(model.description.links.size(), Transform::Identity()),
        steps(model.description.links.size()),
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
      step.index = step.motion == detail::JointMotion::fixed ? -1 : joint.index;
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
      step.turns = step.rotation != Step::Matrix3::Identity();
      step.shifts = step.translation != Step::Vector3::Zero();
      step.folded_turns = step.folded_rotation != Step::Matrix3::Identity();
      step.folded_shifts = step.folded_translation != Step::Vector3::Zero();
    }
  }
};

namespace detail {
/// The path of anchors from `link` up to the root (root excluded), `link` first, into `path`;
/// its length, or -1 when longer than `capacity`.
template <class R>
int anchor_path(const KinematicsData<R>& data, int link, int* path, int capacity) noexcept {
  int length = 0;
  for (int l = link; l > 0; l = data.steps[static_cast<std::size_t>(l)].anchor) {
    if (length == capacity) return -1;
    path[length++] = l;
  }
  return length;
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

/// The sine (times the axis sign) and cosine of the step's joint angle at `q`, for turning joints.
template <class R, class Derived>
EIGEN_ALWAYS_INLINE void step_angle(const typename KinematicsData<R>::Step& step, const Eigen::MatrixBase<Derived>& q,
                                    robot_scalar<R>& s, robot_scalar<R>& c) {
  if (step.motion == JointMotion::fixed || step.motion == JointMotion::slide) return;
  sin_cos(static_cast<robot_scalar<R>>(q(step.index)), s, c);
  s *= step.sign;
}

/// f = f * (the step's origin) * (its joint's motion: sine `s` and cosine `c` of a turn, as from
/// step_angle, or the slide at `q`). An identity origin rotation and a zero origin translation are
/// skipped (multiplying by them changes no bit).
template <class R, class Derived>
EIGEN_ALWAYS_INLINE void compose(const typename KinematicsData<R>::Step& step, bool folded,
                                 const Eigen::MatrixBase<Derived>& q, robot_scalar<R> s, robot_scalar<R> c,
                                 Frame<robot_scalar<R>>& f) {
  using S = robot_scalar<R>;
  if (folded ? step.folded_shifts : step.shifts) {
    const S* t = folded ? step.folded_translation.data() : step.translation.data();
    for (int i = 0; i < 3; ++i) f.p[i] += f.r[i] * t[0] + f.r[3 + i] * t[1] + f.r[6 + i] * t[2];
  }
  if (folded ? step.folded_turns : step.turns) {
    const S* o = folded ? step.folded_rotation.data() : step.rotation.data();
    S n[9];
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) n[j * 3 + i] = f.r[i] * o[j * 3] + f.r[3 + i] * o[j * 3 + 1] + f.r[6 + i] * o[j * 3 + 2];
    for (int i = 0; i < 9; ++i) f.r[i] = n[i];
  }
  switch (step.motion) {
    case JointMotion::fixed:
      return;
    case JointMotion::slide: {
      const S value = static_cast<S>(q(step.index));
      const S a[3] = {step.axis.x() * value, step.axis.y() * value, step.axis.z() * value};
      for (int i = 0; i < 3; ++i) f.p[i] += f.r[i] * a[0] + f.r[3 + i] * a[1] + f.r[6 + i] * a[2];
      return;
    }
    case JointMotion::turn_axis: {
      Eigen::Map<Eigen::Matrix<S, 3, 3>> rotation(f.r);
      const Eigen::Matrix<S, 3, 1>& axis = step.axis;
      const Eigen::Matrix<S, 3, 1> u = axis * (S(1) - c);
      Eigen::Matrix<S, 3, 3> turn;
      turn << c + u.x() * axis.x(), u.x() * axis.y() - s * axis.z(), u.x() * axis.z() + s * axis.y(),
          u.y() * axis.x() + s * axis.z(), c + u.y() * axis.y(), u.y() * axis.z() - s * axis.x(),
          u.z() * axis.x() - s * axis.y(), u.z() * axis.y() + s * axis.x(), c + u.z() * axis.z();
      rotation = (rotation * turn).eval();
      return;
    }
    default: {
      S* a = f.r + 3 * step.column_a;
      S* b = f.r + 3 * step.column_b;
      for (int i = 0; i < 3; ++i) {
        const S x = a[i], y = b[i];
        a[i] = c * x + s * y;
        b[i] = c * y - s * x;
      }
    }
  }
}

/// True when `data` was compiled for `model`'s links.
template <class R>
bool compiled_for(const RobotModel<R>& model, const KinematicsData<R>& data) noexcept {
  return data.steps.size() == model.description.links.size() && data.link_pose.size() == data.steps.size() &&
         data.sines.size() == data.steps.size() && data.cosines.size() == data.steps.size();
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
    local.translate(joint.axis.template cast<scalar>() * q(joint.index));
  } else if (motion != detail::JointMotion::fixed) {
    Eigen::Matrix<scalar, 3, 3> rotation = local.linear();
    detail::apply_turn(motion, static_cast<scalar>(sign), Eigen::Matrix<scalar, 3, 1>(joint.axis.template cast<scalar>()),
                       static_cast<scalar>(q(joint.index)), rotation);
    local.linear() = rotation;
  }
  return local;
}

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
  // The angles first, all at once (independent: they overlap), then the frames parents-first.
  const std::size_t n = links.size();
  for (std::size_t l = 1; l < n; ++l) detail::step_angle<R>(data.steps[l], q, data.sines[l], data.cosines[l]);
  detail::Frame<scalar> frame;
  detail::base_frame(base, model.base.height, frame);
  detail::store(frame, data.link_pose[0]);
  for (std::size_t l = 1; l < n; ++l) {
    const auto& step = data.steps[l];
    detail::load(data.link_pose[static_cast<std::size_t>(step.parent)], frame);
    detail::compose<R>(step, false, q, data.sines[l], data.cosines[l], frame);
    detail::store(frame, data.link_pose[l]);
  }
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

/// World pose of one link for joint positions `q` and base pose `base`, from the joints compiled
/// in `data` (fixed joints folded, motions specialised by axis): only the moving joints between
/// the link and the root are composed. Leaves `data.link_pose` as it was. No allocation.
template <class R, class Derived>
typename KinematicsData<R>::Transform link_pose(const RobotModel<R>& model, const KinematicsData<R>& data, int link,
                                                const Eigen::MatrixBase<Derived>& q, const BasePose& base) {
  using scalar = robot_scalar<R>;
  using Transform = typename KinematicsData<R>::Transform;
  int path[64];
  const int length = detail::compiled_for(model, data) ? detail::anchor_path(data, link, path, 64) : -1;
  if (length < 0) return link_pose(model, link, q, base);
  scalar sines[64], cosines[64];
  for (int i = 0; i < length; ++i)
    detail::step_angle<R>(data.steps[static_cast<std::size_t>(path[i])], q, sines[i], cosines[i]);
  detail::Frame<scalar> frame;
  detail::base_frame(base, model.base.height, frame);
  for (int i = length - 1; i >= 0; --i)
    detail::compose<R>(data.steps[static_cast<std::size_t>(path[i])], true, q, sines[i], cosines[i], frame);
  Transform pose;
  detail::store(frame, pose);
  return pose;
}

/// A 6 x dof Jacobian: rows 0-2 linear velocity of a point, rows 3-5 angular velocity, world frame.
template <class R>
using LinkJacobian = Eigen::Matrix<robot_scalar<R>, 6, robot_dof<R>>;

/// True when joint-vector index `joint` moves `link` (it lies on the path from the root).
template <class R>
bool joint_moves_link(const RobotModel<R>& model, int joint, int link) noexcept {
  const auto& links = model.description.links;
  const auto& joints = model.description.joints;
  for (int l = link; l > 0;) {
    const auto& parent = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(l)].parent_joint)];
    if (parent.index == joint) return true;
    l = parent.parent_link;
  }
  return false;
}

/// Geometric Jacobian of the point `point` (in `link`'s frame) on `link`, in the world frame,
/// from poses already in `data` (run forward_kinematics first). Columns of joints that do not move
/// the link are zero. Allocation-free: walks from the link to the root.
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
      if (joint.type == JointType::revolute) {
        jacobian.template block<3, 1>(0, joint.index) = axis.cross(p - frame.translation());
        jacobian.template block<3, 1>(3, joint.index) = axis;
      } else {
        jacobian.template block<3, 1>(0, joint.index) = axis;
      }
    }
    l = joint.parent_link;
  }
}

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
  using scalar = robot_scalar<R>;
  using Vector3 = Eigen::Matrix<scalar, 3, 1>;
  int path[64];
  const int length = detail::compiled_for(model, data) ? detail::anchor_path(data, link, path, 64) : -1;
  if (length < 0) {  // a chain deeper than the stack path, or data of another model: the whole-body pass
    forward_kinematics(model, data, q, base);
    link_jacobian(model, data, link, point, jacobian);
    return data.link_pose[static_cast<std::size_t>(link)];
  }
  scalar sines[64], cosines[64];
  for (int i = 0; i < length; ++i)
    detail::step_angle<R>(data.steps[static_cast<std::size_t>(path[i])], q, sines[i], cosines[i]);
  detail::Frame<scalar> frame;
  detail::base_frame(base, model.base.height, frame);
  detail::store(frame, data.link_pose[0]);
  Vector3 axes[64], origins[64];
  for (int i = length - 1; i >= 0; --i) {
    const auto l = static_cast<std::size_t>(path[i]);
    const auto& step = data.steps[l];
    detail::compose<R>(step, true, q, sines[i], cosines[i], frame);
    detail::store(frame, data.link_pose[l]);
    const Eigen::Map<const Eigen::Matrix<scalar, 3, 3>> rotation(frame.r);
    switch (step.motion) {  // the joint axis in the world: the child's rotation of it
      case detail::JointMotion::turn_x:
        axes[i] = step.sign * rotation.col(0);
        break;
      case detail::JointMotion::turn_y:
        axes[i] = step.sign * rotation.col(1);
        break;
      case detail::JointMotion::turn_z:
        axes[i] = step.sign * rotation.col(2);
        break;
      case detail::JointMotion::fixed:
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
    if (step.motion == detail::JointMotion::fixed) continue;
    if (step.motion == detail::JointMotion::slide) {
      jacobian.template block<3, 1>(0, step.index) = axes[i];
    } else {
      jacobian.template block<3, 1>(0, step.index) = axes[i].cross(p - origins[i]);
      jacobian.template block<3, 1>(3, step.index) = axes[i];
    }
  }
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
  static const Transform& frame(const Data& data, int link) {
    return data.link_pose[static_cast<std::size_t>(link)];
  }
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

namespace detail {
template <class P>
using policy_data_member = typename P::Data;
template <class P>
using policy_transform_member = typename P::Transform;

template <class R, class P>
struct kinematics_calls {
  using Data = typename P::Data;
  using Q = const JointVector<R>&;
  using Point = Eigen::Matrix<robot_scalar<R>, 3, 1>;
  template <class T>
  using forward = decltype(T::forward(std::declval<const RobotModel<R>&>(), std::declval<Data&>(), std::declval<Q>(),
                                      std::declval<const BasePose&>()));
  template <class T>
  using frame = decltype(T::frame(std::declval<const Data&>(), 0));
  template <class T>
  using pose = decltype(T::pose(std::declval<const RobotModel<R>&>(), std::declval<Data&>(), 0, std::declval<Q>(),
                                std::declval<const BasePose&>()));
  template <class T>
  using jacobian = decltype(T::jacobian(std::declval<const RobotModel<R>&>(), std::declval<const Data&>(), 0,
                                        std::declval<const Point&>(), std::declval<LinkJacobian<R>&>()));
  template <class T>
  using pose_and_jacobian =
      decltype(T::pose_and_jacobian(std::declval<const RobotModel<R>&>(), std::declval<Data&>(), 0,
                                    std::declval<const Point&>(), std::declval<Q>(), std::declval<const BasePose&>(),
                                    std::declval<LinkJacobian<R>&>()));
};

template <class T, class Expected>
constexpr bool returns_transform() {
  using Got = std::remove_cv_t<std::remove_reference_t<T>>;
  return std::is_same_v<Got, Expected>;
}
}  // namespace detail

/// Checks robot `R`'s kinematics policy `R::kinematics_policy` function by function: the first
/// thing missing stops compilation with one static_assert naming it (what to write is in
/// docs/adding-a-robot.md, "Policies"). True when it is complete.
template <class R>
constexpr bool check_kinematics_policy() {
  using P = typename R::kinematics_policy;
  using Transform = Eigen::Transform<robot_scalar<R>, 3, Eigen::Isometry>;
  if constexpr (!detail::is_detected<P, detail::policy_data_member>::value) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_KINEMATICS_POLICY_MISSING_DATA: a kinematics policy must name its mutable data; write "
                  "`using Data = ...;` (constructible from `const RobotModel<R>&`) inside it");
    return false;
  } else if constexpr (!std::is_constructible_v<typename P::Data, const RobotModel<R>&>) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_KINEMATICS_POLICY_DATA_NOT_CONSTRUCTIBLE: the kinematics policy's Data must be "
                  "constructible from `const RobotModel<R>&` (it is sized once, before any call)");
    return false;
  } else if constexpr (!detail::is_detected<P, detail::kinematics_calls<R, P>::template forward>::value) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_KINEMATICS_POLICY_MISSING_FORWARD: the kinematics policy must provide `static void "
                  "forward(const RobotModel<R>&, Data&, const JointVector<R>& q, const BasePose&)` (every link's "
                  "world pose)");
    return false;
  } else if constexpr (!detail::is_detected<P, detail::kinematics_calls<R, P>::template frame>::value) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_KINEMATICS_POLICY_MISSING_FRAME: the kinematics policy must provide `static const "
                  "Transform& frame(const Data&, int link)` (a link's pose as of the last forward)");
    return false;
  } else if constexpr (!detail::returns_transform<
                           typename detail::kinematics_calls<R, P>::template frame<P>, Transform>()) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_KINEMATICS_POLICY_FRAME_TYPE: the kinematics policy's frame() must return an "
                  "Eigen::Transform<scalar, 3, Eigen::Isometry>");
    return false;
  } else if constexpr (!detail::is_detected<P, detail::kinematics_calls<R, P>::template pose>::value) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_KINEMATICS_POLICY_MISSING_POSE: the kinematics policy must provide `static Transform "
                  "pose(const RobotModel<R>&, Data&, int link, const JointVector<R>& q, const BasePose&)` (one "
                  "link's pose, its path only)");
    return false;
  } else if constexpr (!detail::returns_transform<typename detail::kinematics_calls<R, P>::template pose<P>,
                                                  Transform>()) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_KINEMATICS_POLICY_POSE_TYPE: the kinematics policy's pose() must return an "
                  "Eigen::Transform<scalar, 3, Eigen::Isometry>");
    return false;
  } else if constexpr (!detail::is_detected<P, detail::kinematics_calls<R, P>::template jacobian>::value) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_KINEMATICS_POLICY_MISSING_JACOBIAN: the kinematics policy must provide `static void "
                  "jacobian(const RobotModel<R>&, const Data&, int link, const Eigen::Matrix<scalar, 3, 1>& point, "
                  "LinkJacobian<R>& out)` (from the poses of the last forward)");
    return false;
  } else if constexpr (!detail::is_detected<P, detail::kinematics_calls<R, P>::template pose_and_jacobian>::value) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_KINEMATICS_POLICY_MISSING_POSE_AND_JACOBIAN: the kinematics policy must provide "
                  "`static Transform pose_and_jacobian(const RobotModel<R>&, Data&, int link, const "
                  "Eigen::Matrix<scalar, 3, 1>& point, const JointVector<R>& q, const BasePose&, LinkJacobian<R>& "
                  "out)` (forward kinematics included, the link's path only)");
    return false;
  } else if constexpr (!detail::returns_transform<
                           typename detail::kinematics_calls<R, P>::template pose_and_jacobian<P>, Transform>()) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_KINEMATICS_POLICY_POSE_AND_JACOBIAN_TYPE: the kinematics policy's pose_and_jacobian() "
                  "must return the link's pose, an Eigen::Transform<scalar, 3, Eigen::Isometry>");
    return false;
  } else {
    return true;
  }
}

namespace detail {
/// The checked kinematics policy; the Eigen one stands in after a failed check (one error only).
template <class R>
constexpr bool kinematics_ok() {
  if constexpr (!check_robot_traits<R>())
    return false;
  else
    return check_kinematics_policy<R>();
}
template <class R, bool = kinematics_ok<R>()>
struct kinematics_facts {
  using type = typename R::kinematics_policy;
};
template <class R>
struct kinematics_facts<R, false> {
  using type = EigenKinematics<R>;
};
}  // namespace detail

/// Robot `R`'s kinematics policy (checked): every algorithm calls kinematics through it, e.g.
/// `robot_kinematics<R>::forward(model, data, q, base)`.
template <class R>
using robot_kinematics = typename detail::kinematics_facts<R>::type;

/// The mutable data of robot `R`'s kinematics policy: one per user (solver, task, thread).
template <class R>
using robot_kinematics_data = typename robot_kinematics<R>::Data;

/// The world pose of one link of robot `R` at `q` and `base`, through its kinematics policy, as
/// a double-precision transform. Builds the policy's data each call (it allocates): for set-up
/// code; loops keep a robot_kinematics_data<R> and call robot_kinematics<R>::pose.
template <class R>
Eigen::Isometry3d pose_of_link(const RobotModel<R>& model, int link, const JointVector<R>& q, const BasePose& base) {
  robot_kinematics_data<R> data(model);
  return robot_kinematics<R>::pose(model, data, link, q, base).template cast<double>();
}

}  // namespace taskmatrix
