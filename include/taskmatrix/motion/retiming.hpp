#pragma once
/// \file retiming.hpp
/// Trajectory rescaling (paper III-D): slow a motion down uniformly until no joint exceeds its
/// velocity, acceleration or effort limit. Efforts come from an inverse-dynamics function, which
/// the Simbody adapter provides (simbody::InverseDynamics); this layer stays Simbody-free.

#include <taskmatrix/motion/trajectory_set.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

namespace taskmatrix {

/// Inverse dynamics: joint efforts `tau` that produce accelerations `qdd` at `q`, `qd` (gravity
/// included). The planar base is held still.
template <class R>
using InverseDynamicsFunction = std::function<void(const JointVector<R>& q, const JointVector<R>& qd,
                                                   const JointVector<R>& qdd, JointVector<R>& tau)>;

/// What retiming did.
template <class R>
struct RetimingResult {
  TrajectorySet<R> motion;  ///< the retimed motion
  double factor = 1;        ///< how many times slower than the original (>= 1)
  std::string limiting;     ///< which limit set the factor ("velocity of r_elbow"), empty when none did
};

/// Options for retime_to_limits.
struct RetimingOptions {
  int samples_per_segment = 200;  ///< samples per segment, knots included (the check is sampled)
  double margin = 1e-3;           ///< relative safety margin on the factor, for peaks between samples
  bool allow_speed_up = false;    ///< false: never faster than authored, only slower
};

/// Uniformly time-scales `motion` so that, with joints outside it held at `context` (a full joint
/// vector), velocity, acceleration and (when `inverse_dynamics` is given) effort limits all hold.
/// Under a time scale s, velocity scales by 1/s, acceleration and velocity-product terms by 1/s^2,
/// gravity not at all, so the factor is solved exactly per sample. Throws ModelError when gravity
/// alone exceeds a joint's effort limit somewhere on the path (no slowing down can help).
template <class R>
RetimingResult<R> retime_to_limits(const RobotModel<R>& model, const TrajectorySet<R>& motion,
                                   const JointVector<R>& context,
                                   const InverseDynamicsFunction<R>& inverse_dynamics = nullptr,
                                   const RetimingOptions& options = {}) {
  using Vector = JointVector<R>;
  Vector q = context, qd = model.constant(0), qdd = model.constant(0), zero = model.constant(0);
  Vector tau = zero, gravity = zero;
  double s2_needed = options.allow_speed_up ? 0.0 : 1.0;  // square of the factor
  const char* limiting_kind = nullptr;
  int limiting_joint = -1;
  auto need = [&](double s2, const char* kind, int joint) {
    if (s2 > s2_needed) {
      s2_needed = s2;
      limiting_kind = kind;
      limiting_joint = joint;
    }
  };
  // Every segment of every trajectory, sampled end to end: a cubic's acceleration peaks at its
  // knots, so they must be among the samples.
  std::vector<double> sample_times;
  for (const auto& trajectory : motion.trajectories()) {
    const auto& knots = trajectory.times();
    for (std::size_t i = 0; i + 1 < knots.size(); ++i)
      for (int k = 0; k <= options.samples_per_segment; ++k)
        sample_times.push_back(knots[i] + (knots[i + 1] - knots[i]) * k / options.samples_per_segment);
  }
  for (const double t : sample_times) {
    motion.evaluate(t, q, qd, qdd);
    for (const auto& trajectory : motion.trajectories()) {
      for (int j : trajectory.joints()) {
        const double v = std::abs(static_cast<double>(qd(j))) / static_cast<double>(model.max_velocity(j));
        const double a = std::abs(static_cast<double>(qdd(j))) / static_cast<double>(model.max_acceleration(j));
        need(v * v, "velocity", j);
        need(a, "acceleration", j);
        if (q(j) < model.lower(j) - 1e-9 || q(j) > model.upper(j) + 1e-9)
          throw ModelError(
              "motion '" + motion.name() + "' takes joint '" + model.joint_names[static_cast<std::size_t>(j)] +
              "' outside its position limits at t = " + std::to_string(t) + " s; retiming cannot fix a path");
      }
    }
    if (!inverse_dynamics) continue;
    inverse_dynamics(q, zero, zero, gravity);
    inverse_dynamics(q, qd, qdd, tau);
    for (const auto& trajectory : motion.trajectories()) {
      for (int j : trajectory.joints()) {
        const double limit = static_cast<double>(model.max_effort(j));
        const double g = static_cast<double>(gravity(j));
        const double d = static_cast<double>(tau(j)) - g;  // the part that scales with 1/s^2
        if (std::abs(g) > limit)
          throw ModelError("motion '" + motion.name() + "': holding joint '" +
                           model.joint_names[static_cast<std::size_t>(j)] +
                           "' against gravity at t = " + std::to_string(t) + " s needs " + std::to_string(g) +
                           " (limit " + std::to_string(limit) + "); no retiming can make it feasible");
        if (d > 0)
          need(d / (limit - g), "effort", j);
        else if (d < 0)
          need(-d / (limit + g), "effort", j);
      }
    }
  }
  const double factor = std::sqrt(s2_needed) * (limiting_kind ? 1 + options.margin : 1.0);
  if (!std::isfinite(factor) || !(factor > 0)) throw ModelError("motion '" + motion.name() + "' cannot be retimed");
  std::string limiting;
  if (limiting_kind)
    limiting = std::string(limiting_kind) + " of " + model.joint_names[static_cast<std::size_t>(limiting_joint)];
  return RetimingResult<R>{motion.time_scaled(factor), factor, limiting};
}

}  // namespace taskmatrix
