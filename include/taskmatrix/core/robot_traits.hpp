#pragma once
/// \file robot_traits.hpp
/// What a robot traits type must supply, checked at the front door with one readable error.
///
/// A robot is described by a traits type `R`:
/// \code
/// struct MyRobot {
///   using scalar = double;                                   // floating-point type of the state
///   static constexpr int dof = 26;                           // or Eigen::Dynamic
///   static constexpr std::string_view name = "myrobot";
///   static constexpr std::array<std::string_view, dof> joint_names = {...};  // fixed dof only
///   using kinematics_policy = taskmatrix::EigenKinematics<MyRobot>;
///   using collision_policy  = taskmatrix::collision::CollisionModel<MyRobot>;
///   using dynamics_policy   = taskmatrix::simbody::DynamicModel<MyRobot>;
/// };
/// \endcode
/// A robot without a collision or dynamic model says so with taskmatrix::no_collision or
/// taskmatrix::no_dynamics. What each policy must provide is checked where the library first
/// uses it (robot_kinematics<R>, robot_collision<R>, robot_dynamics<R>), with one static_assert
/// naming what is missing; docs/adding-a-robot.md ("Policies") lists it.
/// The joint limits, chain table and mirror map are run-time tables of RobotModel<R>, read from the
/// robot's URDF and chain map and checked against the traits at load (see docs/adding-a-robot.md).

#include <Eigen/Core>

#include <array>
#include <string_view>
#include <type_traits>

namespace taskmatrix {

/// The collision policy of a robot with no collision model: `using collision_policy =
/// taskmatrix::no_collision;`. Planning and grasping are then unavailable (the tasks that need
/// them are not applicable, with the reason); everything else works.
struct no_collision {};
/// The dynamics policy of a robot with no dynamic model: `using dynamics_policy =
/// taskmatrix::no_dynamics;`. The dynamic simulator and effort-limited retiming are then
/// unavailable; everything else works.
struct no_dynamics {};

/// The degree-of-freedom count of a robot whose joints are known only at run time.
inline constexpr int dynamic_dof = Eigen::Dynamic;

namespace detail {

template <class...>
using void_t = void;

template <class, template <class> class, class = void>
struct is_detected : std::false_type {};
template <class T, template <class> class Op>
struct is_detected<T, Op, void_t<Op<T>>> : std::true_type {};

template <class T>
inline constexpr bool dependent_false = false;

template <class R>
using scalar_member = typename R::scalar;
template <class R>
using dof_member = decltype(R::dof);
template <class R>
using name_member = decltype(std::string_view(R::name));
template <class R>
using joint_names_member = decltype(R::joint_names);
template <class R>
using kinematics_member = typename R::kinematics_policy;
template <class R>
using collision_member = typename R::collision_policy;
template <class R>
using dynamics_member = typename R::dynamics_policy;

template <class R>
constexpr bool joint_names_fit() {
  using names = std::remove_cv_t<decltype(R::joint_names)>;
  if constexpr (std::is_same_v<names, std::array<std::string_view, static_cast<std::size_t>(R::dof)>>) {
    for (auto name : R::joint_names)
      if (name.empty()) return false;
    return true;
  } else {
    return false;
  }
}

/// The size of an array of names, 0 for anything else.
template <class T>
struct names_array_size : std::integral_constant<std::size_t, 0> {};
template <std::size_t N>
struct names_array_size<std::array<std::string_view, N>> : std::integral_constant<std::size_t, N> {};

/// 0 when the joint names are fine (or not needed: dynamic dof), 1 when missing, 2 when wrong,
/// 3 when an array of names of another size than dof.
template <class R>
constexpr int joint_names_state() {
  if constexpr (R::dof == Eigen::Dynamic)
    return 0;
  else if constexpr (!is_detected<R, joint_names_member>::value)
    return 1;
  else if constexpr (names_array_size<std::remove_cv_t<decltype(R::joint_names)>>::value != 0 &&
                     names_array_size<std::remove_cv_t<decltype(R::joint_names)>>::value !=
                         static_cast<std::size_t>(R::dof))
    return 3;
  else
    return joint_names_fit<R>() ? 0 : 2;
}

/// The two sizes of a joint_names mismatch, shown in the compiler's "in instantiation of" line.
template <int N>
struct dof_is {};
template <std::size_t N>
struct joint_names_given {};
template <class Dof, class Given>
struct joint_names_size_mismatch;
template <int Dof, std::size_t Given>
struct joint_names_size_mismatch<dof_is<Dof>, joint_names_given<Given>> {
  static_assert(Dof == static_cast<int>(Given),
                "TASKMATRIX_ROBOT_JOINT_NAMES_WRONG_SIZE: `joint_names` has another number of names than `dof` "
                "(the two sizes are this template's arguments, dof_is<dof> and joint_names_given<names>, and the "
                "comparison below); give one non-empty name per joint, in the joint vector's order");
  static constexpr bool value = false;
};

}  // namespace detail

/// Checks a robot traits type member by member; the first missing member stops compilation with
/// one static_assert whose text names it and says what to write. Returns true when all is there.
template <class R>
constexpr bool check_robot_traits() {
  if constexpr (!detail::is_detected<R, detail::scalar_member>::value) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_TRAITS_MISSING_SCALAR: the robot traits type must declare its scalar "
                  "type; write `using scalar = double;` inside it");
    return false;
  } else if constexpr (!std::is_floating_point_v<typename R::scalar>) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_SCALAR_NOT_FLOATING_POINT: `scalar` must be float, double or long double");
    return false;
  } else if constexpr (!detail::is_detected<R, detail::dof_member>::value) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_TRAITS_MISSING_DOF: the robot traits type must declare its degree-of-freedom "
                  "count; write `static constexpr int dof = 26;` (or `= Eigen::Dynamic;` for a robot loaded "
                  "at run time)");
    return false;
  } else if constexpr (!std::is_integral_v<std::remove_cv_t<decltype(R::dof)>> ||
                       !(R::dof > 0 || R::dof == Eigen::Dynamic)) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_DOF_INVALID: `dof` must be a positive int or Eigen::Dynamic");
    return false;
  } else if constexpr (!detail::is_detected<R, detail::name_member>::value) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_TRAITS_MISSING_NAME: the robot traits type must name the robot; write "
                  "`static constexpr std::string_view name = \"myrobot\";`");
    return false;
  } else if constexpr (detail::joint_names_state<R>() == 1) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_TRAITS_MISSING_JOINT_NAMES: a robot with a fixed dof must fix the order of "
                  "its joint vector; write `static constexpr std::array<std::string_view, dof> joint_names = "
                  "{\"joint0\", ...};`");
    return false;
  } else if constexpr (detail::joint_names_state<R>() == 3) {
    return detail::joint_names_size_mismatch<
        detail::dof_is<R::dof>,
        detail::joint_names_given<detail::names_array_size<std::remove_cv_t<decltype(R::joint_names)>>::value>>::value;
  } else if constexpr (detail::joint_names_state<R>() == 2) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_JOINT_NAMES_WRONG_SIZE: `joint_names` must be a std::array<std::string_view, "
                  "dof> of non-empty names, one per joint");
    return false;
  } else if constexpr (!detail::is_detected<R, detail::kinematics_member>::value) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_TRAITS_MISSING_KINEMATICS_POLICY: the robot traits type must choose a "
                  "kinematics policy; write `using kinematics_policy = taskmatrix::EigenKinematics<MyRobot>;`");
    return false;
  } else if constexpr (!detail::is_detected<R, detail::collision_member>::value) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_TRAITS_MISSING_COLLISION_POLICY: the robot traits type must choose a "
                  "collision policy; write `using collision_policy = taskmatrix::collision::CollisionModel<MyRobot>;`");
    return false;
  } else if constexpr (!detail::is_detected<R, detail::dynamics_member>::value) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_TRAITS_MISSING_DYNAMICS_POLICY: the robot traits type must choose a dynamic "
                  "model policy; write `using dynamics_policy = taskmatrix::simbody::DynamicModel<MyRobot>;`");
    return false;
  } else {
    return true;
  }
}

namespace detail {
/// The robot's facts once checked. When the check failed (and has said why), placeholders stand in
/// so that the one static_assert is the only error, not the first of a cascade.
template <class R, bool = check_robot_traits<R>()>
struct robot_facts {
  using scalar = typename R::scalar;
  static constexpr int dof = R::dof;
};
template <class R>
struct robot_facts<R, false> {
  using scalar = double;
  static constexpr int dof = Eigen::Dynamic;
};
}  // namespace detail

/// The scalar type of robot `R` (checked).
template <class R>
using robot_scalar = typename detail::robot_facts<R>::scalar;

/// The degree-of-freedom count of robot `R` (checked): a number, or Eigen::Dynamic.
template <class R>
inline constexpr int robot_dof = detail::robot_facts<R>::dof;

/// The Eigen vector of one value per joint: fixed-size for a fixed-dof robot.
template <class R>
using JointVector = Eigen::Matrix<robot_scalar<R>, robot_dof<R>, 1>;

/// True when robot `R` has a collision model (its collision_policy is not no_collision).
template <class R>
inline constexpr bool has_collision_model = !std::is_same_v<typename R::collision_policy, no_collision>;

/// True when robot `R` has a dynamic model (its dynamics_policy is not no_dynamics).
template <class R>
inline constexpr bool has_dynamic_model = !std::is_same_v<typename R::dynamics_policy, no_dynamics>;

/// True when the robot's joint count is fixed at compile time.
template <class R>
inline constexpr bool has_fixed_dof = (robot_dof<R> != Eigen::Dynamic);

}  // namespace taskmatrix

/// Put in any template over a robot: fails compilation with one message naming what `R` lacks.
#define TASKMATRIX_CHECK_ROBOT(R) static_assert(sizeof(::taskmatrix::detail::robot_facts<R>) > 0, "")
