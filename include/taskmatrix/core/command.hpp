#pragma once
/// \file command.hpp
/// RobotCommand<R>: the command a task writes and the robot (simulated or real) is sent, a core
/// type so that tasks, simulators and the execution manager share it without depending on each
/// other.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>

namespace taskmatrix {

/// What the robot is told each control period (by the execution manager, from what its tasks
/// wrote), and what a simulator or a real robot's interface takes each step: a set-point for
/// every joint, optional velocity and acceleration feed-forward (used by the dynamic simulator's
/// controller; the kinematic one moves to the set-point as its limits allow), and a base velocity.
/// Build one with the simulator's hold(). Feed-forward vectors left empty (or, for a fixed-dof
/// robot, left at their zero default) mean "no feed-forward".
template <class R>
struct RobotCommand {
  JointVector<R> position = none();      ///< joint set-points (a joint nobody commands keeps its last one)
  JointVector<R> velocity = none();      ///< velocity feed-forward (zero or empty: none)
  JointVector<R> acceleration = none();  ///< acceleration feed-forward (zero or empty: none)
  BaseVelocity base_velocity;            ///< base velocity in the base frame

  /// Zero for a fixed-size robot (no uninitialised values), empty for a run-time one.
  static JointVector<R> none() {
    if constexpr (has_fixed_dof<R>)
      return JointVector<R>::Zero();
    else
      return JointVector<R>();
  }
};

}  // namespace taskmatrix
