#pragma once
/// \file planning_skill.hpp
/// The motion-planning skill bound to OMPL and FCL: what postural tasks plan with.

#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/planning/planner.hpp>
#include <taskmatrix/skill/motion_planning.hpp>

#include <mutex>

namespace taskmatrix::planning {

/// MotionPlanningSkill<R> over MotionPlanner<R> (RRTConnect by default, FCL validity checks).
/// Safe to share between threads (the execution manager's planning workers, say): its calls are
/// serialised, one plan or check at a time, each against the world it is given.
template <class R>
class PlanningSkill final : public MotionPlanningSkill<R> {
public:
  /// A skill for `model` with the collision exclusions its `resources` name (a LoadError when they
  /// name none) and `options` for every plan.
  PlanningSkill(const RobotModel<R>& model, const RobotResources& resources, PlannerOptions options = {})
      : planner_(model, collision::read_collision_exclusions(model, resources)), options_(options) {}
  /// A skill with explicit exclusions.
  PlanningSkill(const RobotModel<R>& model, const collision::AllowedCollisions& allowed, PlannerOptions options = {})
      : planner_(model, allowed), options_(options) {}

  PlannedPath<R> plan(ChainSet chains, const JointVector<R>& start, const JointVector<R>& goal, const BasePose& base,
                      const WorldState& world) override {
    std::lock_guard<std::mutex> lock(mutex_);
    planner_.set_world(world);
    PlannerOptions options = options_;
    options.base = base;
    auto result = planner_.plan(chains, start, goal, options);
    PlannedPath<R> out;
    out.success = result.success;
    out.reason = std::move(result.reason);
    out.waypoints = std::move(result.waypoints);
    out.planning_time = result.planning_time;
    return out;
  }

  bool valid(const JointVector<R>& q, const BasePose& base, const WorldState& world, std::string* why) override {
    std::lock_guard<std::mutex> lock(mutex_);
    planner_.set_world(world);
    return planner_.valid(q, base, why);
  }

  /// The planner, for settings and checks (not serialised: not while the skill may be planning).
  MotionPlanner<R>& planner() noexcept { return planner_; }

private:
  std::mutex mutex_;
  MotionPlanner<R> planner_;
  PlannerOptions options_;
};

}  // namespace taskmatrix::planning
