#pragma once
/// \file run_task.hpp
/// Runs one task to its end on a simulator: the admission checks (parameters, chains all or
/// nothing, preconditions), the control loop (guarded commands, inconditions, messages) and a
/// report. The execution manager does this for many tasks at once; this is the one-task form, for
/// tests, tools and trying a task out.

#include <taskmatrix/task/task.hpp>

#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace taskmatrix {

/// What happened to a run.
struct RunReport {
  bool admitted = false;              ///< it passed admission and started
  RunState state = RunState::failed;  ///< how it ended
  std::string reason;                 ///< why it was refused or failed
  ChainSet granted;                   ///< the chains it held
  double started = 0, ended = 0;      ///< simulated times, s
  std::vector<Message> messages;      ///< everything it sent, in order
  /// True when it ran to completion.
  bool completed() const noexcept { return admitted && state == RunState::completed; }
  /// True when it sent a message of `kind`.
  bool sent(MessageKind kind) const {
    for (const auto& m : messages)
      if (m.kind == kind) return true;
    return false;
  }
};

/// Runs `task` with `given` parameters on `simulator` in `world` until it ends or `time_limit`
/// seconds pass, with `in_use` chains held by others. `observe` (optional) sees the state after
/// every step.
template <class R, class Simulator>
RunReport run_task(const Task<R>& task, Simulator& simulator, WorldState& world, const Parameters& given,
                   double time_limit, ChainSet in_use = {},
                   const std::common_type_t<std::function<void(const RobotState<R>&)>>& observe = nullptr) {
  RunReport report;
  const auto& model = simulator.model();
  Parameters bound;
  ChainRequest request;
  try {
    bound = task.schema().bind(task.name(), given);
    request = task.chain_request(model);
  } catch (const ModelError& error) {
    report.reason = error.what();
    return report;
  }
  const ChainResolution resolution = model.chains.resolve(request, in_use);
  if (!resolution) {
    report.reason = "task '" + task.name() + "' cannot have its chains: " + model.chains.describe(request, resolution);
    return report;
  }
  report.granted = resolution.granted;
  {
    const ConditionContext<R> context{model, simulator.state(), world, in_use};
    for (const auto& condition : task.preconditions()) {
      const auto answer = condition.explain(context);
      if (!answer.holds) {
        report.reason = "task '" + task.name() + "' cannot start: precondition " + answer.reason;
        return report;
      }
    }
  }
  std::unique_ptr<TaskRun<R>> run;
  try {
    run = task.instantiate(model, bound);
  } catch (const ModelError& error) {
    report.reason = "task '" + task.name() + "' could not be prepared: " + error.what();
    return report;
  }
  report.admitted = true;
  report.started = simulator.time();
  TaskContext<R> context{
      model, simulator.state(), world, simulator.time(), simulator.step_size(), resolution.granted, resolution.chosen};
  GuardedCommand<R> guard(model, resolution.granted);
  auto command = simulator.hold();
  Outbox outbox;
  auto drain = [&] {
    for (const auto& message : outbox) report.messages.push_back(message);
    outbox.clear();
  };
  auto finish = [&](RunState state, std::string reason) {
    report.state = state;
    report.reason = std::move(reason);
    report.ended = simulator.time();
    Message last;
    last.kind = state == RunState::completed ? MessageKind::task_complete : MessageKind::task_failed;
    last.detail.assign(report.reason);
    last.time = report.ended;
    report.messages.push_back(last);
    if (state != RunState::completed) run->stop();
    return report;
  };
  StepResult result = run->start(context, outbox);
  drain();
  if (result.state != RunState::running) return finish(result.state, result.reason.str());
  const double deadline = simulator.time() + time_limit;
  while (simulator.time() < deadline) {
    context.time = simulator.time();
    guard.bind(command);
    command.velocity.setZero();
    command.acceleration.setZero();
    command.base_velocity = BaseVelocity{};
    result = run->needs_service() ? run->service(context, outbox) : run->step(context, guard, outbox);
    drain();
    if (guard.violations() > 0) {
      const int joint = guard.first_violation();
      const std::string what =
          joint == -2 ? std::string("the base") : "joint '" + model.joint_names[static_cast<std::size_t>(joint)] + "'";
      return finish(RunState::failed, "task '" + task.name() + "' commanded " + what + " outside its granted chains");
    }
    if (result.state != RunState::running) return finish(result.state, result.reason.str());
    simulator.step(command);
    if (observe) observe(simulator.state());
    const ConditionContext<R> now{model, simulator.state(), world, resolution.granted};
    for (const auto& condition : task.inconditions()) {
      const auto answer = condition.explain(now);
      if (!answer.holds)
        return finish(RunState::failed, "task '" + task.name() + "' stopped: incondition " + answer.reason);
    }
  }
  return finish(RunState::failed,
                "task '" + task.name() + "' did not finish within " + std::to_string(time_limit) + " s");
}

}  // namespace taskmatrix
