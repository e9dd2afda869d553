#pragma once
/// \file policy.hpp
/// What a robot's dynamics policy must provide, checked at its first use, and the accessor the
/// dynamic simulator reaches it through: robot_dynamics<R>. A dynamics policy is a Simbody
/// multibody model of the robot (simbody::DynamicModel<R> is the default); the checks name the
/// Simbody types it must hand out, declared here without including Simbody.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/robot_traits.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/simbody/fwd.hpp>

#include <type_traits>
#include <utility>

// Declared only: the checks compare reference types, so this header does not pull in Simbody.
namespace SimTK {
class MultibodySystem;
class GeneralForceSubsystem;
class State;
class MobilizedBody;
}  // namespace SimTK

namespace taskmatrix::simbody {

namespace detail {
using taskmatrix::detail::dependent_false;
using taskmatrix::detail::is_detected;

template <class R>
struct dynamics_calls {
  using V = JointVector<R>;
  template <class T>
  using set_state = decltype(std::declval<T&>().set_state(std::declval<const RobotState<R>&>()));
  template <class T>
  using inverse_dynamics = decltype(std::declval<T&>().inverse_dynamics(
      std::declval<const V&>(), std::declval<const V&>(), std::declval<const V&>(), std::declval<V&>()));
  template <class T>
  using system =
      std::enable_if_t<std::is_convertible_v<decltype(std::declval<T&>().system()), SimTK::MultibodySystem&>>;
  template <class T>
  using forces =
      std::enable_if_t<std::is_convertible_v<decltype(std::declval<T&>().forces()), SimTK::GeneralForceSubsystem&>>;
  template <class T>
  using state = std::enable_if_t<std::is_convertible_v<decltype(std::declval<T&>().state()), SimTK::State&>>;
  template <class T>
  using realize_topology = decltype(std::declval<T&>().realize_topology());
  template <class T>
  using joint_body = std::enable_if_t<
      std::is_convertible_v<decltype(std::declval<const T&>().joint_body(0)), const SimTK::MobilizedBody&>>;
  template <class T>
  using base_body = std::enable_if_t<
      std::is_convertible_v<decltype(std::declval<const T&>().base_body()), const SimTK::MobilizedBody&>>;
};
}  // namespace detail

#define TASKMATRIX_DYNAMICS_REQUIRES(CALL, MESSAGE)                                              \
  else if constexpr (!detail::is_detected<D, detail::dynamics_calls<R>::template CALL>::value) { \
    static_assert(detail::dependent_false<R>, MESSAGE);                                          \
    return false;                                                                                \
  }

/// Checks robot `R`'s dynamics policy member by member: the first one missing stops compilation
/// with one static_assert naming it (docs/adding-a-robot.md, "Policies"). A robot that declares
/// taskmatrix::no_dynamics fails here with TASKMATRIX_ROBOT_HAS_NO_DYNAMIC_MODEL.
template <class R>
constexpr bool check_dynamics_policy() {
  using D = typename R::dynamics_policy;
  if constexpr (std::is_same_v<D, no_dynamics>) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_HAS_NO_DYNAMIC_MODEL: this code needs a dynamic model and the robot declares "
                  "`dynamics_policy = taskmatrix::no_dynamics`; guard it with `if constexpr "
                  "(taskmatrix::has_dynamic_model<R>)` or give the robot a dynamics policy");
    return false;
  } else if constexpr (!std::is_constructible_v<D, const RobotModel<R>&>) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_DYNAMICS_POLICY_NOT_CONSTRUCTIBLE: a dynamics policy must be constructible from "
                  "`const RobotModel<R>&`");
    return false;
  }
  TASKMATRIX_DYNAMICS_REQUIRES(set_state,
                               "TASKMATRIX_DYNAMICS_POLICY_MISSING_SET_STATE: a dynamics policy must provide `void "
                               "set_state(const RobotState<R>&)`")
  TASKMATRIX_DYNAMICS_REQUIRES(inverse_dynamics,
                               "TASKMATRIX_DYNAMICS_POLICY_MISSING_INVERSE_DYNAMICS: a dynamics policy must provide "
                               "`void inverse_dynamics(const JointVector<R>& q, const JointVector<R>& qd, const "
                               "JointVector<R>& qdd, JointVector<R>& tau)`")
  TASKMATRIX_DYNAMICS_REQUIRES(system,
                               "TASKMATRIX_DYNAMICS_POLICY_MISSING_SYSTEM: a dynamics policy must provide "
                               "`SimTK::MultibodySystem& system()`")
  TASKMATRIX_DYNAMICS_REQUIRES(forces,
                               "TASKMATRIX_DYNAMICS_POLICY_MISSING_FORCES: a dynamics policy must provide "
                               "`SimTK::GeneralForceSubsystem& forces()`")
  TASKMATRIX_DYNAMICS_REQUIRES(
      state,
      "TASKMATRIX_DYNAMICS_POLICY_MISSING_STATE: a dynamics policy must provide `SimTK::State& "
      "state()` (its working state)")
  TASKMATRIX_DYNAMICS_REQUIRES(realize_topology,
                               "TASKMATRIX_DYNAMICS_POLICY_MISSING_REALIZE_TOPOLOGY: a dynamics policy must provide "
                               "`SimTK::State& realize_topology()` (rebuild the state after forces are added)")
  TASKMATRIX_DYNAMICS_REQUIRES(joint_body,
                               "TASKMATRIX_DYNAMICS_POLICY_MISSING_JOINT_BODY: a dynamics policy must provide `const "
                               "SimTK::MobilizedBody& joint_body(int joint) const` (one mobility per joint)")
  TASKMATRIX_DYNAMICS_REQUIRES(base_body,
                               "TASKMATRIX_DYNAMICS_POLICY_MISSING_BASE_BODY: a dynamics policy must provide `const "
                               "SimTK::MobilizedBody& base_body() const`")
  else return true;
}

#undef TASKMATRIX_DYNAMICS_REQUIRES

namespace detail {
template <class R>
constexpr bool dynamics_ok() {
  if constexpr (!check_robot_traits<R>())
    return false;
  else
    return check_dynamics_policy<R>();
}
/// The checked dynamics policy; the default stands in after a failed check (one error only).
template <class R, bool = dynamics_ok<R>()>
struct dynamics_facts {
  using type = typename R::dynamics_policy;
};
template <class R>
struct dynamics_facts<R, false> {
  using type = DynamicModel<R>;
};
}  // namespace detail

}  // namespace taskmatrix::simbody

namespace taskmatrix {
/// Robot `R`'s dynamics policy (checked): the dynamic simulator holds two (plant and controller).
template <class R>
using robot_dynamics = typename simbody::detail::dynamics_facts<R>::type;
}  // namespace taskmatrix
