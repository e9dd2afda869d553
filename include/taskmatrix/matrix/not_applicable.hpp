#pragma once
/// \file not_applicable.hpp
/// Tasks and conditions kept in a matrix although this robot cannot run them (paper VI-D, one
/// matrix for several robots): they show what they are and refuse, with the reason, to run.

#include <taskmatrix/condition/condition.hpp>
#include <taskmatrix/core/error.hpp>
#include <taskmatrix/task/task.hpp>

#include <memory>
#include <string>
#include <vector>

namespace taskmatrix {

/// A task kept in the matrix although it cannot run on this robot: the robot lacks a part it
/// needs (a hand), a file it names, or a skill. It shows the task's name, class, chains,
/// parameters, tags and conditions, so that queries see it as they would the task on another
/// robot; chain_request() and instantiate() refuse with the reason, so it is never admitted.
/// MatrixEdit marks its entry not applicable.
template <class R>
class NotApplicableTask final : public Task<R> {
public:
  /// `inner` as it would be, kept for what it shows (made with stand-ins for what the robot
  /// lacks: never run it), not applicable for `reason`.
  NotApplicableTask(std::shared_ptr<const Task<R>> inner, std::string reason)
      : Task<R>(inner->name(), inner->task_class(), inner->chains(), inner->schema()),
        reason_(std::move(reason)),
        inner_(std::move(inner)) {
    this->adopt_declarations(*inner_);
  }
  /// A task that could not even be made here, known by its name, class, chains and (declared)
  /// parameters only.
  NotApplicableTask(std::string name, TaskClass task_class, std::string chains, ParameterSchema schema,
                    std::string reason)
      : Task<R>(std::move(name), task_class, std::move(chains), std::move(schema)), reason_(std::move(reason)) {}

  /// Takes `other`'s tags, conditions and effects (a stand-in made after the task it stands for).
  void adopt(const Task<R>& other) { this->adopt_declarations(other); }
  /// Why it cannot run on this robot.
  const std::string& reason() const noexcept { return reason_; }
  /// The task as made with stand-ins (to show its states, say), or nullptr. Never run it.
  const Task<R>* inner() const noexcept { return inner_.get(); }

  /// Refuses: the task is not applicable on this robot.
  ChainRequest chain_request(const RobotModel<R>& model) const override { throw ModelError(refusal(model)); }
  /// Refuses: the task is not applicable on this robot.
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters&) const override {
    throw ModelError(refusal(model));
  }

private:
  std::string refusal(const RobotModel<R>& model) const {
    return "task '" + this->name() + "' is not applicable on robot '" + model.name + "': " + reason_;
  }
  std::string reason_;
  std::shared_ptr<const Task<R>> inner_;
};

namespace detail {
// The body of a condition about something the robot lacks: it never holds.
template <class R>
struct NotApplicableCondition final : ConditionBase<R> {
  NotApplicableCondition(std::string n, std::string r, bool t = false)
      : ConditionBase<R>(std::move(n)), reason(std::move(r)), tentative(t) {}
  bool evaluate(const ConditionContext<R>&, std::string* why) const override {
    if (why) *why = "'" + this->name + "' is not applicable on this robot: " + reason;
    return false;
  }
  std::string reason;
  bool
      tentative;  // only because a file is not supplied (it may be for a part the robot lacks): a task that applies may not use it
};

template <class R>
const NotApplicableCondition<R>* not_applicable_body(const Condition<R>& condition) {
  return dynamic_cast<const NotApplicableCondition<R>*>(condition.impl().get());
}
}  // namespace detail

/// A condition `name` kept although it is about something this robot lacks (a hand posture on a
/// robot without hands), not applicable for `reason`: it never holds, and its entry says why.
template <class R>
Condition<R> not_applicable_condition(std::string name, std::string reason) {
  return Condition<R>(std::make_shared<const detail::NotApplicableCondition<R>>(std::move(name), std::move(reason)));
}

}  // namespace taskmatrix
