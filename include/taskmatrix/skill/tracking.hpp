#pragma once
/// \file tracking.hpp
/// The trajectory-tracking skill (paper III-D): follows a motion independently of the controller.
/// It turns a trajectory set into simulator commands (position, velocity and acceleration
/// references); the kinematic simulator moves to the set-points, the dynamic simulator's
/// computed-torque controller uses all three. A task never knows which one it drives.

#include <taskmatrix/core/command.hpp>
#include <taskmatrix/motion/trajectory_set.hpp>

namespace taskmatrix {

/// Plays one motion from a start time; other joints keep whatever the command already holds.
template <class R>
class TrajectoryTracker {
public:
  /// Tracks `motion` (kept by reference: it must outlive the tracker) starting at time `start`.
  TrajectoryTracker(const TrajectorySet<R>& motion, double start) : motion_(&motion), start_(start) {}

  /// Writes the motion's references at time `now` into `command` (its joints only). Allocation-free.
  void command_at(double now, RobotCommand<R>& command) const {
    motion_->evaluate(now - start_, command.position, command.velocity, command.acceleration);
  }

  /// True once a non-periodic motion has played to its end.
  bool finished(double now) const noexcept { return !motion_->periodic() && now - start_ >= motion_->duration(); }

  /// The motion.
  const TrajectorySet<R>& motion() const noexcept { return *motion_; }

private:
  const TrajectorySet<R>* motion_;
  double start_;
};

/// Runs `simulator` (kinematic or dynamic) while `tracker` commands it, for `duration` seconds;
/// returns the largest joint error between reference and state on the motion's joints, counted
/// from `settle` seconds on (the start transient is not tracking error).
template <class R, class Simulator>
double track(Simulator& simulator, const TrajectoryTracker<R>& tracker, double duration, double settle = 0) {
  const double from = simulator.time() + settle;
  auto command = simulator.hold();
  auto reference = command;
  double worst = 0;
  const double end = simulator.time() + duration;
  while (simulator.time() < end - 1e-12) {
    tracker.command_at(simulator.time() + simulator.step_size(), command);
    simulator.step(command);
    tracker.command_at(simulator.time(), reference);
    if (simulator.time() < from) continue;
    for (const auto& trajectory : tracker.motion().trajectories())
      for (int joint : trajectory.joints())
        worst = std::max(worst,
                         std::abs(static_cast<double>(reference.position(joint) - simulator.state().position(joint))));
  }
  return worst;
}

}  // namespace taskmatrix
