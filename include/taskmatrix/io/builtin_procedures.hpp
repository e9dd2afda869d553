#pragma once
/// \file builtin_procedures.hpp
/// The procedural libraries every matrix file may name without a plugin file: `reach.so`,
/// `grasp.so`, `release.so` and `facing.so`, registered in a MatrixContext by
/// add_builtin_procedures().

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/io/detail/unavailable_skills.hpp>
#include <taskmatrix/io/matrix_context.hpp>
#include <taskmatrix/task/facing.hpp>
#include <taskmatrix/task/grasp_release.hpp>
#include <taskmatrix/task/reach.hpp>

#include <memory>
#include <optional>
#include <string>

namespace taskmatrix::io {

namespace detail {

/// `reach.so`: a ReachTask with the context's planner (and grasping skill, for `object`).
template <class R>
std::shared_ptr<Task<R>> make_reach_task(const ProceduralSpec<R>& spec) {
  spec.allow_procedural({});
  std::shared_ptr<MotionPlanningSkill<R>> planner = spec.context->planner;
  if (!planner) {
    if (spec.context->planner_unavailable.empty())
      throw ModelError("library 'reach.so' needs a motion-planning skill: set MatrixContext::planner before loading");
    const std::string why = "needs a motion-planning skill, and " + spec.model().name +
                            " can have none: " + spec.context->planner_unavailable;
    spec.not_applicable(why);
    planner = std::make_shared<UnavailablePlanner<R>>(why);
  }
  return std::make_shared<ReachTask<R>>(planner, spec.name, spec.context->grasping);
}

/// The closed-hand posture of `grasp.so`: its procedural parameter `posture`, which must cover a
/// single hand chain; nothing when not given (or not supplied on this robot).
template <class R>
std::optional<Posture<R>> closed_hand_posture(const ProceduralSpec<R>& spec) {
  std::optional<Posture<R>> closed;
  if (const std::string* file = spec.procedural("posture");
      file && !spec.posture(*file)->chains.empty()) {  // empty: not supplied here
    closed = *spec.posture(*file);
    const auto& table = spec.model().chains;
    const auto hands = table.find_abstract("singlehand");
    bool hand = false;
    std::string candidates;
    if (hands)
      for (ChainId id : table.abstract_chains()[*hands].candidates) {
        hand = hand || (closed->chains.size() == 1 && closed->chains.contains(id));
        candidates += (candidates.empty() ? "" : ", ") + table[id].name;
      }
    if (!hand)
      throw ModelError(
          "the closed-hand posture '" + *file + "' must cover a single hand chain (" +
          (candidates.empty() ? std::string("this robot has no singlehand chain") : "one of " + candidates) +
          "): name a posture of one hand");
  }
  return closed;
}

/// `grasp.so`: a GraspTask with the context's grasping skill and the closed-hand posture.
template <class R>
std::shared_ptr<Task<R>> make_grasp_task(const ProceduralSpec<R>& spec) {
  spec.allow_procedural({"posture"});
  std::shared_ptr<GraspingSkill<R>> grasping = spec.context->grasping;
  if (!grasping) {
    if (spec.context->grasping_unavailable.empty())
      throw ModelError("library 'grasp.so' needs a grasping skill: set MatrixContext::grasping before loading");
    const std::string why =
        "needs a grasping skill, and " + spec.model().name + " can have none: " + spec.context->grasping_unavailable;
    spec.not_applicable(why);
    grasping = std::make_shared<UnavailableGrasping<R>>(why);
  }
  return std::make_shared<GraspTask<R>>(grasping, spec.name, closed_hand_posture(spec));
}

/// `release.so`: a ReleaseTask opening to its procedural parameter `posture` (default
/// `ungrasp-posture.xml`).
template <class R>
std::shared_ptr<Task<R>> make_release_task(const ProceduralSpec<R>& spec) {
  spec.allow_procedural({"posture"});
  const std::string* file = spec.procedural("posture");
  return std::make_shared<ReleaseTask<R>>(*spec.posture(file ? *file : std::string("ungrasp-posture.xml")), spec.name);
}

/// `facing.so`: a FacingTask.
template <class R>
std::shared_ptr<Task<R>> make_facing_task(const ProceduralSpec<R>& spec) {
  spec.allow_procedural({});
  return std::make_shared<FacingTask<R>>(spec.name);
}

}  // namespace detail

/// Registers the built-in procedural libraries in `context`: `reach.so` (ReachTask: planner and
/// grasping), `grasp.so` (GraspTask: grasping; procedural parameter `posture`, the closed hand),
/// `release.so` (ReleaseTask; procedural parameter `posture`, default `ungrasp-posture.xml`) and
/// `facing.so` (FacingTask).
template <class R>
void add_builtin_procedures(MatrixContext<R>& context) {
  context.procedures["reach.so"] = &detail::make_reach_task<R>;
  context.procedures["grasp.so"] = &detail::make_grasp_task<R>;
  context.procedures["release.so"] = &detail::make_release_task<R>;
  context.procedures["facing.so"] = &detail::make_facing_task<R>;
}

}  // namespace taskmatrix::io
