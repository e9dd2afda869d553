#pragma once
/// \file standard_skills.hpp
/// use_standard_skills(): gives a matrix context the library's planning and grasping skills
/// (OMPL and FCL) when the robot has a collision model that allows them, and otherwise says why
/// not, so that the tasks needing them load as not applicable with that reason.

#include <taskmatrix/collision/grasp_skill.hpp>
#include <taskmatrix/io/matrix_context.hpp>
#include <taskmatrix/planning/planning_skill.hpp>

#include <memory>
#include <string>

namespace taskmatrix::planning {

namespace detail {
// No skills, and why: the robot declares no collision model.
template <class R>
void without_collision_model(io::MatrixContext<R>& context) {
  const std::string why =
      "the robot declares no collision model (collision_policy = taskmatrix::no_collision), and planning and "
      "grasping are checked against one";
  context.planner = nullptr;
  context.grasping = nullptr;
  context.planner_unavailable = why;
  context.grasping_unavailable = why;
}
}  // namespace detail

/// Sets `context.planner` (PlanningSkill) and `context.grasping` (GraspSkill) for its robot, with
/// the collision exclusions `context.resources` names (a LoadError when it names none: generate
/// them, or give them with the other overload). A robot that declares `collision_policy =
/// taskmatrix::no_collision` gets neither, and planner_unavailable / grasping_unavailable say so;
/// a collision model the skills cannot use (a ModelError while making them) is kept as the reason
/// the same way.
template <class R>
void use_standard_skills(io::MatrixContext<R>& context) {
  if constexpr (has_collision_model<R>) {
    const RobotModel<R>& model = *context.model;
    const collision::AllowedCollisions allowed = collision::read_collision_exclusions(model, context.resources);
    context.try_planner([&] { return std::make_shared<PlanningSkill<R>>(model, allowed); });
    context.try_grasping([&] { return std::make_shared<collision::GraspSkill<R>>(model, allowed); });
  } else {
    detail::without_collision_model(context);
  }
}

/// As above, with the self-collision exclusions `allowed` (for a robot without an exclusions file,
/// e.g. collision::adjacent_link_pairs(model.description)).
template <class R>
void use_standard_skills(io::MatrixContext<R>& context, const collision::AllowedCollisions& allowed) {
  if constexpr (has_collision_model<R>) {
    const RobotModel<R>& model = *context.model;
    context.try_planner([&] { return std::make_shared<PlanningSkill<R>>(model, allowed); });
    context.try_grasping([&] { return std::make_shared<collision::GraspSkill<R>>(model, allowed); });
  } else {
    detail::without_collision_model(context);
  }
}

}  // namespace taskmatrix::planning
