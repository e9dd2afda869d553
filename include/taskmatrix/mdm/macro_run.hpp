#pragma once
/// \file macro_run.hpp
/// One run of a macro task (mdm/macro_task.hpp): the machine's state while the ExecutionManager
/// drives it. It hears its states start and end and what they say, fires the transitions, queues
/// the actions for the manager, and decides how the machine ends: completed, failed, or
/// recovered (a final state marked `Outcome::recovered` ended it, after a failure it caught).
/// Include mdm/macro_task.hpp, which includes this.

#include <taskmatrix/mdm/macro_task.hpp>

namespace taskmatrix {

/// What a machine asks the manager to do, in order.
struct MacroAction {
  bool execute = true;  ///< start (true) or terminate (false)
  int state = -1;       ///< the state
};

/// How a machine stands.
enum class MacroOutcome : std::uint8_t {
  running,    ///< not ended
  completed,  ///< a final state marked completed ended it, having completed
  failed,     ///< an uncaught failure, a final state that failed or is marked failed, or stuck
  recovered,  ///< a final state marked recovered ended it (or a completed final state that
              ///< itself recovered); reason() names the failure
};

/// One run of a macro task. The ExecutionManager drives it: it tells the run when its states
/// start and end and what they say, and carries out the actions the run queues. Everything it
/// does in the tick is allocation-free (queues are sized when the run is made).
template <class R>
class MacroRun final : public TaskRun<R> {
public:
  /// A run of `task` with bound `parameters`.
  MacroRun(const MacroTask<R>& task, Parameters parameters)
      : task_(&task),
        parameters_(std::move(parameters)),
        values_(task.variable_names().size(), 0.0),
        slots_(task.states().size()),
        outputs_of_(task.states().size()),
        cells_(task.dispatch_cells()),
        compiled_(task.compiled_transitions()) {
    // The action ring, a power of two long (an index is masked, not divided).
    std::size_t ring = 8;
    while (ring < 4 * task.transitions().size() + 2 * task.states().size() + 8) ring *= 2;
    actions_.resize(ring);
    ring_mask_ = ring - 1;
    // The states' guard variables are kept only when some transition has a guard to read them.
    const bool guarded = std::any_of(task.transitions().begin(), task.transitions().end(),
                                     [](const Transition& t) { return t.has_guard(); });
    if (guarded && !values_.empty()) state_variables_ = values_.data() + task.guard_layout().active(0);
    for (std::size_t k = 0; k < slots_.size(); ++k) slots_[k].final = task.states()[k].final;
    guards_.resize(task.transitions().size());
    for (std::size_t i = 0; i < task.transitions().size(); ++i) {
      const auto& t = task.transitions()[i];
      if (!t.guard.empty())
        guards_[i] = detail::Guard(t.guard, task.variable_names(), values_, "macro task '" + task.name() + "'");
    }
    // Numeric parameters are constant for the run: fill them once.
    const GuardLayout& layout = task.guard_layout();
    const auto& names = task.parameter_variables_of();
    for (std::size_t i = 0; i < names.size(); ++i) {
      const ParameterValue* value = parameters_.find(names[i]);
      if (!value) continue;
      double& slot = values_[layout.parameter(i)];
      if (const double* d = std::get_if<double>(value))
        slot = *d;
      else if (const long* l = std::get_if<long>(value))
        slot = static_cast<double>(*l);
      else if (const bool* b = std::get_if<bool>(value))
        slot = *b ? 1.0 : 0.0;
    }
  }

  /// A macro task only runs under an ExecutionManager (run_task cannot run one).
  StepResult start(TaskContext<R>&, Outbox&) override {
    return StepResult::failed("macro task '" + task_->name() + "' runs under an ExecutionManager, not run_task");
  }
  /// The machine itself commands nothing; it ends through its states.
  StepResult step(TaskContext<R>&, GuardedCommand<R>&, Outbox&) override { return StepResult::running(); }

  /// The task.
  const MacroTask<R>& task() const noexcept { return *task_; }
  /// The machine's bound parameters.
  const Parameters& parameters() const noexcept { return parameters_; }

  /// Starts the machine: fires the start transitions. Allocation-free.
  void begin(double time, const MacroView<R>& view) noexcept {
    Message start;
    start.kind = MessageKind::task_complete;
    start.time = time;
    fire(-1, start.kind, start, view);
    check_stuck();
  }
  /// A message from state `state` while it runs (planning-started, goal-achieved, user).
  void on_message(int state, const Message& message, const MacroView<R>& view) noexcept {
    static_cast<void>(fire(state, message.kind, message, view));
  }
  /// State `state` has started.
  void on_started(int state) noexcept {
    StateSlot& slot = slots_[static_cast<std::size_t>(state)];
    if (slot.pending) {
      slot.pending = false;
      ++unmarked_;
    }
    slot.active = true;
    if (state_variables_) state_variables_[2 * static_cast<std::size_t>(state)] = 1.0;
  }
  /// State `state` has ended (or could not start) with `message` (task-complete, task-failed or
  /// force-quit); `recovered`: it completed through a recovery path of its own (a macro task
  /// state that ended recovered; the message's detail says from what). Fires transitions; an
  /// uncaught task-failed fails the machine; a final state ends it with its outcome; a machine
  /// with nothing left to do fails as stuck.
  void on_ended(int state, const Message& message, const MacroView<R>& view, bool recovered = false) noexcept {
    const auto k = static_cast<std::size_t>(state);
    const MessageKind kind = message.kind;  // read once: the stores below could alias it
    StateSlot& slot = slots_[k];
    if (slot.pending) {
      slot.pending = false;
      ++unmarked_;
    }
    slot.active = false;
    if (state_variables_) {  // its guard variables: active, and done (task-complete messages so far)
      state_variables_[2 * k] = 0.0;
      if (kind == MessageKind::task_complete) state_variables_[2 * k + 1] += 1.0;
    }
    if (kind == MessageKind::task_failed) {
      ++failures_;           // guards see this one counted
      last_failed_ = state;  // a copy, not a format: dispatch stays a few ns (bench_mdm_dispatch)
      last_failure_.assign(message.detail.view());
    }
    const unsigned fired = fire(state, kind, message, view);
    if (outcome_ != MacroOutcome::running) return;
    if (fired == fired_none && kind == MessageKind::task_failed) {
      outcome_ = MacroOutcome::failed;
      reason_.format("state '%s' failed and no transition catches it: %s", task_->states()[k].name.c_str(),
                     message.detail.c_str());
      return;
    }
    if (slot.final) {
      end_at_final(task_->states()[k], message, recovered);
      return;
    }
    if (!(fired & fired_executes)) check_stuck();  // a state it executed is pending: not stuck
  }
  /// Takes the next queued action; false when there is none.
  bool next_action(MacroAction& action) noexcept {
    if (action_first_ == action_size_) return false;
    action = actions_[action_first_++ & ring_mask_];
    return true;
  }
  /// True when state `state` is waiting to be started (by service()).
  bool pending(int state) const noexcept { return slots_[static_cast<std::size_t>(state)].pending; }
  /// When state `state` was last executed by a transition (for its wait).
  double pending_since(int state) const noexcept { return slots_[static_cast<std::size_t>(state)].pending_since; }
  /// True when some state waits to be started.
  bool any_pending() const noexcept { return marked_ != unmarked_; }
  /// Marks `state` pending (the manager calls this for execute actions).
  void mark_pending(int state) noexcept {
    StateSlot& slot = slots_[static_cast<std::size_t>(state)];
    if (slot.pending) return;
    slot.pending = true;
    ++marked_;
  }
  /// True when state `state` is running.
  bool active(int state) const noexcept { return slots_[static_cast<std::size_t>(state)].active; }
  /// How the machine stands.
  MacroOutcome outcome() const noexcept { return outcome_; }
  /// Why it failed, or what it recovered from.
  const FixedString<192>& reason() const noexcept { return reason_; }
  /// Task-failed messages received from states so far.
  int failures() const noexcept { return failures_; }
  /// Actions dropped because the queue was full (a machine that loops on itself).
  int dropped_actions() const noexcept { return dropped_; }
  /// Guard evaluations that threw (a C++ guard's exception, a muParser error): each counted as
  /// a guard that does not hold.
  int guard_errors() const noexcept { return guard_errors_; }

  /// Records the outputs of a finished run of `state` (between ticks; allocates).
  void record_outputs(int state, const Parameters& outputs) {
    outputs_of_[static_cast<std::size_t>(state)] = outputs;
    for (const auto& [name, value] : outputs.entries()) this->outputs_.set(name, value);
  }
  /// The parameters for starting `state`, from its wires (between ticks; allocates). Throws
  /// ModelError when a wired output does not exist yet.
  Parameters parameters_for(int state) const {
    const auto& s = task_->states()[static_cast<std::size_t>(state)];
    Parameters p;
    for (const auto& wire : s.wires) {
      switch (wire.source) {
        case Wire::Source::constant:
          p.set(wire.target, wire.value);
          break;
        case Wire::Source::parameter: {
          const ParameterValue* value = parameters_.find(wire.name);
          if (value) p.set(wire.target, *value);  // absent optional parameters leave the state's default
          break;
        }
        case Wire::Source::output: {
          const int from = task_->state_index(wire.state);
          const ParameterValue* value = outputs_of_[static_cast<std::size_t>(from)].find(wire.name);
          if (!value)
            throw ModelError("state '" + s.name + "' needs output '" + wire.name + "' of state '" + wire.state +
                             "', which has not produced it (has it finished?)");
          p.set(wire.target, *value);
          break;
        }
      }
    }
    return p;
  }

private:
  // What fire() did: it took some transition (caught the message); one of them executes a state.
  enum Fired : unsigned { fired_none = 0, fired_caught = 1, fired_executes = 2 };
  // Fires every transition from `state` matching `message` whose guard holds. Reads one cell of the
  // compiled table (MacroTask::dispatch_cell), which says what its first transition does, then
  // the rest of its span; the declared transitions only for a user message's name and a guard.
  // `kind` is message.kind.
  unsigned fire(int state, MessageKind kind, const Message& message, const MacroView<R>& view) noexcept {
    const DispatchCell& cell = cells_[MacroTask<R>::cell_index(state, kind)];
    if (cell.count == 0) return fired_none;
    unsigned fired;
    bool refreshed = false;
    if (cell.plain)
      fired = act(cell.execute, cell.target, message.time);
    else
      fired = take(compiled_[cell.begin], message, view, refreshed);
    if (cell.count > 1)
      for (const CompiledTransition *t = compiled_ + cell.begin + 1, *end = compiled_ + cell.begin + cell.count;
           t != end; ++t)
        fired |= take(*t, message, view, refreshed);
    return fired;
  }
  // Takes transition `t` if it matches `message` and its guard holds (the variables refreshed
  // once per message).
  unsigned take(const CompiledTransition& t, const Message& message, const MacroView<R>& view,
                bool& refreshed) noexcept {
    if (t.kind == MessageKind::user || t.guarded) {
      const Transition& declared = task_->transitions()[static_cast<std::size_t>(t.index)];
      if (t.kind == MessageKind::user && !declared.message.matches(message)) return fired_none;
      if (t.guarded) {
        if (!refreshed) {
          refresh(view);
          refreshed = true;
        }
        if (!holds(static_cast<std::size_t>(t.index), declared)) return fired_none;
      }
    }
    return act(t.execute, t.target, message.time);
  }
  // A transition taken: queues its action; an execute marks its target pending.
  unsigned act(bool execute, int target, double time) noexcept {
    push(execute, target);
    if (!execute) return fired_caught;
    StateSlot& slot = slots_[static_cast<std::size_t>(target)];
    if (!slot.pending) {
      slot.pending = true;
      ++marked_;
      slot.pending_since = time;
    }
    return fired_caught | fired_executes;
  }
  // Whether transition `i`'s guard (string or C++) holds over the refreshed variables. A guard
  // that throws does not hold, and is counted.
  bool holds(std::size_t i, const Transition& t) noexcept {
    try {
      if (t.function)
        return (*t.function)(GuardVariables(task_->variable_names(), values_.data(), task_->guard_layout()));
      return guards_[i].evaluate() != 0;  // byte code does not throw on numbers
    } catch (...) {
      ++guard_errors_;
      return false;
    }
  }
  void refresh(const MacroView<R>& view) noexcept {
    const GuardLayout& layout = task_->guard_layout();
    values_[GuardLayout::time] = view.elapsed;
    int holding = 0;
    for (const auto& object : view.world.objects)
      if (object.held_by && view.granted.contains(*object.held_by)) ++holding;
    values_[GuardLayout::holding] = holding;
    values_[GuardLayout::failures] = failures_;
    // The states' variables (active, done) are kept as they change: on_started(), on_ended().
    MacroView<R> with_failures{view.world, view.granted, view.elapsed, failures_};
    for (std::size_t i = 0; i < task_->user_variables_of().size(); ++i)
      values_[layout.variable(i)] = task_->user_variables_of()[i].second(with_failures);
  }
  void push(bool execute, int state) noexcept {
    if (action_size_ - action_first_ > ring_mask_) {
      ++dropped_;
      return;
    }
    actions_[action_size_++ & ring_mask_] = MacroAction{execute, state};
  }
  // Ends the machine at final state `s`, which ended with `message`.
  void end_at_final(const MacroState<R>& s, const Message& message, bool recovered) noexcept {
    const char* name = s.name.c_str();
    FixedString<192> failure;  // what failed last, said once the machine ends
    if (failures_ > 0)
      failure.format("state '%s' failed: %s", task_->states()[static_cast<std::size_t>(last_failed_)].name.c_str(),
                     last_failure_.c_str());
    if (message.kind != MessageKind::task_complete) {
      outcome_ = MacroOutcome::failed;
      reason_.format("final state '%s' ended with %s", name, message_name(message.kind));
    } else if (s.outcome == FinalOutcome::failed) {
      outcome_ = MacroOutcome::failed;
      reason_.format("final state '%s' ends the machine failed%s%s", name, failures_ > 0 ? " after: " : "",
                     failure.c_str());
    } else if (s.outcome == FinalOutcome::recovered) {
      outcome_ = MacroOutcome::recovered;
      if (failures_ > 0)
        reason_.format("recovered at '%s' from: %s", name, failure.c_str());
      else
        reason_.format("ended at recovery state '%s', though no state had failed", name);
    } else if (recovered) {
      outcome_ = MacroOutcome::recovered;
      reason_.format("final state '%s' recovered: %s", name, message.detail.c_str());
    } else {
      outcome_ = MacroOutcome::completed;
    }
  }
  void check_stuck() noexcept {
    if (outcome_ != MacroOutcome::running) return;
    // Only a message that executed nothing gets here: scan for a running state (counting them
    // would cost every message two writes; bench_mdm_dispatch).
    bool busy = marked_ != unmarked_;
    for (std::size_t k = 0; k < slots_.size() && !busy; ++k) busy = slots_[k].active;
    if (!busy) {
      outcome_ = MacroOutcome::failed;
      reason_.assign("no state is running and none is to start: the machine is stuck (no transition fired)");
    }
  }

  const MacroTask<R>* task_;
  Parameters parameters_;
  std::vector<double> values_;         // guard variables; the parsers hold pointers into it: never resized
  std::vector<detail::Guard> guards_;  // the string guards, by transition (empty: none)
  // What the machine keeps per state, together: a message touches one of these.
  // The flags are bool, not char: a store through a char may alias anything, and would make the
  // compiler reload every pointer of the run after it (measured: bench_mdm_dispatch).
  struct StateSlot {
    bool active = false, pending = false;  // running; waiting to be started
    bool final = false;                    // the state is final (a copy of the task's, beside the rest)
    double pending_since = 0;              // when it was last executed
  };
  std::vector<StateSlot> slots_;
  // The first state's guard variables (active, done), each state's pair after it; null when no
  // transition has a guard (then nothing reads them).
  double* state_variables_ = nullptr;
  // How many states wait to be started (marked_ - unmarked_), as counters that only grow, so
  // that one message writes each once (a count written down when a state starts and up when
  // the next is executed is a chain of store-to-load forwards; bench_mdm_dispatch).
  std::uint64_t marked_ = 0, unmarked_ = 0;
  std::vector<Parameters> outputs_of_;
  std::vector<MacroAction> actions_;  // a ring, a power of two long
  std::size_t ring_mask_ = 0;         // its length - 1
  std::size_t action_first_ = 0, action_size_ = 0;
  const DispatchCell* cells_;           // the task's dispatch table (it outlives the run)
  const CompiledTransition* compiled_;  // the spans it indexes
  int dropped_ = 0;
  int guard_errors_ = 0;
  int failures_ = 0;
  MacroOutcome outcome_ = MacroOutcome::running;
  FixedString<192> reason_;
  int last_failed_ = -1;           // the state of the last task-failed
  FixedString<160> last_failure_;  // its detail
};

template <class R>
std::unique_ptr<TaskRun<R>> MacroTask<R>::instantiate(const RobotModel<R>&, const Parameters& parameters) const {
  return std::make_unique<MacroRun<R>>(*this, parameters);
}

}  // namespace taskmatrix
