#pragma once
/// \file policy.hpp
/// What a robot's collision policy must provide, checked at its first use, and the accessor every
/// algorithm reaches it through: robot_collision<R>. No FCL here: a user's own collision policy
/// need not use it.

#include <taskmatrix/collision/allowed_collisions.hpp>
#include <taskmatrix/collision/fwd.hpp>
#include <taskmatrix/core/chain_table.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/robot_traits.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace taskmatrix::collision {

/// A robot link touching a world object, or an object a hand holds touching another world object.
struct WorldContact {
  int link = -1;       ///< link index in the description (for a held object's contact: the palm carrying it)
  std::string object;  ///< world object name
  std::string held;    ///< empty, or the held object that touches `object` (not `link` itself)
};

namespace detail {
using taskmatrix::detail::dependent_false;
using taskmatrix::detail::is_detected;

template <class R>
struct collision_calls {
  using C = typename R::collision_policy;
  using Pairs = std::vector<std::pair<int, int>>;
  template <class T>
  using update_q =
      decltype(std::declval<T&>().update(std::declval<const JointVector<R>&>(), std::declval<const BasePose&>()));
  template <class T>
  using update_data = decltype(std::declval<T&>().update(std::declval<const robot_kinematics_data<R>&>()));
  template <class T>
  using set_world = decltype(std::declval<T&>().set_world(std::declval<const WorldState&>()));
  template <class T>
  using in_collision = decltype(bool{std::declval<const T&>().in_collision()});
  template <class T>
  using collisions = decltype(std::string{std::declval<const T&>().collisions()});
  template <class T>
  using self_collision = decltype(bool{std::declval<const T&>().self_collision(std::declval<Pairs*>())});
  template <class T>
  using world_collision = decltype(bool{
      std::declval<const T&>().world_collision(std::declval<std::vector<WorldContact>*>())});
  template <class T>
  using distance = decltype(double{std::declval<const T&>().distance(0, std::string_view{})});
  template <class T>
  using hand_links = decltype(std::vector<int>{std::declval<const T&>().hand_links(ChainId{})});
  template <class T>
  using describe = decltype(std::string{std::declval<const T&>().describe(std::declval<const Pairs&>())} +
                            std::declval<const T&>().describe(std::declval<const std::vector<WorldContact>&>()));
};
}  // namespace detail

#define TASKMATRIX_COLLISION_REQUIRES(CALL, MESSAGE)                                              \
  else if constexpr (!detail::is_detected<C, detail::collision_calls<R>::template CALL>::value) { \
    static_assert(detail::dependent_false<R>, MESSAGE);                                           \
    return false;                                                                                 \
  }

/// Checks robot `R`'s collision policy member by member: the first one missing stops compilation
/// with one static_assert naming it (docs/adding-a-robot.md, "Policies"). A robot that declares
/// taskmatrix::no_collision fails here with TASKMATRIX_ROBOT_HAS_NO_COLLISION_MODEL: the code
/// being compiled needs a collision model (test has_collision_model<R> first).
template <class R>
constexpr bool check_collision_policy() {
  using C = typename R::collision_policy;
  if constexpr (std::is_same_v<C, no_collision>) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_HAS_NO_COLLISION_MODEL: this code needs a collision model and the robot declares "
                  "`collision_policy = taskmatrix::no_collision`; guard it with `if constexpr "
                  "(taskmatrix::has_collision_model<R>)` or give the robot a collision policy");
    return false;
  } else if constexpr (!std::is_constructible_v<C, const RobotModel<R>&, const AllowedCollisions&>) {
    static_assert(detail::dependent_false<R>,
                  "TASKMATRIX_COLLISION_POLICY_NOT_CONSTRUCTIBLE: a collision policy must be constructible from "
                  "`(const RobotModel<R>&, const collision::AllowedCollisions&)`");
    return false;
  }
  TASKMATRIX_COLLISION_REQUIRES(update_q,
                                "TASKMATRIX_COLLISION_POLICY_MISSING_UPDATE: a collision policy must provide `void "
                                "update(const JointVector<R>& q, const BasePose& base)` (place the robot)")
  TASKMATRIX_COLLISION_REQUIRES(update_data,
                                "TASKMATRIX_COLLISION_POLICY_MISSING_UPDATE_FROM_KINEMATICS: a collision policy must "
                                "provide `void update(const robot_kinematics_data<R>&)` (place the robot from link "
                                "poses already computed)")
  TASKMATRIX_COLLISION_REQUIRES(set_world,
                                "TASKMATRIX_COLLISION_POLICY_MISSING_SET_WORLD: a collision policy must provide `void "
                                "set_world(const WorldState&)`")
  TASKMATRIX_COLLISION_REQUIRES(in_collision,
                                "TASKMATRIX_COLLISION_POLICY_MISSING_IN_COLLISION: a collision policy must provide "
                                "`bool in_collision() const` (itself or the world)")
  TASKMATRIX_COLLISION_REQUIRES(collisions,
                                "TASKMATRIX_COLLISION_POLICY_MISSING_COLLISIONS: a collision policy must provide "
                                "`std::string collisions() const` (what touches what, for messages)")
  TASKMATRIX_COLLISION_REQUIRES(self_collision,
                                "TASKMATRIX_COLLISION_POLICY_MISSING_SELF_COLLISION: a collision policy must provide "
                                "`bool self_collision(std::vector<std::pair<int, int>>* colliding) const`")
  TASKMATRIX_COLLISION_REQUIRES(world_collision,
                                "TASKMATRIX_COLLISION_POLICY_MISSING_WORLD_COLLISION: a collision policy must provide "
                                "`bool world_collision(std::vector<collision::WorldContact>* colliding) const`")
  TASKMATRIX_COLLISION_REQUIRES(distance,
                                "TASKMATRIX_COLLISION_POLICY_MISSING_DISTANCE: a collision policy must provide "
                                "`double distance(int link, std::string_view object) const`")
  TASKMATRIX_COLLISION_REQUIRES(hand_links,
                                "TASKMATRIX_COLLISION_POLICY_MISSING_HAND_LINKS: a collision policy must provide "
                                "`std::vector<int> hand_links(ChainId hand) const` (the links a grasp touches with)")
  TASKMATRIX_COLLISION_REQUIRES(
      describe,
      "TASKMATRIX_COLLISION_POLICY_MISSING_DESCRIBE: a collision policy must provide "
      "`std::string describe(const std::vector<std::pair<int, int>>&) const` and `std::string "
      "describe(const std::vector<collision::WorldContact>&) const`")
  else return true;
}

#undef TASKMATRIX_COLLISION_REQUIRES

namespace detail {
template <class R>
constexpr bool collision_ok() {
  if constexpr (!check_robot_traits<R>())
    return false;
  else
    return check_collision_policy<R>();
}
/// The checked collision policy; the default stands in after a failed check (one error only).
template <class R, bool = collision_ok<R>()>
struct collision_facts {
  using type = typename R::collision_policy;
};
template <class R>
struct collision_facts<R, false> {
  using type = CollisionModel<R>;
};
}  // namespace detail

}  // namespace taskmatrix::collision

namespace taskmatrix {
/// Robot `R`'s collision policy (checked): every algorithm that checks collisions holds one of
/// these, constructed from the model and the allowed collisions.
template <class R>
using robot_collision = typename collision::detail::collision_facts<R>::type;
}  // namespace taskmatrix
