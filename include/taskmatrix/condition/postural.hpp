#pragma once
/// \file postural.hpp
/// The postural condition (paper V-B): named chains at a posture, at rest.

#include <taskmatrix/condition/condition.hpp>
#include <taskmatrix/core/posture.hpp>

#include <cmath>
#include <cstdio>

namespace taskmatrix {

/// How close "at a posture" is.
struct PostureTolerance {
  double position = 0.01;      ///< rad or m from the target
  double velocity = 0.01;      ///< |velocity| that counts as still
  double acceleration = 0.05;  ///< |acceleration| that counts as still
};

namespace detail {
template <class R>
struct PosturalCondition final : ConditionBase<R> {
  PosturalCondition(std::string n, Posture<R> p, PostureTolerance t)
      : ConditionBase<R>(std::move(n)), posture(std::move(p)), tolerance(t) {}

  bool evaluate(const ConditionContext<R>& context, std::string* why) const override {
    const auto& state = context.robot;
    for (int joint : posture.joints) {
      const double q = static_cast<double>(state.position(joint));
      const double target = static_cast<double>(posture.position(joint));
      const double v = static_cast<double>(state.velocity(joint));
      const double a = static_cast<double>(state.acceleration(joint));
      const char* what = nullptr;
      double value = 0, limit = 0;
      if (std::abs(q - target) > tolerance.position) {
        what = "position";
        value = q - target;
        limit = tolerance.position;
      } else if (std::abs(v) > tolerance.velocity) {
        what = "velocity";
        value = v;
        limit = tolerance.velocity;
      } else if (std::abs(a) > tolerance.acceleration) {
        what = "acceleration";
        value = a;
        limit = tolerance.acceleration;
      }
      if (!what) continue;
      if (why) {
        char buffer[320];
        if (what[0] == 'p')
          std::snprintf(buffer, sizeof buffer,
                        "joint '%s' is at %.4f, posture '%s' wants %.4f (off by %.4f, tolerance %.4f)",
                        context.model.joint_names[static_cast<std::size_t>(joint)].c_str(), q, posture.name.c_str(),
                        target, std::abs(value), limit);
        else
          std::snprintf(buffer, sizeof buffer,
                        "joint '%s' is at posture '%s' but not at rest: %s %.4f (tolerance %.4f)",
                        context.model.joint_names[static_cast<std::size_t>(joint)].c_str(), posture.name.c_str(), what,
                        value, limit);
        *why = "'" + this->name + "': " + buffer;
      }
      return false;
    }
    return true;
  }

  Posture<R> posture;
  PostureTolerance tolerance;
};
}  // namespace detail

/// True when every joint of `posture` is within `tolerance.position` of its target with velocity
/// and acceleration within their tolerances. Explains the first joint that is off.
template <class R>
Condition<R> postural_condition(std::string name, Posture<R> posture, PostureTolerance tolerance = {}) {
  return Condition<R>(
      std::make_shared<const detail::PosturalCondition<R>>(std::move(name), std::move(posture), tolerance));
}

}  // namespace taskmatrix
