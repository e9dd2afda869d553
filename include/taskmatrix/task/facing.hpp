#pragma once
/// \file facing.hpp
/// The facing task (paper V-D): servo the base heading to face a person whose position changes.
/// Recurrent: it sends `goal-achieved` each time it comes to face the person within the tolerance
/// and keeps running until it is terminated (or, when `duration` > 0, until that long has passed).
/// A person the world does not know (not seen yet, or lost from sight) is searched for: the base
/// turns on the spot at half its top angular speed (towards where the person was last, else to the
/// left) until perception puts them in the world, for at most `search` seconds each time; then it
/// fails, saying so. Chains: `base`. Parameters: `person` (person), `tolerance` (rad, default
/// 0.05), `duration`, `search` (s, default 20; 0: fail at once when the person is unknown).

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
    s.add({"search", ParameterType::floating, ParameterValue(20.0), 0.0, 1e6});
    return s;
  }
};

namespace detail {
template <class R>
class FacingRun final : public TaskRun<R> {
public:
  FacingRun(const RobotModel<R>& model, std::string person, double tolerance, double duration, double search)
      : model_(&model), person_(std::move(person)), tolerance_(tolerance), duration_(duration), search_(search) {}

  StepResult start(TaskContext<R>& context, Outbox&) override {
    if (!context.world.find_person(person_) && !(search_ > 0))
      return StepResult::failed("there is no person called '" + person_ + "'");
    start_ = lost_since_ = context.time;
    return StepResult::running();
  }

  StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox& outbox) override {
    const Person* person = context.world.find_person(person_);
    if (!person) return look_for(context, command);
    lost_ = false;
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
    last_error_ = error;
    return StepResult::running();
  }

private:
  // The person is not in the world: turn on the spot to look for them, for at most search_ s
  // since they were last seen (or since the start). Allocation-free.
  StepResult look_for(TaskContext<R>& context, GuardedCommand<R>& command) noexcept {
    if (!lost_) {
      lost_ = true;
      lost_since_ = context.time;
      has_bearing_ = false;  // no bearing rate across the gap
      facing_ = false;
    }
    if (!(search_ > 0) || context.time - lost_since_ >= search_) {
      FixedString<192> why;
      if (search_ > 0)
        why.format("no person called '%s' seen in %.1f s of turning to look for them", person_.c_str(), search_);
      else
        why.format("the person it was facing, '%s', is gone", person_.c_str());
      return StepResult::failed(why.view());
    }
    const double turn = 0.5 * model_->base.max_angular_velocity;
    command.set_base(BaseVelocity{0.0, 0.0, last_error_ < 0 ? -turn : turn});  // towards where they were
    if (duration_ > 0 && context.time - start_ >= duration_) return StepResult::completed();
    return StepResult::running();
  }

  const RobotModel<R>* model_;
  std::string person_;
  double tolerance_, duration_, search_;
  double start_ = 0;
  bool lost_ = false;      // the person is not in the world now
  double lost_since_ = 0;  // since when (the start, when never seen)
  double last_error_ = 0;  // the heading error when last seen (its sign: which way they went)
  bool facing_ = false;
  bool has_bearing_ = false;
  double last_bearing_ = 0;
};
}  // namespace detail

template <class R>
std::unique_ptr<TaskRun<R>> FacingTask<R>::instantiate(const RobotModel<R>& model, const Parameters& parameters) const {
  return std::make_unique<detail::FacingRun<R>>(model, parameters.get<std::string>("person"),
                                                parameters.number("tolerance"), parameters.number("duration"),
                                                parameters.number("search"));
}

}  // namespace taskmatrix
