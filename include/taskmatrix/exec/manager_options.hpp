#pragma once
/// \file manager_options.hpp
/// What is said to the execution manager and what it answers: how a request is handled when it
/// cannot run at once (RequestOptions), the answer to a request (Admission), and the sizes and
/// limits fixed when the manager is made (ManagerOptions).

#include <taskmatrix/core/chain_set.hpp>
#include <taskmatrix/exec/execution_log.hpp>

#include <cstddef>
#include <optional>
#include <string>

namespace taskmatrix {

/// How a request is to be handled when it cannot run at once.
struct RequestOptions {
  bool queue = false;    ///< wait until it can run, instead of being refused
  double timeout = 1e9;  ///< s a queued request may wait before it is given up (timed-out)
  /// Its priority; higher wins. Empty: the task's own (Task::priority, a matrix entry's
  /// `priority`). It orders the queue, and with `preempt` lets it take chains from lower ones.
  std::optional<int> priority{};
  /// When the chains it needs are held by runs of lower priority (never equal), preempt exactly
  /// those holders and run at once; a macro task holder loses only the chains taken, and its
  /// states there end preempted (the machine hears task-failed and may recover).
  bool preempt = false;
};

/// The answer to a request.
struct Admission {
  TaskId id = 0;                            ///< the run's id (also for queued and refused requests)
  TaskStatus status = TaskStatus::refused;  ///< running (admitted), queued or refused
  std::string reason;                       ///< why it was refused or is waiting
  ChainSet granted;                         ///< the chains it holds, when admitted
  /// True when admitted.
  explicit operator bool() const noexcept { return status == TaskStatus::running; }
};

/// Sizes fixed when the manager is made.
struct ManagerOptions {
  std::size_t capacity = 256;        ///< most runs alive at once (macro tasks and their states count)
  std::size_t log_capacity = 16384;  ///< log entries kept
  /// The control period, s (given to tasks as TaskContext::step). 0: taken from the simulator or
  /// robot interface the manager is made with; a manager made from a bare RobotState needs it
  /// set. Ticks that keep arriving at another period end every run (ExecutionManager::tick).
  double period = 0;
  double step_budget = 0;  ///< s one task's step() may take before it is ended as failed (0: no limit)
  /// how far (rad or m) a set-point may stray past a joint limit and be clamped, not refused
  double limit_tolerance = 1e-3;
  /// Outcomes of ended runs and refused requests kept for status(), reason() and outputs(); the
  /// oldest are forgotten beyond it (they then answer unknown).
  std::size_t history_capacity = 4096;
  /// Worker threads that do the long work runs ask for (planning, IK searches: TaskRun::service)
  /// off the control thread. 0: service() does it itself, and the control loop waits while it
  /// plans: right in simulation, where time stops meanwhile (and runs are reproducible); on a
  /// robot, give at least 1.
  std::size_t planning_threads = 0;
  /// s a queued request waits to rise one priority level in the queue's order (0: it never
  /// rises), so a low-priority request is admitted in the end however many higher ones arrive.
  /// Aging orders the queue only: preempting takes the priority the request was given.
  double aging = 1.0;
  /// s request() called from another thread than the control thread waits for service() to
  /// answer it; past that it answers `queued` and the request is still taken.
  double answer_wait = 1.0;
};

}  // namespace taskmatrix
