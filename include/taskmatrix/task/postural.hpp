#pragma once
/// \file postural.hpp
/// Postural tasks (paper V-A2): drive the declared chains to a named posture along a collision-free
/// path from the motion-planning skill, announcing `planning-started` first. The path is planned
/// in service() (needs_service()), off the control thread when the execution manager has
/// planning workers. Used to satisfy
/// postural preconditions (get-ready-to-wave) and for gestures. A posture authored for one limb is
/// mirrored when the run is granted the other.

#include <taskmatrix/condition/postural.hpp>
#include <taskmatrix/motion/path_timing.hpp>
#include <taskmatrix/skill/motion_planning.hpp>
#include <taskmatrix/task/task.hpp>

#include <memory>

namespace taskmatrix {

/// A postural task.
template <class R>
class PosturalTask : public Task<R> {
public:
  /// Drives `chains` to `posture` with paths from `planner` (shared; one plan at a time).
  PosturalTask(std::string name, std::string chains, Posture<R> posture,
               std::shared_ptr<MotionPlanningSkill<R>> planner, PostureTolerance tolerance = {})
      : Task<R>(std::move(name), TaskClass::postural, std::move(chains), ParameterSchema{}),
        posture_(std::move(posture)),
        planner_(std::move(planner)),
        tolerance_(tolerance) {
    if (!planner_) throw ModelError("postural task '" + this->name() + "' needs a motion-planning skill");
  }

  /// The posture it drives to.
  const Posture<R>& posture() const noexcept { return posture_; }

  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& parameters) const override;

private:
  Posture<R> posture_;
  std::shared_ptr<MotionPlanningSkill<R>> planner_;
  PostureTolerance tolerance_;
};

namespace detail {
template <class R>
class PosturalRun final : public TaskRun<R> {
public:
  PosturalRun(const RobotModel<R>& model, Posture<R> posture, std::shared_ptr<MotionPlanningSkill<R>> planner,
              PostureTolerance tolerance)
      : posture_(std::move(posture)),
        planner_(std::move(planner)),
        tolerance_(tolerance),
        q_(model.constant(0)),
        qd_(model.constant(0)),
        qdd_(model.constant(0)) {
    try {
      mirrored_ = mirror_posture(model, posture_);
      has_mirror_ = true;
    } catch (const ModelError&) {}
  }

  // Picks the posture for the granted chains and asks for a plan: service() plans, off the
  // control thread when the manager has planning workers; the joints hold still until then.
  StepResult start(TaskContext<R>& context, Outbox& outbox) override {
    if (context.granted.contains(posture_.chains))
      target_ = &posture_;
    else if (has_mirror_ && context.granted.contains(mirrored_.chains))
      target_ = &mirrored_;
    else
      return StepResult::failed("the posture is for chains this run was not granted");
    outbox.post(MessageKind::planning_started, context.time);
    planned_ = false;
    return StepResult::running();
  }

  /// True until service() has planned the path.
  bool needs_service() const noexcept override { return !planned_; }

  /// Plans from where the robot stands (it holds still meanwhile) to the posture.
  StepResult service(TaskContext<R>& context, Outbox&) override {
    planned_ = true;
    JointVector<R> goal = context.robot.position;
    target_->apply_to(goal);
    const auto path = planner_->plan(target_->chains, context.robot.position, goal, context.robot.base, context.world);
    if (!path.success) return StepResult::failed(path.reason);
    trajectory_ = time_path(context.model, target_->chains, path.waypoints);
    at_posture_ = std::make_unique<Condition<R>>(postural_condition<R>(target_->name, *target_, tolerance_));
    clock_started_ = false;  // the motion starts at the next step, however long the plan took
    return StepResult::running();
  }

  StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox&) override {
    if (!clock_started_) {
      start_time_ = context.time;
      clock_started_ = true;
    }
    const double t = context.time - start_time_;
    command_trajectory(command, trajectory_, t, q_, qd_, qdd_);
    if (t < trajectory_.duration()) return StepResult::running();
    if (at_posture_->holds({context.model, context.robot, context.world, context.granted}))
      return StepResult::completed();
    if (t > trajectory_.duration() + 5.0) return StepResult::failed("the chains did not settle at the posture");
    return StepResult::running();
  }

private:
  Posture<R> posture_, mirrored_;
  bool has_mirror_ = false;
  const Posture<R>* target_ = &posture_;  // the posture or its mirror, as granted
  bool planned_ = true, clock_started_ = false;
  std::shared_ptr<MotionPlanningSkill<R>> planner_;
  PostureTolerance tolerance_;
  JointTrajectory<R> trajectory_;
  std::unique_ptr<Condition<R>> at_posture_;
  double start_time_ = 0;
  JointVector<R> q_, qd_, qdd_;
};
}  // namespace detail

template <class R>
std::unique_ptr<TaskRun<R>> PosturalTask<R>::instantiate(const RobotModel<R>& model, const Parameters&) const {
  return std::make_unique<detail::PosturalRun<R>>(model, posture_, planner_, tolerance_);
}

}  // namespace taskmatrix
