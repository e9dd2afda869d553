#pragma once
/// \file period.hpp
/// The execution manager's control period: where it comes from (a simulator or robot interface,
/// or ManagerOptions::period, never a default) and the check that ticks arrive at it
/// (PeriodWatch). Allocation-free after construction.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/fixed_string.hpp>
#include <taskmatrix/core/robot_traits.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/exec/manager_options.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <utility>

namespace taskmatrix::detail::manager {

template <class S>
using state_member = decltype(std::declval<const S&>().state());
template <class S>
using step_size_member = decltype(double(std::declval<const S&>().step_size()));
template <class S>
using period_member = decltype(double(std::declval<const S&>().period()));

/// Whether `S` is something a manager can run against: `state()` gives a RobotState<R> and
/// `period()` (a robot interface) or `step_size()` (a simulator) its control period, s; period(s)
/// reads it, preferring period() when a type has both.
template <class S, class R, class = void>
struct is_period_source : std::false_type {};
template <class S, class R>
struct is_period_source<S, R, std::enable_if_t<std::is_convertible_v<state_member<S>, const RobotState<R>&>>>
    : std::bool_constant<is_detected<S, period_member>::value || is_detected<S, step_size_member>::value> {
  static double period(const S& source) {
    if constexpr (is_detected<S, period_member>::value)
      return source.period();
    else
      return source.step_size();
  }
};

/// `options` when its period is set (positive, finite); throws ModelError saying what to do otherwise.
inline ManagerOptions with_checked_period(ManagerOptions options) {
  if (!(options.period > 0) || !std::isfinite(options.period))
    throw ModelError(
        "ExecutionManager: no control period (ManagerOptions::period is " + std::to_string(options.period) +
        "): make the manager from the simulator or robot interface it runs against, "
        "ExecutionManager(model, sim, world), or set ManagerOptions::period to the period tick() is called at");
  return options;
}

/// `options` with the period of the source it runs against; a different nonzero period in
/// `options` is refused (ModelError, both figures), not silently replaced.
inline ManagerOptions with_source_period(ManagerOptions options, double source_period) {
  if (options.period != 0 && std::abs(options.period - source_period) > 1e-9 * std::max(1.0, source_period))
    throw ModelError("ExecutionManager: ManagerOptions::period is " + std::to_string(options.period) +
                     " s but the simulator or robot interface runs at " + std::to_string(source_period) +
                     " s: leave ManagerOptions::period at 0 to take the interface's, or make the two agree");
  options.period = source_period;
  return options;
}

/// Watches the times tick() is called at: ten ticks in a row more than half a period early or
/// late (repeated times aside) mean the manager's period is not the loop's. observe() returns
/// true once, when that is first seen, and `fault` then says both periods.
struct PeriodWatch {
  /// Takes the tick at `time`; true when the mismatch is first found.
  bool observe(double time, double period) noexcept {
    bool found = false;
    if (seen && time > last) {
      const double dt = time - last;
      misses = (dt > 1.5 * period || dt < 0.5 * period) ? misses + 1 : 0;
      if (misses >= 10 && fault.empty()) {
        fault.format(
            "ticks arrive every %.6g s but the manager's period is %.6g s: make it from the simulator or robot "
            "interface (ExecutionManager(model, sim, world)) or set ManagerOptions::period to the loop's period",
            dt, period);
        found = true;
      }
    }
    if (!seen || time > last) last = time;
    seen = true;
    return found;
  }

  double last = 0;         ///< the latest tick time seen
  bool seen = false;       ///< whether a tick was seen
  int misses = 0;          ///< ticks in a row off the period
  FixedString<256> fault;  ///< set once: why every run was ended
};

}  // namespace taskmatrix::detail::manager
