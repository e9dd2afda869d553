#pragma once
/// \file kinematic_simulator.hpp
/// A kinematic simulator: advances robot state from joint set-points at a fixed step, honouring
/// position, velocity and acceleration limits, and moves the planar base by commanded velocity.

#include <taskmatrix/core/command.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace taskmatrix {

/// Moves a planar base by `command` (body frame) for `dt` seconds: the speed is capped at the
/// base's limits and the constant twist integrated exactly (a circular arc). Both simulators use it.
inline void integrate_base(const BaseSpec& base, const BaseVelocity& command, double dt, BasePose& pose,
                           BaseVelocity& velocity) {
  const double speed = std::hypot(command.forward, command.left);
  const double scale = speed > base.max_linear_velocity && speed > 0 ? base.max_linear_velocity / speed : 1.0;
  BaseVelocity v{command.forward * scale, command.left * scale,
                 std::clamp(command.turn, -base.max_angular_velocity, base.max_angular_velocity)};
  const double yaw = pose.yaw;
  const double dtheta = v.turn * dt;
  double dx_body, dy_body;
  if (std::abs(dtheta) < 1e-12) {
    dx_body = v.forward * dt;
    dy_body = v.left * dt;
  } else {
    const double s = std::sin(dtheta) / v.turn, c = (1 - std::cos(dtheta)) / v.turn;
    dx_body = v.forward * s - v.left * c;
    dy_body = v.forward * c + v.left * s;
  }
  pose.x += std::cos(yaw) * dx_body - std::sin(yaw) * dy_body;
  pose.y += std::sin(yaw) * dx_body + std::cos(yaw) * dy_body;
  pose.yaw = std::remainder(yaw + dtheta, 2 * M_PI);
  velocity = v;
}

/// A kinematic simulator of one robot. Each joint follows its set-point's velocity feed-forward
/// and closes the remaining error as fast as its velocity and acceleration limits allow, stopping
/// on a held set-point without overshoot; positions never leave the limits. A mimic joint is
/// coupled to its leader whatever it is told (a linkage). No allocation in step().
template <class R>
class KinematicSimulator {
public:
  /// A simulator of `model` stepping by `step` seconds, starting at `initial`.
  KinematicSimulator(const RobotModel<R>& model, double step, const RobotState<R>& initial)
      : model_(&model), step_(step), state_(initial) {
    if (!(step > 0)) throw ModelError("kinematic simulator: the step must be positive");
    couple_mimics();
  }
  /// A simulator starting at rest with every joint at zero.
  KinematicSimulator(const RobotModel<R>& model, double step) : KinematicSimulator(model, step, RobotState<R>(model)) {}

  /// A command that holds the current position and base.
  RobotCommand<R> hold() const { return {state_.position, model_->constant(0), model_->constant(0), {}}; }

  /// Advances one step toward `command`.
  void step(const RobotCommand<R>& command) {
    using scalar = robot_scalar<R>;
    const auto& m = *model_;
    if (command.position.size() != m.dof())
      throw ModelError("kinematic simulator: the command has " + std::to_string(command.position.size()) +
                       " set-points for " + std::to_string(m.dof()) + " joints; start from hold()");
    const bool feed_forward_given = command.velocity.size() == m.dof();
    const scalar dt = static_cast<scalar>(step_);
    for (int i = 0; i < m.dof(); ++i) {
      const scalar target = std::clamp(command.position(i), m.lower(i), m.upper(i));
      const scalar v_max = m.max_velocity(i);
      const scalar a_max = m.max_acceleration(i);
      const scalar v_old = state_.velocity(i);
      // A moving set-point comes with its velocity: follow that, and correct what is left of the
      // error as fast as the joint could still stop on it (no overshoot of a held set-point).
      const scalar feed_forward = feed_forward_given ? std::clamp(command.velocity(i), -v_max, v_max) : scalar(0);
      const scalar error = target - (state_.position(i) + feed_forward * dt);
      const scalar stopping = std::sqrt(scalar(2) * a_max * std::abs(error));
      const scalar correction = std::copysign(std::min(stopping, std::abs(error) / dt), error);
      scalar v_new = std::clamp(feed_forward + correction, v_old - a_max * dt, v_old + a_max * dt);
      v_new = std::clamp(v_new, -v_max, v_max);
      scalar q_new = state_.position(i) + v_new * dt;
      // Landing on a held target this step: stop there instead of jittering around it.
      const scalar to_go = target - state_.position(i);
      if (feed_forward == 0 && ((to_go >= 0 && q_new >= target) || (to_go <= 0 && q_new <= target)) &&
          std::abs(v_old) <= a_max * dt)
        q_new = target;
      q_new = std::clamp(q_new, m.lower(i), m.upper(i));
      v_new = (q_new - state_.position(i)) / dt;
      state_.acceleration(i) = (v_new - v_old) / dt;
      state_.velocity(i) = v_new;
      state_.position(i) = q_new;
    }
    couple_mimics();
    step_base(command.base_velocity);
    time_ += step_;
  }

  /// The current state.
  const RobotState<R>& state() const noexcept { return state_; }
  /// Replaces the state (for tests and resets); positions are clamped into the limits.
  void set_state(const RobotState<R>& state) {
    state_ = state;
    state_.position = state_.position.cwiseMax(model_->lower).cwiseMin(model_->upper);
    couple_mimics();
  }
  /// Simulated time, s.
  double time() const noexcept { return time_; }
  /// The step, s.
  double step_size() const noexcept { return step_; }
  /// The robot.
  const RobotModel<R>& model() const noexcept { return *model_; }

private:
  // Mimic joints are coupled to their leaders mechanically, as by a linkage: whatever they were
  // told, they stand at their rule's position (within their limits) and move at its rate.
  void couple_mimics() noexcept {
    const auto& m = *model_;
    m.follow_mimics(state_.position);
    for (const auto& mimic : m.mimics) {
      const auto rate = static_cast<robot_scalar<R>>(mimic.multiplier);
      state_.velocity(mimic.follower) = rate * state_.velocity(mimic.leader);
      state_.acceleration(mimic.follower) = rate * state_.acceleration(mimic.leader);
    }
  }

  void step_base(const BaseVelocity& command) {
    integrate_base(model_->base, command, step_, state_.base, state_.base_velocity);
  }

  const RobotModel<R>* model_;
  double step_;
  RobotState<R> state_;
  double time_ = 0;
};

}  // namespace taskmatrix
