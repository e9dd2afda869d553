#pragma once
/// \file robot_interface.hpp
/// The robot interface: what a ControlLoop runs the execution manager against, a real robot's
/// driver or a simulator. A type `I` is a robot interface of robot `R` when it has
///
/// - `double period() const`: its control period, s;
/// - `bool read(RobotState<R>& state, double& stamp)`: the latest measured state, and when it was
///   measured (s on std::chrono::steady_clock, as steady_seconds() gives it); false when there is
///   none (the driver lost the robot);
/// - `bool write(const RobotCommand<R>& command)`: hands the command to the robot for this period;
///   false when it could not.
///
/// Both are called from the loop's thread, once a period each, and must not allocate or block
/// for long: a driver reads a buffer its own thread fills, and writes into one it sends. Both
/// simulators are robot interfaces through SimulatedRobot, which steps the simulator on write();
/// examples/hardware_loopback/ talks to a simulator in another process as a driver would.

#include <taskmatrix/core/command.hpp>
#include <taskmatrix/core/state.hpp>

#include <chrono>
#include <type_traits>
#include <utility>

namespace taskmatrix {

/// Now on std::chrono::steady_clock, s: the clock robot interfaces stamp states with.
inline double steady_seconds() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// True when `I` is a robot interface of robot `R` (see the file's comment).
template <class I, class R, class = void>
struct is_robot_interface : std::false_type {};
template <class I, class R>
struct is_robot_interface<
    I, R,
    std::void_t<decltype(double(std::declval<const I&>().period())),
                decltype(bool(std::declval<I&>().read(std::declval<RobotState<R>&>(), std::declval<double&>()))),
                decltype(bool(std::declval<I&>().write(std::declval<const RobotCommand<R>&>())))>> : std::true_type {};

/// A simulator (KinematicSimulator, DynamicSimulator) as a robot interface: read() gives its
/// state, stamped when it was computed; write() steps it by one period with the command. The
/// simulator is then paced by the loop's clock, as a robot is.
template <class Simulator>
class SimulatedRobot {
public:
  /// `simulator` as a robot interface (it must outlive this).
  explicit SimulatedRobot(Simulator& simulator) : sim_(&simulator) {}
  /// The simulator's step, s.
  double period() const noexcept { return sim_->step_size(); }
  /// The simulated state, stamped when the last write() computed it (before the first, now: the
  /// simulator does not advance between writes). Allocation-free.
  template <class State>
  bool read(State& state, double& stamp) {
    state = sim_->state();
    stamp = written_ ? stamp_ : steady_seconds();
    return true;
  }
  /// Steps the simulator with `command`.
  template <class Command>
  bool write(const Command& command) {
    sim_->step(command);
    stamp_ = steady_seconds();
    written_ = true;
    return true;
  }
  /// The simulator.
  Simulator& simulator() noexcept { return *sim_; }

private:
  Simulator* sim_;
  double stamp_ = 0;
  bool written_ = false;
};

}  // namespace taskmatrix
