#pragma once
/// \file effects.hpp
/// What a task does to a condition when it completes, as the sequence planner sees it
/// (sequence_planner.hpp). Three sources, in this order:
///
/// 1. The task's declared effects (Task::effect, `<effect condition="..." value="..."/>`).
/// 2. A postural task and a postural condition: the task makes the condition true when its
///    posture sets every joint the condition looks at to within the condition's tolerance, and
///    false when it moves any of those joints elsewhere.
/// 3. Any other task and a postural condition: the task moves the joints of every chain it may be
///    granted; when those include a joint the condition looks at, the condition is taken to be
///    false afterwards (the planner cannot know where a motion or a procedure leaves them).
///
/// Other conditions (chains free, `all`/`any`/`not` of others) change only by declared effects.

#include <taskmatrix/condition/postural.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/task/postural.hpp>
#include <taskmatrix/task/task.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace taskmatrix::sequence {

/// What a completed task does to a condition.
enum class Change {
  none,         ///< leaves it as it was
  makes_true,   ///< it holds afterwards
  makes_false,  ///< it does not hold afterwards
};

/// The joints `task` may move on `model`: those of every chain its request may be granted
/// (every candidate of an abstract chain). Empty when the request names chains the robot lacks.
template <class R>
std::vector<int> joints_moved(const RobotModel<R>& model, const Task<R>& task) {
  std::vector<int> out;
  ChainRequest request;
  try {
    request = task.chain_request(model);
  } catch (const ModelError&) {
    return out;  // not applicable here: the planner leaves such tasks out anyway
  }
  auto add = [&](ChainId chain) {
    for (int joint : model.chains[chain].joints) out.push_back(joint);
  };
  for (int t = 0; t < request.size; ++t) {
    const auto& term = request.terms[static_cast<std::size_t>(t)];
    if (!term.abstract) {
      add(static_cast<ChainId>(term.index));
      continue;
    }
    for (ChainId candidate : model.chains.abstract_chains()[term.index].candidates) add(candidate);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// What `task` does to `condition` when it completes (the rules in this file's comment), given
/// `moved`, the sorted joints_moved() of the task.
template <class R>
Change effect_on(const Task<R>& task, const Condition<R>& condition, const std::vector<int>& moved) {
  for (const auto& effect : task.effects())
    if (effect.condition.name() == condition.name()) return effect.value ? Change::makes_true : Change::makes_false;
  const auto* postural = dynamic_cast<const taskmatrix::detail::PosturalCondition<R>*>(condition.impl().get());
  if (!postural) return Change::none;
  const std::vector<int>& wanted = postural->posture.joints;
  if (const auto* moving = dynamic_cast<const PosturalTask<R>*>(&task)) {
    const Posture<R>& reached = moving->posture();
    bool all = true, any = false;
    for (int joint : wanted) {
      const bool set = std::find(reached.joints.begin(), reached.joints.end(), joint) != reached.joints.end();
      const bool there =
          set && std::abs(static_cast<double>(reached.position(joint)) -
                          static_cast<double>(postural->posture.position(joint))) <= postural->tolerance.position;
      all = all && there;
      any = any || set;
    }
    if (all && !wanted.empty()) return Change::makes_true;
    return any ? Change::makes_false : Change::none;
  }
  for (int joint : wanted)
    if (std::binary_search(moved.begin(), moved.end(), joint)) return Change::makes_false;
  return Change::none;
}

/// What `task` does to `condition` when it completes (the rules in this file's comment).
template <class R>
Change effect_on(const RobotModel<R>& model, const Task<R>& task, const Condition<R>& condition) {
  return effect_on(task, condition, joints_moved(model, task));
}

}  // namespace taskmatrix::sequence
