#pragma once
/// \file task.hpp
/// Task<R> (paper III-B): an immutable, shared description of a task program — name, class,
/// declared chains, pre- and inconditions, typed parameters, semantic tags — and TaskRun<R>, the
/// mutable state of one run of it, which the scheduler starts, steps and stops.

#include <taskmatrix/condition/condition.hpp>
#include <taskmatrix/core/chain_table.hpp>
#include <taskmatrix/core/command.hpp>
#include <taskmatrix/core/fixed_string.hpp>
#include <taskmatrix/task/message.hpp>
#include <taskmatrix/task/parameters.hpp>

#include <memory>
#include <string>
#include <vector>

namespace taskmatrix {

/// The paper's Figure 8 hierarchy, plus macro tasks.
enum class TaskClass { canned_aperiodic, canned_periodic, postural, procedural, macro };

/// How a run stands after a step.
enum class RunState { running, completed, failed };

/// The result of start() or step(): running, completed, or failed with a reason (in place).
struct StepResult {
  RunState state = RunState::running;  ///< where the run stands
  FixedString<192> reason;             ///< why it failed
  /// Still running.
  static StepResult running() noexcept { return {}; }
  /// Done, successfully.
  static StepResult completed() noexcept {
    StepResult r;
    r.state = RunState::completed;
    return r;
  }
  /// Failed, because `why`.
  static StepResult failed(std::string_view why) noexcept {
    StepResult r;
    r.state = RunState::failed;
    r.reason.assign(why);
    return r;
  }
};

/// What a run reads (and the world it may change) at each step.
template <class R>
struct TaskContext {
  const RobotModel<R>& model;                         ///< the robot
  const RobotState<R>& robot;                         ///< its measured state
  WorldState& world;                                  ///< the world (grasp records who holds what)
  double time = 0;                                    ///< now, s
  double step = 0.001;                                ///< the control period, s
  ChainSet granted;                                   ///< the chains this run holds
  std::array<ChainId, max_request_terms> resolved{};  ///< the chain each declared term resolved to
};

/// The command a run writes: only joints of its granted chains (and the base, if granted) can be
/// set. Anything else is refused and counted, so the scheduler can end the run as failed.
template <class R>
class GuardedCommand {
public:
  /// A guard for `granted` chains of `model` (sizes its joint mask once).
  GuardedCommand(const RobotModel<R>& model, ChainSet granted)
      : model_(&model), granted_(granted), allowed_(static_cast<std::size_t>(model.dof()), 0) {
    granted.for_each([&](ChainId id) {
      for (int joint : model.chains[id].joints) allowed_[static_cast<std::size_t>(joint)] = 1;
      base_ = base_ || model.chains[id].base;
    });
  }
  /// Points the guard at this step's command.
  void bind(RobotCommand<R>& command) noexcept { command_ = &command; }
  /// Sets joint `joint`'s reference; false (and a violation) when the joint is not granted.
  bool set(int joint, double position, double velocity = 0, double acceleration = 0) noexcept {
    if (joint < 0 || joint >= model_->dof() || !allowed_[static_cast<std::size_t>(joint)]) {
      if (violations_++ == 0) first_violation_ = joint;
      return false;
    }
    command_->position(joint) = static_cast<robot_scalar<R>>(position);
    if (command_->velocity.size() == model_->dof()) command_->velocity(joint) = static_cast<robot_scalar<R>>(velocity);
    if (command_->acceleration.size() == model_->dof())
      command_->acceleration(joint) = static_cast<robot_scalar<R>>(acceleration);
    return true;
  }
  /// Sets the base velocity; false (and a violation) when the base is not granted.
  bool set_base(const BaseVelocity& velocity) noexcept {
    if (!base_) {
      if (violations_++ == 0) first_violation_ = -2;
      return false;
    }
    command_->base_velocity = velocity;
    return true;
  }
  /// True when `joint` may be set.
  bool allowed(int joint) const noexcept {
    return joint >= 0 && joint < model_->dof() && allowed_[static_cast<std::size_t>(joint)];
  }
  /// Refused writes so far.
  int violations() const noexcept { return violations_; }
  /// The first refused joint (-2: the base), or -1.
  int first_violation() const noexcept { return first_violation_; }
  /// The chains granted.
  ChainSet granted() const noexcept { return granted_; }

private:
  const RobotModel<R>* model_;
  ChainSet granted_;
  std::vector<char> allowed_;
  bool base_ = false;
  RobotCommand<R>* command_ = nullptr;
  int violations_ = 0;
  int first_violation_ = -1;
};

/// Writes `trajectory`'s references at time `t` (from its start) through `command`, for its joints
/// only. `q`, `qd`, `qdd` are the run's scratch vectors, sized once. Allocation-free.
template <class R, class Trajectory>
void command_trajectory(GuardedCommand<R>& command, const Trajectory& trajectory, double t, JointVector<R>& q,
                        JointVector<R>& qd, JointVector<R>& qdd) {
  trajectory.evaluate(t, q, qd, qdd);
  for (int joint : trajectory.joints())
    command.set(joint, static_cast<double>(q(joint)), static_cast<double>(qd(joint)), static_cast<double>(qdd(joint)));
}

/// One run of a task: its own state, started once, stepped at the control period, maybe stopped.
template <class R>
class TaskRun {
public:
  virtual ~TaskRun() = default;
  /// Called once when the run is admitted, before its first step.
  virtual StepResult start(TaskContext<R>& context, Outbox& outbox) {
    (void)context;
    (void)outbox;
    return StepResult::running();
  }
  /// One control period: write references through `command`, post messages to `outbox`.
  virtual StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox& outbox) = 0;
  /// Called when the run is force-quit or preempted.
  virtual void stop() {}
  /// True when the run needs long work done off the control tick (planning after walking, say)
  /// before its next step. The execution manager then calls service() between ticks, and does not
  /// step the run until it has; its joints hold still meanwhile.
  virtual bool needs_service() const noexcept { return false; }
  /// The long work asked for by needs_service(). May allocate, plan and take time: it never runs
  /// in the tick.
  virtual StepResult service(TaskContext<R>& context, Outbox& outbox) {
    (void)context;
    (void)outbox;
    return StepResult::running();
  }
  /// Results other tasks may be wired to (the grasped object, the reached pose). Read by others
  /// once the run has completed.
  const Parameters& outputs() const noexcept { return outputs_; }

protected:
  /// Filled by the run. Declare each output in the constructor or start(): setting an existing
  /// number or vector output again in step() does not allocate; adding one there does.
  Parameters outputs_;
};

/// What a task makes true or false when it completes (a postcondition), for planning sequences
/// of tasks (sequence/sequence_planner.hpp). The matrix never checks it at run time.
template <class R>
struct Effect {
  Condition<R> condition;  ///< the condition the task sets
  bool value = true;       ///< true: it holds once the task completed; false: it does not
};

/// The immutable description of a task program, shared by all its runs.
template <class R>
class Task {
public:
  /// A task called `name` of class `task_class`, needing `chains` (space-separated, specific or
  /// abstract), taking `schema`.
  Task(std::string name, TaskClass task_class, std::string chains, ParameterSchema schema)
      : name_(std::move(name)), class_(task_class), chains_(std::move(chains)), schema_(std::move(schema)) {}
  virtual ~Task() = default;

  /// The task's name.
  const std::string& name() const noexcept { return name_; }
  /// Its class.
  TaskClass task_class() const noexcept { return class_; }
  /// The chains it declares, as written.
  const std::string& chains() const noexcept { return chains_; }
  /// The chains as a request for `model`; throws ModelError for a chain the robot lacks.
  virtual ChainRequest chain_request(const RobotModel<R>& model) const { return model.chains.parse(chains_); }
  /// Its parameters.
  const ParameterSchema& schema() const noexcept { return schema_; }
  /// Conditions that must hold to start.
  const std::vector<Condition<R>>& preconditions() const noexcept { return preconditions_; }
  /// Conditions that must keep holding while it runs.
  const std::vector<Condition<R>>& inconditions() const noexcept { return inconditions_; }
  /// What it makes true or false when it completes, as declared (a postural task's own effect on
  /// the postural conditions of its posture is implied, not listed: sequence::effect_on).
  const std::vector<Effect<R>>& effects() const noexcept { return effects_; }
  /// Semantic tags for queries.
  const std::vector<std::string>& tags() const noexcept { return tags_; }
  /// The priority its requests have when they give none (RequestOptions::priority); higher
  /// wins. 0 unless set (a matrix file's `priority` attribute).
  int priority() const noexcept { return priority_; }

  /// Adds a precondition.
  Task& require(Condition<R> condition) {
    preconditions_.push_back(std::move(condition));
    return *this;
  }
  /// Adds an incondition.
  Task& maintain(Condition<R> condition) {
    inconditions_.push_back(std::move(condition));
    return *this;
  }
  /// Declares an effect: once it completes, `condition` holds (`value` true) or does not.
  Task& effect(Condition<R> condition, bool value = true) {
    effects_.push_back({std::move(condition), value});
    return *this;
  }
  /// Adds a tag.
  Task& tag(std::string tag) {
    tags_.push_back(std::move(tag));
    return *this;
  }
  /// Sets the priority its requests have when they give none.
  Task& priority(int value) noexcept {
    priority_ = value;
    return *this;
  }

  /// A new run with parameters already bound to the schema (see ParameterSchema::bind). Runs are
  /// made when a request is made, not in the tick: this may allocate and compute.
  virtual std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& parameters) const = 0;

protected:
  /// Takes `other`'s tags, pre- and inconditions and effects: for tasks that wrap or stand in for
  /// another (a renamed plugin task, a task not applicable here).
  void adopt_declarations(const Task<R>& other) {
    for (const auto& t : other.tags()) tag(t);
    for (const auto& c : other.preconditions()) require(c);
    for (const auto& c : other.inconditions()) maintain(c);
    for (const auto& e : other.effects()) effect(e.condition, e.value);
  }

private:
  std::string name_;
  TaskClass class_;
  std::string chains_;
  ParameterSchema schema_;
  std::vector<Condition<R>> preconditions_;
  std::vector<Condition<R>> inconditions_;
  std::vector<Effect<R>> effects_;
  std::vector<std::string> tags_;
  int priority_ = 0;
};

}  // namespace taskmatrix
