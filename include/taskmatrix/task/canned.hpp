#pragma once
/// \file canned.hpp
/// Canned tasks (paper V-A1): play a motion (a trajectory set) in position control. Aperiodic
/// ones (bow) play it once over the requested `duration`; periodic ones (wave) repeat one period
/// of `period` seconds for `duration` seconds. Only the timing changes: the motion is scaled to
/// the request and then retimed, if it must be, so that velocity, acceleration and effort limits
/// hold. Declared on one limb, the motion plays mirrored when the run is granted the other one.

#include <taskmatrix/motion/retiming.hpp>
#include <taskmatrix/motion/trajectory_set.hpp>
#include <taskmatrix/task/task.hpp>

#include <cmath>
#include <memory>

namespace taskmatrix {

/// A canned task over a shared motion.
template <class R>
class CannedTask : public Task<R> {
public:
  /// A canned task `name` playing `motion`; `periodic` makes it a canned periodic task. `chains`
  /// empty means the chains the motion drives on this robot. `inverse_dynamics` (optional)
  /// brings effort limits into retiming.
  CannedTask(std::string name, std::shared_ptr<const TrajectorySet<R>> motion, bool periodic, std::string chains = {},
             InverseDynamicsFunction<R> inverse_dynamics = nullptr)
      : Task<R>(std::move(name), periodic ? TaskClass::canned_periodic : TaskClass::canned_aperiodic, std::move(chains),
                make_schema(periodic)),
        motion_(std::move(motion)),
        periodic_(periodic),
        inverse_dynamics_(std::move(inverse_dynamics)) {
    if (!motion_) throw ModelError("canned task '" + this->name() + "' needs a motion");
  }

  /// The motion.
  const TrajectorySet<R>& motion() const noexcept { return *motion_; }

  /// The declared chains, or the motion's own.
  ChainRequest chain_request(const RobotModel<R>& model) const override {
    if (!this->chains().empty()) return model.chains.parse(this->chains());
    return model.chains.parse(model.chains.names(motion_->chains()));
  }

  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& parameters) const override;

private:
  static ParameterSchema make_schema(bool periodic) {
    ParameterSchema s;
    s.add({"duration", ParameterType::floating, std::nullopt, 1e-3, 3600.0});
    if (periodic) s.add({"period", ParameterType::floating, std::nullopt, 1e-2, 600.0});
    return s;
  }

  std::shared_ptr<const TrajectorySet<R>> motion_;
  bool periodic_;
  InverseDynamicsFunction<R> inverse_dynamics_;
};

namespace detail {
template <class R>
class CannedRun final : public TaskRun<R> {
public:
  CannedRun(const RobotModel<R>& model, TrajectorySet<R> authored, TrajectorySet<R> mirrored, bool periodic,
            double duration)
      : authored_(std::move(authored)),
        mirrored_(std::move(mirrored)),
        periodic_(periodic),
        duration_(duration),
        q_(model.constant(0)),
        qd_(model.constant(0)),
        qdd_(model.constant(0)) {}

  StepResult start(TaskContext<R>& context, Outbox&) override {
    if (context.granted.contains(authored_.chains()))
      playing_ = &authored_;
    else if (!mirrored_.trajectories().empty() && context.granted.contains(mirrored_.chains()))
      playing_ = &mirrored_;
    else
      return StepResult::failed("the motion drives chains this run was not granted, and has no mirror among them");
    start_time_ = context.time;
    // A periodic motion plays whole periods: the first that reaches the requested duration ends it.
    const double period = playing_->duration();
    play_time_ = periodic_ ? std::ceil(duration_ / period - 1e-9) * period : period;
    q_ = context.robot.position;
    playing_->evaluate(0.0, q_, qd_, qdd_);
    return StepResult::running();
  }

  StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox&) override {
    const double t = context.time - start_time_;
    const bool playing = t < play_time_;
    playing_->evaluate(playing ? t : (periodic_ ? 0.0 : play_time_), q_, qd_, qdd_);
    for (const auto& trajectory : playing_->trajectories())
      for (int joint : trajectory.joints())
        command.set(joint, static_cast<double>(q_(joint)), playing ? static_cast<double>(qd_(joint)) : 0.0,
                    playing ? static_cast<double>(qdd_(joint)) : 0.0);
    if (playing) return StepResult::running();
    // Done playing: hold the end point until the joints are still.
    bool still = true;
    for (const auto& trajectory : playing_->trajectories())
      for (int joint : trajectory.joints())
        still = still && std::abs(static_cast<double>(context.robot.velocity(joint))) < 1e-3 &&
                std::abs(static_cast<double>(context.robot.acceleration(joint))) < 1e-2 &&
                std::abs(static_cast<double>(context.robot.position(joint) - q_(joint))) < 1e-3;
    if (still) return StepResult::completed();
    if (t > play_time_ + 5.0) return StepResult::failed("the joints did not come to rest at the end of the motion");
    return StepResult::running();
  }

private:
  TrajectorySet<R> authored_, mirrored_;
  const TrajectorySet<R>* playing_ = nullptr;
  bool periodic_;
  double duration_;
  double start_time_ = 0, play_time_ = 0;
  JointVector<R> q_, qd_, qdd_;
};
}  // namespace detail

template <class R>
std::unique_ptr<TaskRun<R>> CannedTask<R>::instantiate(const RobotModel<R>& model, const Parameters& parameters) const {
  const double duration = parameters.number("duration");
  TrajectorySet<R> scaled = motion_->with_duration(periodic_ ? parameters.number("period") : duration);
  // Joints the motion does not drive sit wherever they are; retime with them at zero.
  const JointVector<R> context = model.constant(0).cwiseMax(model.lower).cwiseMin(model.upper);
  auto authored = retime_to_limits(model, scaled, context, inverse_dynamics_);
  TrajectorySet<R> mirrored;
  try {
    mirrored = retime_to_limits(model, scaled.mirrored(model), context, inverse_dynamics_).motion;
  } catch (const ModelError&) {
    // Not every motion has a mirror image on every robot (a head nod): it then plays as authored only.
  }
  return std::make_unique<detail::CannedRun<R>>(model, std::move(authored.motion), std::move(mirrored), periodic_,
                                                duration);
}

}  // namespace taskmatrix
