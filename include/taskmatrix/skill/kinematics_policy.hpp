#pragma once
/// \file kinematics_policy.hpp
/// What a robot's kinematics policy must provide, checked when robot_kinematics<R> is first named,
/// and the accessors every algorithm reaches kinematics through: robot_kinematics<R>,
/// robot_kinematics_data<R>, pose_of_link(). Included by kinematics.hpp (EigenKinematics stands
/// in after a failed check, so that its static_assert is the only error).

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/robot_traits.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <Eigen/Geometry>

#include <type_traits>
#include <utility>

namespace taskmatrix {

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
  using pose_and_jacobian = decltype(T::pose_and_jacobian(
      std::declval<const RobotModel<R>&>(), std::declval<Data&>(), 0, std::declval<const Point&>(), std::declval<Q>(),
      std::declval<const BasePose&>(), std::declval<LinkJacobian<R>&>()));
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
  } else if constexpr (!detail::returns_transform<typename detail::kinematics_calls<R, P>::template frame<P>,
                                                  Transform>()) {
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
