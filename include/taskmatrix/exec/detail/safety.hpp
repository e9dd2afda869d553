#pragma once
/// \file safety.hpp
/// The execution manager's safety checks on commands, all allocation-free and noexcept for the
/// tick: what a run wrote this tick (finite, within the joint limits give or take a tolerance,
/// within the velocity, acceleration and base limits, only on its granted chains, within its
/// step's time budget), the filter every command leaves the manager through, and the safe hold a
/// run that did not complete leaves its joints in.

#include <taskmatrix/core/chain_set.hpp>
#include <taskmatrix/core/command.hpp>
#include <taskmatrix/core/fixed_string.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/task/task.hpp>

#include <algorithm>
#include <cmath>
#include <exception>

namespace taskmatrix::detail::manager {

// True (and why) when a run's step took `took` s, over its `budget`.
inline bool over_budget(double took, double budget, FixedString<192>& why) noexcept {
  if (!(took > budget)) return false;
  why.format("its step took %.0f us, over its budget of %.0f us", took * 1e6, budget * 1e6);
  return true;
}

// True (and why) when the run `guard` watched commanded a joint or the base outside its granted
// chains.
template <class R>
bool outside_grant(const RobotModel<R>& m, const GuardedCommand<R>& guard, FixedString<192>& why) noexcept {
  if (guard.violations() <= 0) return false;
  const int joint = guard.first_violation();
  why.format("commanded %s%s%s outside its granted chains", joint == -2 ? "the base" : "joint '",
             joint == -2 ? "" : m.joint_names[static_cast<std::size_t>(joint)].c_str(), joint == -2 ? "" : "'");
  return true;
}

// True (and why) when what a run holding `granted` wrote this tick is not finite, or strays past
// a position limit by more than `tolerance`, or asks for more than a velocity or acceleration limit.
template <class R>
bool unsafe_command(const RobotModel<R>& m, ChainSet granted, const RobotCommand<R>& command, double tolerance,
                    FixedString<192>& why) noexcept {
  const bool has_velocity = command.velocity.size() == m.dof(),
             has_acceleration = command.acceleration.size() == m.dof();
  bool bad = false;
  granted.for_each([&](ChainId c) {
    if (bad) return;
    const auto& chain = m.chains[c];
    for (int j : chain.joints) {
      const double q = static_cast<double>(command.position(j));
      const double v = has_velocity ? static_cast<double>(command.velocity(j)) : 0.0;
      const double a = has_acceleration ? static_cast<double>(command.acceleration(j)) : 0.0;
      const char* joint = m.joint_names[static_cast<std::size_t>(j)].c_str();
      if (!std::isfinite(q) || !std::isfinite(v) || !std::isfinite(a)) {
        why.format("commanded joint '%s' a value that is not a number", joint);
      } else if (q < static_cast<double>(m.lower(j)) - tolerance || q > static_cast<double>(m.upper(j)) + tolerance) {
        why.format("commanded joint '%s' to %.4f, outside its limits [%.4f, %.4f]", joint, q,
                   static_cast<double>(m.lower(j)), static_cast<double>(m.upper(j)));
      } else if (std::abs(v) > 1.01 * static_cast<double>(m.max_velocity(j)) + 1e-9) {
        why.format("commanded joint '%s' a velocity of %.4f, over its limit %.4f", joint, v,
                   static_cast<double>(m.max_velocity(j)));
      } else if (std::abs(a) > 1.01 * static_cast<double>(m.max_acceleration(j)) + 1e-9) {
        why.format("commanded joint '%s' an acceleration of %.4f, over its limit %.4f", joint, a,
                   static_cast<double>(m.max_acceleration(j)));
      } else {
        continue;
      }
      bad = true;
      return;
    }
    if (chain.base) {
      const BaseVelocity& b = command.base_velocity;
      if (!std::isfinite(b.forward) || !std::isfinite(b.left) || !std::isfinite(b.turn)) {
        why.assign("commanded the base a velocity that is not a number");
        bad = true;
      } else if (std::hypot(b.forward, b.left) > 1.01 * m.base.max_linear_velocity + 1e-9 ||
                 std::abs(b.turn) > 1.01 * m.base.max_angular_velocity + 1e-9) {
        why.format("commanded the base (%.3f, %.3f) m/s and %.3f rad/s, over its limits %.3f m/s and %.3f rad/s",
                   b.forward, b.left, b.turn, m.base.max_linear_velocity, m.base.max_angular_velocity);
        bad = true;
      }
    }
  });
  return bad;
}

// Runs `call` (a task's start, step or service, returning its StepResult); whatever it throws
// becomes a failed result saying "<what> threw: ..." instead of leaving the manager.
// Allocation-free: the reason is the result's FixedString.
template <class F>
StepResult contained(const char* what, F&& call) noexcept {
  try {
    return call();
  } catch (const std::exception& error) {
    StepResult result = StepResult::failed("");
    result.reason.format("%s threw: %s", what, error.what());
    return result;
  } catch (...) {
    StepResult result = StepResult::failed("");
    result.reason.format("%s threw something that is not a std::exception", what);
    return result;
  }
}

// How much faster than its velocity limit a set-point may move in one period before the filter
// holds it back: room for a trajectory at the limit and for rounding, not for a jump.
inline constexpr double step_margin = 1.05;

// The fastest a joint may move this period (per second, over `period`) and still stop within
// `room`, braking by amax * period a period after it. Exact for the discrete motion the filter
// sends: this period's move s then s - u, s - 2u, ... (u = amax * period) while positive cover
// period * ((n + 1) s - u n (n + 1) / 2), n = floor(s / u), a convex piecewise-linear curve in s;
// the answer lies on one of its pieces, and the next piece's guess is always on the right side.
inline double stoppable_speed(double room, double amax, double period) noexcept {
  if (!(room > 0)) return 0;
  const double u = amax * period;
  double n = std::floor(std::sqrt(2 * amax * room) / u);  // the answer's piece, or one beside it
  double s = 0;
  for (int tries = 0; tries < 64; ++tries) {
    n = std::max(n, 0.0);
    s = room / (period * (n + 1)) + u * n / 2;
    if (s < n * u)
      n -= 1;
    else if (s >= (n + 1) * u)
      n += 1;
    else
      break;
  }
  return std::min(s, (n + 1) * u);
}

// A joint's move `v` (per second, over one `period`), held to what lets it still stop within
// `room` of here, at the limit it moves towards, braking at `amax` (stoppable_speed). A trajectory
// sampled every period and braking at no more than `amax` to rest on the limit keeps that bound,
// and passes unchanged. When the joint is already too fast for it, it brakes as hard as the
// acceleration bound allows (`dv` from `v0`, last period's move), and the position clamp takes the
// rest.
inline double short_of_limit(double v, double v0, double dv, double amax, double period, double room) noexcept {
  const double speed = std::abs(v);
  // Most periods: far from the limit. The braking curve lies within amax * period^2 / 8 above
  // speed^2 / 2a + speed * period / 2 (it meets it at every multiple of dv), and that sum is
  // ((speed + amax * period / 2)^2) / 2a: no division, no root (an infinite room passes here).
  const double ahead = speed + 0.5 * amax * period;
  if (ahead * ahead <= 2 * amax * room) return v;
  const double within = stoppable_speed(room, amax, period);
  if (speed <= within * (1 + 1e-12)) return v;
  const double slowest = std::max(0.0, std::copysign(1.0, v) * v0 - dv);  // braking as hard as allowed
  return std::copysign(std::max(within, slowest), v);
}

// The last word on every command leaving the manager, per joint:
// - a set-point that is not a number takes its `safe` value (last period's filtered set-point);
// - it moves from `safe` by at most what the joint's velocity limit allows in one `period` (a
//   jump within the limits is slewed, not sent to a position controller);
// - its velocity (its move over the period) differs from last period's `velocity` by at most
//   what the acceleration limit allows in one period. A set-point that can be followed within
//   both bounds, and whose own motion (from `previous`, last period's set-point as written) can
//   be kept up with after, passes unchanged. One that cannot (a jump, a stop dead when a run that
//   ended holds its joints, a trajectory that starts away from the joint) is approached at those
//   limits, no faster than it can be caught without overshoot, moving with the set-point's own
//   motion: a stop dead brakes at the acceleration limit, a jump ramps, slews and ramps down;
// - towards a joint limit, it moves no faster than the joint can still stop at the limit at the
//   acceleration limit, so a set-point driven into a limit brakes ahead of it instead of stopping
//   dead there (short_of_limit);
// - the joint limits come last and always hold;
// - a mimic joint is then set from its filtered leader (multiplier * leader + offset, within its
//   own limits), its feed-forward from the leader's;
// feed-forward inside the velocity and acceleration limits; the base inside its velocity limits,
// its velocity changed from last period's `base` by at most its acceleration limits allow. The
// joint bounds are the limits times step_margin. `previous` is then the command as written this
// period, and `base` the base velocity sent.
template <class R>
void filter_command(const RobotModel<R>& m, const JointVector<R>& safe, const JointVector<R>& velocity,
                    JointVector<R>& previous, BaseVelocity& base, double period, RobotCommand<R>& command) noexcept {
  const double per_period = period > 0 ? 1.0 / period : 0.0;
  for (int j = 0; j < m.dof(); ++j) {
    auto& q = command.position(j);
    if (!std::isfinite(static_cast<double>(q))) q = safe(j);
    const double written = static_cast<double>(q);
    const double from = static_cast<double>(safe(j));
    const double vmax = step_margin * static_cast<double>(m.max_velocity(j));
    const double amax = step_margin * static_cast<double>(m.max_acceleration(j));
    const double v0 = static_cast<double>(velocity(j));
    const bool still = written == from && v0 == 0;  // held at rest (most joints, most periods): nothing to bound
    if (!still && std::isfinite(vmax) && vmax > 0 && period > 0) {
      const double error = written - from;
      double v = error * per_period;  // what following the set-point exactly takes
      if (std::isfinite(amax) && amax > 0 && std::isfinite(v0)) {
        const double dv = amax * period;
        const double own = static_cast<double>(previous(j));
        // The set-point's own motion, as far as the robot could follow it; none when it is the
        // filter's own last output (nobody wrote the joint, or a run that ended holds it there).
        auto motion = [&] {
          return std::isfinite(own) && written != from ? std::clamp((written - own) * per_period, -vmax, vmax) : 0.0;
        };
        if (!(std::abs(v) <= vmax && std::abs(v - v0) <= dv && std::abs(v - motion()) <= dv)) {
          // Catch it up: relative to its motion, as fast as the limits allow and no faster than
          // that relative motion can be braked to nothing by the time it is caught (braking by
          // dv a period from a relative speed w covers w^2 / 2a + w * period / 2).
          const double gap = std::abs(error);
          const double brake = amax * (std::sqrt(period * period / 4 + 2 * gap / amax) - period / 2);
          v = motion() + std::copysign(std::min(brake, gap * per_period), error);
          v = std::clamp(std::clamp(v, v0 - dv, v0 + dv), -vmax, vmax);
        }
        v = short_of_limit(v, v0, dv, amax, period,
                           v > 0 ? static_cast<double>(m.upper(j)) - from : from - static_cast<double>(m.lower(j)));
      } else {
        v = std::clamp(v, -vmax, vmax);
      }
      if (v != error * per_period) q = static_cast<robot_scalar<R>>(from + v * period);
    }
    previous(j) = static_cast<robot_scalar<R>>(written);
    q = std::clamp(q, m.lower(j), m.upper(j));
    if (command.velocity.size() == m.dof()) {
      auto& v = command.velocity(j);
      v = std::isfinite(static_cast<double>(v)) ? std::clamp(v, -m.max_velocity(j), m.max_velocity(j))
                                                : robot_scalar<R>(0);
    }
    if (command.acceleration.size() == m.dof()) {
      auto& a = command.acceleration(j);
      a = std::isfinite(static_cast<double>(a)) ? std::clamp(a, -m.max_acceleration(j), m.max_acceleration(j))
                                                : robot_scalar<R>(0);
    }
  }
  // Mimic joints are set from their leaders as filtered: whatever was written there, the robot is
  // told the coupled value (within the follower's own limits), and the leader's feed-forward.
  m.follow_mimics(command.position);
  for (const auto& mimic : m.mimics) {
    previous(mimic.follower) = command.position(mimic.follower);
    if (command.velocity.size() == m.dof())
      command.velocity(mimic.follower) =
          static_cast<robot_scalar<R>>(mimic.multiplier * static_cast<double>(command.velocity(mimic.leader)));
    if (command.acceleration.size() == m.dof())
      command.acceleration(mimic.follower) =
          static_cast<robot_scalar<R>>(mimic.multiplier * static_cast<double>(command.acceleration(mimic.leader)));
  }
  BaseVelocity& b = command.base_velocity;
  if (!std::isfinite(b.forward) || !std::isfinite(b.left) || !std::isfinite(b.turn)) b = BaseVelocity{};
  const double speed = std::hypot(b.forward, b.left);
  if (speed > m.base.max_linear_velocity) {
    b.forward *= m.base.max_linear_velocity / speed;
    b.left *= m.base.max_linear_velocity / speed;
  }
  b.turn = std::clamp(b.turn, -m.base.max_angular_velocity, m.base.max_angular_velocity);
  // Within the velocity limits both ends, so every velocity between is too.
  if (const double most = m.base.max_linear_acceleration * period; period > 0 && std::isfinite(most)) {
    const double forward = b.forward - base.forward, left = b.left - base.left;
    const double change = std::hypot(forward, left);
    if (change > most) {
      b.forward = base.forward + forward * (most / change);
      b.left = base.left + left * (most / change);
    }
  }
  if (const double most = m.base.max_angular_acceleration * period; period > 0 && std::isfinite(most))
    b.turn = std::clamp(b.turn, base.turn - most, base.turn + most);
  base = b;
}

// Leaves the joints of the `granted` chains at their `safe` set-points (what the robot was told in
// the last tick that passed the safety filter) with no feed-forward, and the base still; joints
// that were moving, filter_command then brakes to rest at the acceleration limit.
template <class R>
void hold_safe(const RobotModel<R>& m, ChainSet granted, const JointVector<R>& safe,
               RobotCommand<R>& command) noexcept {
  granted.for_each([&](ChainId c) {
    const auto& chain = m.chains[c];
    for (int joint : chain.joints) {
      command.position(joint) = safe(joint);
      if (command.velocity.size() == m.dof()) command.velocity(joint) = 0;
      if (command.acceleration.size() == m.dof()) command.acceleration(joint) = 0;
    }
    if (chain.base) command.base_velocity = BaseVelocity{};
  });
}

}  // namespace taskmatrix::detail::manager
