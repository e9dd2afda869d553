#pragma once
/// \file unavailable_skills.hpp
/// Stand-ins for a skill this robot cannot have, given to the tasks that are kept not applicable
/// (so that their names, chains and parameters are known); they are never run, and say why if asked.

#include <taskmatrix/skill/grasping.hpp>
#include <taskmatrix/skill/motion_planning.hpp>

#include <limits>
#include <string>
#include <utility>

namespace taskmatrix::io::detail {

/// A motion-planning skill that plans nothing, giving `reason`.
template <class R>
class UnavailablePlanner final : public MotionPlanningSkill<R> {
public:
  /// The stand-in, saying `reason` when asked.
  explicit UnavailablePlanner(std::string reason) : reason_(std::move(reason)) {}
  /// No path, with the reason.
  PlannedPath<R> plan(ChainSet, const JointVector<R>&, const JointVector<R>&, const BasePose&,
                      const WorldState&) override {
    PlannedPath<R> path;
    path.reason = reason_;
    return path;
  }
  /// Never valid, with the reason.
  bool valid(const JointVector<R>&, const BasePose&, const WorldState&, std::string* why) override {
    if (why) *why = reason_;
    return false;
  }

private:
  std::string reason_;
};

/// A grasping skill that configures no grasp, giving `reason`.
template <class R>
class UnavailableGrasping final : public GraspingSkill<R> {
public:
  /// The stand-in, saying `reason` when asked.
  explicit UnavailableGrasping(std::string reason) : reason_(std::move(reason)) {}
  /// No grasp, with the reason.
  GraspPlan configure(ChainId, const WorldObject&, const Eigen::Isometry3d&) override {
    GraspPlan plan;
    plan.reason = reason_;
    return plan;
  }
  /// Infinite: nothing is near.
  double clearance(ChainId, const JointVector<R>&, const BasePose&, const WorldObject&) override {
    return std::numeric_limits<double>::infinity();
  }

private:
  std::string reason_;
};

}  // namespace taskmatrix::io::detail
