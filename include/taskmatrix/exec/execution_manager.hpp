#pragma once
/// \file execution_manager.hpp
/// The Task Execution Manager (paper IV): runs many tasks at once the way an operating system's
/// scheduler runs processes, without two ever driving one chain.
///
/// - **Admission** (`request()`, between ticks): a request runs only when its parameters bind,
///   its preconditions hold and *all* of its chains can be granted at once (abstract chains
///   resolved to free specific ones). No request ever waits holding part of what it needs, so
///   chains cannot deadlock. A refusal says which condition or chain stopped it, and who holds
///   the chain. A request may instead be queued until it can run, with a timeout.
/// - **Priorities** (RequestOptions::priority, Task::priority): the queue is served by priority,
///   each waiting request rising a level per ManagerOptions::aging; a request that asks to
///   preempt takes exactly the chains it needs from runs standing below it (never equal ones).
/// - **The tick** (`tick()`, every control period): steps every running task through a command
///   guard (their commands are disjoint by construction), checks inconditions (a failing one ends
///   its task as failed), delivers messages to macro tasks (which fire transitions), carries out
///   preempt and force-quit requests, and releases the chains of every task that ends, for any
///   reason. The tick allocates nothing and takes no lock: everything it touches was sized when
///   the manager or the run was made.
/// - **Service** (`service()`, between ticks): what may allocate — admitting posted and queued
///   requests, starting the states macro tasks asked for, the long work runs ask for
///   (TaskRun::needs_service: planning), and freeing finished runs. With planning workers
///   (ManagerOptions::planning_threads) that long work runs on them and nothing waits for a plan
///   (docs/execution.md). service() and tick() must not run at the same time (call them from one
///   thread, or serialise them); other threads hand requests in through post().
/// - **The log** (ExecutionLog): admissions, refusals, grants, messages and endings, with times.
///
/// Macro tasks (MacroTask) run as tasks that reserve the union of their states' chains; their
/// states are admitted inside that reservation, so a machine never waits for a chain another
/// task holds once it has started.
///
/// This header is the entry point; its parts are exec/manager_options.hpp (what a request asks
/// and is answered), exec/detail/run_table.hpp (the slots, the live list, who holds each chain),
/// exec/detail/admission.hpp (admission, the queue and preemption, out of line) and
/// exec/detail/safety.hpp (the checks and the filter every command goes through).

#include <taskmatrix/exec/detail/period.hpp>
#include <taskmatrix/exec/detail/run_table.hpp>
#include <taskmatrix/exec/detail/safety.hpp>
#include <taskmatrix/exec/detail/service_pool.hpp>
#include <taskmatrix/exec/execution_log.hpp>
#include <taskmatrix/exec/manager_options.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/task/task.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace taskmatrix {

/// The execution manager of robot `R`.
template <class R>
class ExecutionManager : private detail::manager::RunTable<R> {
  using Table = detail::manager::RunTable<R>;
  using Table::compact_live, Table::find, Table::free_slot, Table::holder_name, Table::parent_id, Table::release,
      Table::remember;
  using Table::slots_, Table::live_, Table::live_count_, Table::owner_, Table::in_use_, Table::history_;

public:
  /// A manager for `model`, reading the measured state `robot` (it must outlive the manager and
  /// hold the state of the current tick) and the shared `world`. `options.period` must be the
  /// period tick() is called at: there is no default (throws ModelError when it is 0). Prefer the
  /// constructor from the simulator or robot interface, which takes its period.
  ExecutionManager(const RobotModel<R>& model, const RobotState<R>& robot, WorldState& world,
                   ManagerOptions options = {})
      : Table(options.capacity == 0 ? 1 : options.capacity, options.history_capacity),
        model_(&model),
        robot_(&robot),
        world_(&world),
        options_(detail::manager::with_checked_period(options)),
        safe_(model.constant(0)),
        safe_velocity_(model.constant(0)),
        written_(model.constant(0)),
        log_(options.log_capacity),
        pool_(model, options.planning_threads) {}
  /// A manager for `model` running against `source`, a simulator or robot interface: anything
  /// with `state()` (the measured RobotState<R>, kept fresh every period) and `step_size()` or
  /// `period()` (its control period, s), which becomes the manager's period. A nonzero
  /// `options.period` that differs from the source's is refused (ModelError), not used.
  template <class Source, class = std::enable_if_t<detail::manager::is_period_source<Source, R>::value>>
  ExecutionManager(const RobotModel<R>& model, const Source& source, WorldState& world, ManagerOptions options = {})
      : ExecutionManager(model, source.state(), world,
                         detail::manager::with_source_period(
                             options, detail::manager::is_period_source<Source, R>::period(source))) {}
  ExecutionManager(const ExecutionManager&) = delete;
  ExecutionManager& operator=(const ExecutionManager&) = delete;

  /// The robot.
  const RobotModel<R>& model() const noexcept { return *model_; }
  /// The time of the last tick, s.
  double now() const noexcept { return now_; }
  /// The control period the manager steps its tasks at, s.
  double period() const noexcept { return options_.period; }
  /// Empty, or why the manager stopped every run and refuses new ones: ticks kept arriving at
  /// another period than period() (a manager made with the wrong ManagerOptions::period).
  std::string_view period_fault() const noexcept { return period_watch_.fault.view(); }
  /// The log.
  const ExecutionLog& log() const noexcept { return log_; }
  /// The run whose step() or start() the control thread is in now, or 0. From any thread: a
  /// supervisor that sees the control thread stuck asks it whom to blame (ControlLoop does).
  TaskId stepping() const noexcept { return stepping_.load(std::memory_order_relaxed); }

  /// Requests a run of `task` with `parameters`. Admitted at once when it can be; otherwise
  /// refused, or queued when `options.queue`. Whatever the task throws while it is admitted (its
  /// parameters, chains, preconditions, instantiation, start) refuses or ends this request alone.
  ///
  /// On the control thread (between ticks) it is answered at once. From any other thread it is
  /// posted and the call waits for the next service() to answer it, at most
  /// ManagerOptions::answer_wait; past that it answers `queued` with the id (status() says what
  /// became of it) and service() still takes it.
  Admission request(std::shared_ptr<const Task<R>> task, const Parameters& parameters = {},
                    RequestOptions options = {}) {
    if (!task) throw ModelError("request: no task");
    if (!this->on_control_thread()) return request_from_elsewhere(std::move(task), parameters, options);
    Pending pending{next_id_++, std::move(task), parameters, options, now_};
    Admission admission = admit_contained(std::move(pending));
    this->publish_all(queue_);
    return admission;
  }

  /// Hands a request in from any thread; service() admits (or queues, or refuses) it. Returns
  /// its id: see status().
  TaskId post(std::shared_ptr<const Task<R>> task, const Parameters& parameters = {}, RequestOptions options = {}) {
    if (!task) throw ModelError("post: no task");
    const TaskId id = next_id_++;
    inbox_.push({id, std::move(task), parameters, options, 0.0});
    return id;
  }

  /// Between ticks: admits posted and queued requests, starts the states macro tasks asked for,
  /// hands the long work runs ask for to the planning workers and acts on what they answered
  /// (or, without workers, does it), and frees finished runs. May allocate; with planning
  /// workers it never waits for a plan.
  void service() {
    this->take_stops();
    take_posted();
    take_served();
    for (int round = 0; round < 64; ++round) {  // states that end as they start can chain on; bounded
      bool progress = reap();
      progress = start_pending_states() || progress;
      progress = serve_runs() || progress;
      if (!progress) break;
    }
    admit_queued();
    reap();
    compact_live();
    this->publish_all(queue_);
  }

  /// One control period at time `time`: steps every running task into `command` (pass the same
  /// command every tick, made once from the simulator's hold(): set-points nobody writes are
  /// held), checks inconditions, delivers messages and releases the chains of ended tasks.
  /// Allocation-free and lock-free.
  ///
  /// The period is checked: when ten ticks in a row come more than half a period early or late
  /// (the manager was made with another period than the loop runs at, so every task's timing is
  /// wrong), every run ends failed and later requests are refused, both saying the two periods.
  void tick(double time, RobotCommand<R>& command) noexcept {
    this->take_stops();
    check_period(time);
    now_ = time;
    if (!have_safe_) {  // the first tick: what the robot is told to hold now is safe
      safe_ = command.position;
      written_ = command.position;
      safe_base_ = command.base_velocity;
      have_safe_ = true;
    }
    tick_command_ = &command;
    command.velocity.setZero();
    command.acceleration.setZero();
    command.base_velocity = BaseVelocity{};
    // The running runs only (in admission order), not every slot: the tick costs what runs.
    for (std::size_t k = 0; k < live_count_; ++k) {
      const auto i = static_cast<std::size_t>(live_[k]);
      Slot& slot = slots_[i];
      if (slot.phase != Phase::running) continue;
      const int request = slot.stop_request;
      if (request != 0) {
        slot.stop_request = 0;
        end(static_cast<int>(i), request == 1 ? TaskStatus::preempted : TaskStatus::force_quit,
            request == 1 ? "preempted" : "force-quit requested");
        continue;
      }
      if (!inconditions_hold(static_cast<int>(i))) continue;
      // Machines act on messages; a run waiting for its long work (its service() maybe running on a
      // worker: in_service first, so the run is not even asked) holds still.
      if (slot.macro || slot.in_service || slot.run->needs_service()) continue;
      TaskContext<R> context = context_of(slot);
      slot.guard->bind(command);
      slot.outbox.clear();
      const bool timed = options_.step_budget > 0;  // reading the clock twice a task costs: only when asked
      const auto began = timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
      stepping_.store(slot.id, std::memory_order_relaxed);
      const StepResult result =
          detail::manager::contained("step", [&] { return slot.run->step(context, *slot.guard, slot.outbox); });
      stepping_.store(0, std::memory_order_relaxed);
      const double took = timed ? std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count() : 0.0;
      deliver(static_cast<int>(i));
      if (slot.phase != Phase::running) continue;
      // The faults that end it: over its time budget, an unsafe command, a chain it was not granted.
      namespace mg = detail::manager;
      if (FixedString<192> why; (timed && mg::over_budget(took, options_.step_budget, why)) ||
                                mg::unsafe_command(*model_, slot.granted, command, options_.limit_tolerance, why) ||
                                mg::outside_grant(*model_, *slot.guard, why)) {
        end(static_cast<int>(i), TaskStatus::failed, why.view());
        continue;
      }
      finish(static_cast<int>(i), result);
    }
    detail::manager::filter_command(*model_, safe_, safe_velocity_, written_, safe_base_, options_.period, command);
    safe_velocity_ = (command.position - safe_) / static_cast<robot_scalar<R>>(options_.period);
    safe_ = command.position;
    tick_command_ = nullptr;
    compact_live();
    this->publish_endings();
  }

  /// Ends run `id` as preempted at the next tick. From any thread, lock-free: on the control
  /// thread (the one calling tick()) false when it is not running; from another, false when `id`
  /// was never issued (a request for a run that has ended by the tick is ignored).
  bool preempt(TaskId id) noexcept { return this->stop_from_any_thread(id, 1, next_id_.load()); }
  /// Ends run `id` as force-quit at the next tick; from any thread, as preempt().
  bool force_quit(TaskId id) noexcept { return this->stop_from_any_thread(id, 2, next_id_.load()); }

  /// Where request or run `id` stands: a request posted and not yet taken by service() is
  /// `queued`. From any thread (on another than the control thread, as of the last tick).
  TaskStatus status(TaskId id) const {
    if (!this->on_control_thread()) {
      {
        std::lock_guard<std::mutex> lock(this->board_.mutex());
        if (const auto* entry = this->board_.find(id)) return entry->status;
        if (this->board_.is_queued(id)) return TaskStatus::queued;
        if (const detail::manager::Record* record = history_.find(id)) return record->status;
      }
      return inbox_.contains(id) ? TaskStatus::queued : TaskStatus::unknown;
    }
    if (const Slot* slot = find(id)) return slot->status;
    for (const auto& pending : queue_)
      if (pending.id == id) return TaskStatus::queued;
    const detail::manager::Record* record = history_.find(id);
    if (record) return record->status;
    return inbox_.contains(id) ? TaskStatus::queued : TaskStatus::unknown;
  }
  using Table::chains_in_use, Table::claim_control_thread, Table::for_each_running, Table::holder, Table::outputs,
      Table::reason, Table::running;
  /// Requests waiting in the queue. From any thread.
  std::size_t queued() const {
    if (this->on_control_thread()) return queue_.size();
    std::lock_guard<std::mutex> lock(this->board_.mutex());
    return this->board_.queued();
  }
  /// True when nothing runs, waits or is posted. From any thread.
  bool idle() const { return running() == 0 && queued() == 0 && inbox_.empty(); }

private:
  using Phase = detail::manager::Phase;
  using Slot = detail::manager::Slot<R>;
  using Pending = detail::manager::Pending<R>;

  // ---- the tick's helpers (allocation-free) ----

  TaskContext<R> context_of(Slot& slot) noexcept {
    return TaskContext<R>{*model_, *robot_, *world_, now_, options_.period, slot.granted, slot.resolved};
  }

  MacroView<R> view_of(const Slot& slot) const noexcept {
    return MacroView<R>{*world_, slot.granted, now_ - slot.started, slot.macro ? slot.macro->failures() : 0};
  }

  bool inconditions_hold(int index) noexcept {
    Slot& slot = slots_[static_cast<std::size_t>(index)];
    const ConditionContext<R> context{*model_, *robot_, *world_, in_use_};
    for (const auto& condition : slot.task->inconditions()) {
      bool holds = false;
      try {
        holds = condition.holds(context);
      } catch (...) {
        holds = false;
      }
      if (!holds) {
        FixedString<192> why;
        why.format("incondition '%s' no longer holds", condition.name().c_str());
        end(index, TaskStatus::failed, why.view());
        return false;
      }
    }
    return true;
  }

  LogEntry& log_entry(LogEvent event, TaskId id, TaskId parent, std::string_view name) noexcept {
    LogEntry& entry = log_.append();
    entry.time = now_;
    entry.event = event;
    entry.task = id;
    entry.parent = parent;
    entry.name.assign(name);
    return entry;
  }

  // Logs and routes the messages in a slot's outbox.
  void deliver(int index) noexcept {
    Slot& slot = slots_[static_cast<std::size_t>(index)];
    for (const Message& message : slot.outbox) {
      LogEntry& entry = log_entry(LogEvent::message, slot.id, parent_id(slot), slot.name.view());
      entry.message = message.kind;
      entry.message_name = message.name;
      entry.detail = message.detail;
      entry.chains = slot.granted;
      if (slot.parent >= 0 && slots_[static_cast<std::size_t>(slot.parent)].phase == Phase::running) {
        Slot& parent = slots_[static_cast<std::size_t>(slot.parent)];
        parent.macro->on_message(slot.state, message, view_of(parent));
        act(slot.parent);
        if (slot.phase != Phase::running) break;  // the machine terminated the sender
      }
    }
    const std::size_t dropped = slot.outbox.dropped();
    slot.outbox.clear();
    if (dropped > 0 && slot.phase == Phase::running) {
      FixedString<192> why;
      why.format("posted %zu messages more than its outbox holds (%zu) in one period", dropped, Outbox::capacity);
      end(index, TaskStatus::failed, why.view());
    }
  }

  // Carries out a machine's queued actions, then ends it if it is done.
  void act(int index) noexcept {
    Slot& machine = slots_[static_cast<std::size_t>(index)];
    MacroAction action;
    while (machine.phase == Phase::running && machine.macro->next_action(action)) {
      if (action.execute) continue;  // marked pending by the machine; service() starts it
      for (std::size_t i = 0; i < slots_.size(); ++i)
        if (slots_[i].phase == Phase::running && slots_[i].parent == index && slots_[i].state == action.state)
          end(static_cast<int>(i), TaskStatus::force_quit, "terminated by its macro task");
    }
    if (machine.phase != Phase::running) return;
    if (machine.macro->dropped_actions() > 0) {
      FixedString<192> why;
      why.format("its transitions queued %d actions more than it holds at once (it loops on itself)",
                 machine.macro->dropped_actions());
      end(index, TaskStatus::failed, why.view());
      return;
    }
    const MacroOutcome outcome = machine.macro->outcome();
    if (outcome == MacroOutcome::completed)
      end(index, TaskStatus::completed, {});
    else if (outcome == MacroOutcome::failed)
      end(index, TaskStatus::failed, machine.macro->reason().view());
    else if (outcome == MacroOutcome::recovered)
      end(index, TaskStatus::recovered, machine.macro->reason().view());
  }

  // Ends a running slot: its states first (a machine), then its chains, then tells its machine.
  void end(int index, TaskStatus status, std::string_view reason) noexcept {
    Slot& slot = slots_[static_cast<std::size_t>(index)];
    if (slot.phase != Phase::running) return;
    slot.phase = Phase::ended;
    slot.ended = now_;
    slot.status = status;
    slot.reason.assign(reason);
    this->board_stale_ = true;
    if (slot.macro)
      for (std::size_t i = 0; i < slots_.size(); ++i)
        if (slots_[i].phase == Phase::running && slots_[i].parent == index)
          end(static_cast<int>(i), TaskStatus::force_quit, "its macro task ended");
    if (status != TaskStatus::completed && status != TaskStatus::recovered) {  // not a final state's end
      try {
        if (slot.in_service)
          slot.stop_deferred = true;  // a worker is in its service(): stopped when that returns
        else
          slot.run->stop();
      } catch (...) {}
      if (tick_command_) detail::manager::hold_safe(*model_, slot.granted, safe_, *tick_command_);
    }
    release(index);
    LogEntry& entry = log_entry(LogEvent::ended, slot.id, parent_id(slot), slot.name.view());
    entry.status = status;
    entry.chains = slot.granted;
    entry.detail.assign(reason);
    if (slot.parent >= 0 && slots_[static_cast<std::size_t>(slot.parent)].phase == Phase::running) {
      Slot& parent = slots_[static_cast<std::size_t>(slot.parent)];
      Message message;
      const bool recovered = status == TaskStatus::recovered;
      // A preempted state failed its machine's purpose: the machine hears task-failed, and may recover.
      message.kind = status == TaskStatus::completed || recovered                      ? MessageKind::task_complete
                     : status == TaskStatus::failed || status == TaskStatus::preempted ? MessageKind::task_failed
                                                                                       : MessageKind::force_quit;
      message.detail.assign(reason);
      message.time = now_;
      parent.macro->on_ended(slot.state, message, view_of(parent), recovered);
      act(slot.parent);
    }
  }

  // Ends a still-running slot whose start, step or service returned completed or failed.
  void finish(int index, const StepResult& result) noexcept {
    if (slots_[static_cast<std::size_t>(index)].phase != Phase::running) return;
    if (result.state == RunState::completed)
      end(index, TaskStatus::completed, {});
    else if (result.state == RunState::failed)
      end(index, TaskStatus::failed, result.reason.view());
  }

  // ---- admission and service (may allocate) ----

  // Admits `pending` at top level (parent < 0) or as state `state` of machine `parent`.
  // `reserved` chains count as taken (an older queued request waits for them). Refusals are not
  // logged here: the caller knows whether the request will wait.
  Admission try_admit(Pending& pending, int parent, int state, ChainSet reserved = {});
  // Why `task` cannot start now (a precondition false or throwing), or empty.
  std::string unmet_precondition(const Task<R>& task);
  // Admits a top-level request, or queues it (when asked to and waiting could help), or refuses it.
  Admission admit_or_queue(Pending pending);
  // admit_or_queue(), with whatever escapes it refusing this request alone (logged and remembered).
  Admission admit_contained(Pending pending);
  // request() from a thread other than the control thread: posted, and its answer awaited.
  Admission request_from_elsewhere(std::shared_ptr<const Task<R>> task, const Parameters& parameters,
                                   RequestOptions options);
  // Posted requests, in the order posted: each admitted, queued or refused alone.
  void take_posted();
  // Queued requests, by priority raised by aging, then oldest first (detail/admission.hpp).
  void admit_queued();
  // The priority `pending` was given, or its task's.
  int priority_of(const Pending& pending) const noexcept;
  // The priority top-level run `index` stands at: its own, raised by any running state within it.
  int standing(int index) const noexcept;
  // Frees the chains `pending` needs by preempting lower-priority holders; false (and `why`)
  // when it may not or it would not help.
  bool preempt_for(const Pending& pending, ChainSet reserved, std::string& why);
  // Machine `index` loses chains `lost`; its states on them end preempted.
  void shrink(int index, ChainSet lost, std::string_view why);

  // Frees ended runs, keeping their outcome (and giving their outputs to their machine).
  bool reap() {
    bool any = false;
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      Slot& slot = slots_[i];
      if (slot.phase != Phase::ended || slot.in_service) continue;  // a worker still has it
      bool children_left = false;
      for (const auto& other : slots_)
        children_left = children_left || (other.phase != Phase::free && other.parent == static_cast<int>(i));
      if (children_left) continue;  // a machine goes after its states, so their outputs have somewhere to go
      if (slot.parent >= 0 && (slot.status == TaskStatus::completed || slot.status == TaskStatus::recovered))
        slots_[static_cast<std::size_t>(slot.parent)].macro->record_outputs(slot.state, slot.run->outputs());
      remember(slot.id, slot.status, slot.reason.str(), slot.run->outputs());
      slot = Slot{};
      any = true;
    }
    return any;
  }

  // Starts the states machines are waiting for (the reservation is theirs, so only a wrongly
  // declared machine can fail here; it then hears task-failed from the state).
  bool start_pending_states() {
    bool any = false;
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      Slot& machine = slots_[i];
      if (machine.phase != Phase::running || !machine.macro || !machine.macro->any_pending()) continue;
      const auto& states = machine.macro->task().states();
      for (std::size_t k = 0; k < states.size() && machine.phase == Phase::running; ++k) {
        if (!machine.macro->pending(static_cast<int>(k))) continue;
        any = true;
        bool running = false;
        for (const auto& s : slots_)
          running = running ||
                    (s.phase == Phase::running && s.parent == static_cast<int>(i) && s.state == static_cast<int>(k));
        if (running) {  // executed again while it runs: it keeps running
          machine.macro->on_started(static_cast<int>(k));
          continue;
        }
        Pending pending{next_id_++, states[k].task, {}, {}, now_};
        std::string problem;
        try {
          pending.parameters = machine.macro->parameters_for(static_cast<int>(k));
        } catch (const ModelError& error) {
          problem = error.what();
        }
        Admission admission;
        if (problem.empty())
          admission = try_admit(pending, static_cast<int>(i), static_cast<int>(k));
        else
          admission.reason = problem;
        // A precondition still settling: the state waits (its wait, from when it was executed).
        if (!admission && queueable_ && now_ - machine.macro->pending_since(static_cast<int>(k)) < states[k].wait)
          continue;
        if (!admission && machine.phase == Phase::running) {
          log_entry(LogEvent::refused, pending.id, machine.id, machine.name.str() + "/" + states[k].name)
              .detail.assign(admission.reason);
          remember(pending.id, TaskStatus::refused, admission.reason);
          Message failed;
          failed.kind = MessageKind::task_failed;
          failed.detail.assign("could not start: " + admission.reason);
          failed.time = now_;
          machine.macro->on_ended(static_cast<int>(k), failed, view_of(machine));
          act(static_cast<int>(i));
        }
      }
    }
    return any;
  }

  // The long work runs asked for (planning after walking, say): handed to the workers (no
  // progress to report: it comes back later), or done here when there are none.
  bool serve_runs() {
    bool any = false;
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      Slot& slot = slots_[i];
      if (slot.phase != Phase::running || slot.macro || slot.in_service || !slot.run->needs_service()) continue;
      if (pool_.enabled()) {
        auto job =
            std::make_unique<detail::manager::ServiceJob<R>>(*slot.run, slot.id, static_cast<int>(i), *robot_, *world_);
        job->time = now_;
        job->step = options_.period;
        job->granted = slot.granted;
        job->resolved = slot.resolved;
        slot.in_service = true;
        pool_.submit(std::move(job));
        continue;
      }
      any = true;
      TaskContext<R> context = context_of(slot);
      const StepResult result =
          detail::manager::contained("service", [&] { return slot.run->service(context, slot.outbox); });
      deliver(static_cast<int>(i));
      finish(static_cast<int>(i), result);
    }
    return any;
  }

  // The long work the workers finished: delivered and acted on when its run still runs; dropped
  // (the run stopped now) when it ended meanwhile.
  void take_served() {
    for (auto& job : pool_.take_finished()) {
      Slot& slot = slots_[static_cast<std::size_t>(job->slot)];
      if (slot.id != job->id || !slot.in_service) continue;  // cannot happen: the slot waited for it
      slot.in_service = false;
      if (slot.phase != Phase::running) {
        if (slot.stop_deferred) try {
            slot.run->stop();
          } catch (...) {}
        continue;
      }
      slot.outbox = job->outbox;
      deliver(job->slot);
      finish(job->slot, job->result);
    }
  }

  // The manager's period is not the loop's (detail::manager::PeriodWatch): end every top-level run.
  void check_period(double time) noexcept {
    if (!period_watch_.observe(time, options_.period)) return;
    now_ = time;
    for (std::size_t k = 0; k < live_count_; ++k) {
      const auto i = live_[k];
      const Slot& slot = slots_[static_cast<std::size_t>(i)];
      if (slot.phase == Phase::running && slot.parent < 0) end(i, TaskStatus::failed, period_watch_.fault.view());
    }
  }

  const RobotModel<R>* model_;
  const RobotState<R>* robot_;
  WorldState* world_;
  ManagerOptions options_;
  JointVector<R> safe_;           // the set-points that passed the safety filter last tick
  JointVector<R> safe_velocity_;  // how fast they moved in that tick (their change over the period)
  JointVector<R> written_;        // the set-points as written last tick, before the filter
  BaseVelocity safe_base_{};      // the base velocity sent last tick
  bool have_safe_ = false;
  RobotCommand<R>* tick_command_ = nullptr;  // during tick(): the command being written
  ExecutionLog log_;
  double now_ = 0;
  detail::manager::PeriodWatch period_watch_;  // are ticks arriving at the period?
  std::atomic<TaskId> next_id_{1};             // request() and post() (any thread) draw ids from it
  std::atomic<TaskId> stepping_{0};            // the run in step() or start() now
  bool queueable_ = false;                     // the last refusal could clear by waiting (chains, conditions, room)
  std::deque<Pending> queue_;
  detail::manager::Inbox<R> inbox_;       // what post() hands in, from any thread
  detail::manager::ServicePool<R> pool_;  // last: its workers are joined before anything they use goes
};

}  // namespace taskmatrix

#include <taskmatrix/exec/detail/admission.hpp>
