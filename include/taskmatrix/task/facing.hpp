#pragma once
/// \file facing.hpp
/// The facing task (paper V-D): servo the base heading to face a person whose position changes.
/// Recurrent: it sends `goal-achieved` each time it comes to face the person within the tolerance
/// and keeps running until it is terminated (or, when `duration` > 0, until that long has passed).
/// Chains: `base`. Parameters: `person` (person), `tolerance` (rad, default 0.05), `duration`.

#include <taskmatrix/skill/locomotion.hpp>
#include <taskmatrix/task/task.hpp>

#include <cmath>

namespace taskmatrix {

/// The facing task.
template <class R>
class FacingTask : public Task<R> {
public:
  /// A facing task.
  explicit FacingTask(std::string name = "facing")
      : Task<R>(std::move(name), TaskClass::procedural, "base", make_schema()) {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& parameters) const override;

private:
  static ParameterSchema make_schema() {
    ParameterSchema s;
    s.add({"person", ParameterType::person, std::nullopt});
    s.add({"tolerance", ParameterType::floating, ParameterValue(0.05), 1e-3, 1.0});
    s.add({"duration", ParameterType::floating, ParameterValue(0.0), 0.0, 1e6});
    return s;
  }
};

namespace detail {
template <class R>
class FacingRun final : public TaskRun<R> {
public:
  FacingRun(const RobotModel<R>& model, std::string person, double tolerance, double duration)
      : model_(&model), person_(std::move(person)), tolerance_(tolerance), duration_(duration) {}

  StepResult start(TaskContext<R>& context, Outbox&) override {
    if (!context.world.find_person(person_)) return StepResult::failed("there is no person called '" + person_ + "'");
    start_ = context.time;
    return StepResult::running();
  }

  StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox& outbox) override {
    const Person* person = context.world.find_person(person_);
    if (!person) return StepResult::failed("the person it was facing is gone");
    const double error = facing_error(context.robot.base, person->position.head<2>());
    const double limit = model_->base.max_angular_velocity;
    // Turn with the person's bearing rate (feed-forward) plus a proportional correction, so a
    // walking person is followed without a standing lag.
    const double bearing =
        std::atan2(person->position.y() - context.robot.base.y, person->position.x() - context.robot.base.x);
    const double rate = has_bearing_ ? std::remainder(bearing - last_bearing_, 2 * M_PI) / context.step : 0.0;
    last_bearing_ = bearing;
    has_bearing_ = true;
    command.set_base(BaseVelocity{0.0, 0.0, std::clamp(rate + 3.0 * error, -limit, limit)});
    const bool facing = std::abs(error) <= tolerance_;
    if (facing && !facing_) outbox.post(MessageKind::goal_achieved, context.time);
    facing_ = facing;
    if (duration_ > 0 && context.time - start_ >= duration_) return StepResult::completed();
    return StepResult::running();
  }

private:
  const RobotModel<R>* model_;
  std::string person_;
  double tolerance_, duration_;
  double start_ = 0;
  bool facing_ = false;
  bool has_bearing_ = false;
  double last_bearing_ = 0;
};
}  // namespace detail

template <class R>
std::unique_ptr<TaskRun<R>> FacingTask<R>::instantiate(const RobotModel<R>& model, const Parameters& parameters) const {
  return std::make_unique<detail::FacingRun<R>>(model, parameters.get<std::string>("person"),
                                                parameters.number("tolerance"), parameters.number("duration"));
}

}  // namespace taskmatrix
