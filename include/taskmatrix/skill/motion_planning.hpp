#pragma once
/// \file motion_planning.hpp
/// The motion-planning skill as tasks see it: robot-independent, planner-independent. The OMPL
/// adapter provides it (planning::PlanningSkill); tests may provide their own.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>

#include <string>
#include <vector>

namespace taskmatrix {

/// A collision-free joint-space path, or why there is none.
template <class R>
struct PlannedPath {
  bool success = false;  ///< a path was found
  std::string reason;    ///< why not
  std::vector<JointVector<R>>
      waypoints;             ///< full joint vectors, start to goal; straight segments between them are collision-free
  double planning_time = 0;  ///< s
};

/// Plans collision-free joint-space paths for some chains of robot `R`.
template <class R>
class MotionPlanningSkill {
public:
  virtual ~MotionPlanningSkill() = default;
  /// A path moving only the joints of `chains` from `start` to `goal` (other entries of `goal`
  /// ignored), with the base at `base`, among `world`'s objects.
  virtual PlannedPath<R> plan(ChainSet chains, const JointVector<R>& start, const JointVector<R>& goal,
                              const BasePose& base, const WorldState& world) = 0;
  /// True when the robot at `q`, `base` touches neither itself nor `world`; `why` names the contacts.
  virtual bool valid(const JointVector<R>& q, const BasePose& base, const WorldState& world,
                     std::string* why = nullptr) = 0;
};

}  // namespace taskmatrix
