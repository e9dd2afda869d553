#pragma once
/// \file admission.hpp
/// ExecutionManager's admission, out of line (exec/execution_manager.hpp includes this at its
/// end): a request is admitted with all its chains or none, queued, or refused; the queue is
/// served by priority, raised by aging; a request that may preempt takes its chains from
/// lower-priority holders (a macro task loses only the chains taken). Between ticks; allocates.

#include <taskmatrix/exec/execution_manager.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <future>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace taskmatrix {

// Why `task` cannot start now: its first precondition that is false (the refusal may clear by
// waiting) or throws (it will not); empty when they all hold.
template <class R>
std::string ExecutionManager<R>::unmet_precondition(const Task<R>& task) {
  const ConditionContext<R> context{*model_, *robot_, *world_, in_use_};
  for (const auto& condition : task.preconditions()) {
    ConditionReport answer;
    try {
      answer = condition.explain(context);
    } catch (const std::exception& error) {
      return "task '" + task.name() + "' cannot start: precondition '" + condition.name() + "' threw: " + error.what();
    } catch (...) {
      return "task '" + task.name() + "' cannot start: precondition '" + condition.name() +
             "' threw something that is not a std::exception";
    }
    if (!answer.holds) {
      queueable_ = true;
      return "task '" + task.name() + "' cannot start: precondition " + answer.reason;
    }
  }
  return {};
}

// Admits `pending` at top level (parent < 0) or as state `state` of machine `parent`.
// `reserved` chains count as taken (an older queued request waits for them). Refusals are not
// logged here: the caller knows whether the request will wait.
template <class R>
Admission ExecutionManager<R>::try_admit(Pending& pending, int parent, int state, ChainSet reserved) {
  Admission admission;
  admission.id = pending.id;
  const Task<R>& task = *pending.task;
  std::string name = task.name();
  if (parent >= 0)
    name = slots_[static_cast<std::size_t>(parent)].name.str() + "/" +
           slots_[static_cast<std::size_t>(parent)].macro->task().states()[static_cast<std::size_t>(state)].name;
  queueable_ = false;
  auto refuse = [&](std::string why) {
    admission.status = TaskStatus::refused;
    admission.reason = std::move(why);
    return admission;
  };
  if (!period_watch_.fault.empty()) return refuse(std::string(period_watch_.fault.view()));
  Parameters bound;
  ChainRequest chains;
  try {
    bound = task.schema().bind(task.name(), pending.parameters);
    chains = task.chain_request(*model_);
  } catch (const ModelError& error) {
    return refuse(error.what());
  } catch (const std::exception& error) {
    return refuse("task '" + task.name() + "' could not be asked for its parameters or chains: " + error.what());
  } catch (...) {
    return refuse("task '" + task.name() +
                  "' could not be asked for its parameters or chains: it threw something that is not a std::exception");
  }
  // The chains: all at once, or none (inside a machine, all inside its reservation).
  const detail::manager::Grant grant = this->resolve_chains(model_->chains, chains, parent, reserved);
  const ChainResolution& resolution = grant.resolution;
  if (!grant.struck.empty() && !grant.inside) {
    std::string names;
    grant.struck.for_each([&](ChainId c) { names += " " + model_->chains[c].name; });
    return refuse("task '" + task.name() + "' needs chains outside its macro task's '" +
                  slots_[static_cast<std::size_t>(parent)].task->chains() + "' (it wanted" + names +
                  "): declare them in the macro task's chains");
  }
  if (!resolution) {
    queueable_ = true;
    return refuse("task '" + task.name() + "' cannot have its chains: " +
                  model_->chains.describe(chains, resolution, [&](ChainId c) { return holder_name(c); }));
  }
  if (std::string why = unmet_precondition(task); !why.empty()) return refuse(std::move(why));
  const int index = free_slot();
  if (index < 0) {
    queueable_ = true;
    return refuse("the execution manager is full (" + std::to_string(slots_.size()) +
                  " runs): raise ManagerOptions::capacity");
  }
  std::unique_ptr<TaskRun<R>> run;
  try {
    run = task.instantiate(*model_, bound);
  } catch (const std::exception& error) {
    return refuse("task '" + task.name() + "' could not be prepared: " + error.what());
  } catch (...) {
    return refuse("task '" + task.name() + "' could not be prepared: it threw something that is not a std::exception");
  }
  // Granted: take the chains, then start.
  compact_live();  // the free slot may still be listed from its last run
  Slot& slot = slots_[static_cast<std::size_t>(index)];
  slot = Slot{};
  slot.id = pending.id;
  slot.phase = Phase::running;
  slot.status = TaskStatus::running;
  slot.task = pending.task;
  slot.run = std::move(run);
  slot.macro = dynamic_cast<MacroRun<R>*>(slot.run.get());
  slot.guard.emplace(*model_, resolution.granted);
  slot.granted = resolution.granted;
  slot.resolved = resolution.chosen;
  slot.parent = parent;
  slot.state = state;
  slot.priority = parent < 0 ? priority_of(pending)
                             : slots_[static_cast<std::size_t>(parent)]
                                   .macro->task()
                                   .states()[static_cast<std::size_t>(state)]
                                   .priority.value_or(slots_[static_cast<std::size_t>(parent)].priority);
  slot.started = now_;
  slot.name.assign(name);
  this->grant_chains(index, resolution.granted);
  log_entry(LogEvent::admitted, slot.id, parent_id(slot), slot.name.view()).chains = slot.granted;
  if (parent >= 0) slots_[static_cast<std::size_t>(parent)].macro->on_started(state);
  admission.status = TaskStatus::running;
  admission.granted = slot.granted;
  if (slot.macro) {
    try {  // its chains are claimed: whatever it throws ends it, releasing them
      slot.macro->begin(now_, view_of(slot));
      act(index);
    } catch (const std::exception& error) {
      end(index, TaskStatus::failed, std::string("start threw: ") + error.what());
    } catch (...) {
      end(index, TaskStatus::failed, "start threw something that is not a std::exception");
    }
  } else {
    TaskContext<R> context = context_of(slot);
    stepping_.store(slot.id, std::memory_order_relaxed);
    const StepResult result =
        detail::manager::contained("start", [&] { return slot.run->start(context, slot.outbox); });
    stepping_.store(0, std::memory_order_relaxed);
    deliver(index);
    finish(index, result);
  }
  return admission;
}

// Admits a top-level request, or queues it (when asked to and waiting could help), or refuses it.
template <class R>
Admission ExecutionManager<R>::admit_or_queue(Pending pending) {
  Admission admission = try_admit(pending, -1, -1);
  if (admission.status == TaskStatus::refused && pending.options.preempt && queueable_) {
    std::string why;
    if (preempt_for(pending, {}, why))
      admission = try_admit(pending, -1, -1);
    else if (!why.empty())
      admission.reason += "; " + why;
  }
  if (admission.status != TaskStatus::refused) return admission;
  if (pending.options.queue && queueable_) {
    admission.status = TaskStatus::queued;
    log_entry(LogEvent::queued, pending.id, 0, pending.task->name()).detail.assign(admission.reason);
    queue_.push_back(std::move(pending));
  } else {
    log_entry(LogEvent::refused, pending.id, 0, pending.task->name()).detail.assign(admission.reason);
    remember(pending.id, TaskStatus::refused, admission.reason);
  }
  return admission;
}

// admit_or_queue(), with whatever escapes it refusing this request alone (logged and remembered).
template <class R>
Admission ExecutionManager<R>::admit_contained(Pending pending) {
  const TaskId id = pending.id;
  const std::string name = pending.task->name();
  std::string why;
  try {
    return admit_or_queue(std::move(pending));
  } catch (const std::exception& error) {
    why = std::string("the request threw: ") + error.what();
  } catch (...) {
    why = "the request threw something that is not a std::exception";
  }
  log_entry(LogEvent::refused, id, 0, name).detail.assign(why);
  remember(id, TaskStatus::refused, why);
  Admission refused;
  refused.id = id;
  refused.reason = why;
  return refused;
}

// Posted requests, in the order posted: each admitted, queued or refused alone, and a caller of
// request() from another thread given its answer.
template <class R>
void ExecutionManager<R>::take_posted() {
  std::vector<std::pair<std::shared_ptr<std::promise<Admission>>, Admission>> answers;
  for (auto& p : inbox_.take()) {
    p.since = now_;
    auto answer = std::move(p.answer);
    Admission admission = admit_contained(std::move(p));
    if (answer) answers.emplace_back(std::move(answer), std::move(admission));
  }
  if (answers.empty()) return;
  this->publish_all(queue_);  // a caller told its answer sees it in status() at once
  for (auto& [answer, admission] : answers) answer->set_value(std::move(admission));
}

// request() from a thread other than the control thread: posted with a promise that take_posted()
// keeps; waited for at most ManagerOptions::answer_wait.
template <class R>
Admission ExecutionManager<R>::request_from_elsewhere(std::shared_ptr<const Task<R>> task, const Parameters& parameters,
                                                      RequestOptions options) {
  auto answer = std::make_shared<std::promise<Admission>>();
  std::future<Admission> future = answer->get_future();
  const TaskId id = next_id_++;
  inbox_.push({id, std::move(task), parameters, options, 0.0, std::move(answer)});
  if (future.wait_for(std::chrono::duration<double>(options_.answer_wait)) == std::future_status::ready)
    return future.get();
  Admission waiting;
  waiting.id = id;
  waiting.status = TaskStatus::queued;
  char why[160];
  std::snprintf(why, sizeof why,
                "posted from another thread; service() had not taken it after %.3f s (status() says what became of it)",
                options_.answer_wait);
  waiting.reason = why;
  return waiting;
}

// Queued requests, by priority (each raised a level per ManagerOptions::aging waited), then
// oldest first. A waiting request keeps the specific chains it names from the requests after it,
// so neither a stream of small requests nor, once it has aged, of higher ones starves it.
template <class R>
void ExecutionManager<R>::admit_queued() {
  if (queue_.empty()) return;
  std::vector<std::pair<long long, std::size_t>> order;  // (-rank, position): sorted, best first
  order.reserve(queue_.size());
  for (std::size_t k = 0; k < queue_.size(); ++k) {
    const Pending& p = queue_[k];
    const double levels = options_.aging > 0 ? std::floor((now_ - p.since) / options_.aging) : 0.0;
    const long long rank = priority_of(p) + static_cast<long long>(std::min(std::max(levels, 0.0), 1e9));
    order.emplace_back(-rank, k);
  }
  std::sort(order.begin(), order.end());
  std::vector<char> gone(queue_.size(), 0);
  ChainSet kept;
  for (const auto& [minus_rank, k] : order) {
    Pending& p = queue_[k];
    if (now_ - p.since > p.options.timeout) {
      const std::string why = "waited " + std::to_string(p.options.timeout) + " s without being admitted";
      LogEntry& entry = log_entry(LogEvent::ended, p.id, 0, p.task->name());
      entry.status = TaskStatus::timed_out;
      entry.detail.assign(why);
      remember(p.id, TaskStatus::timed_out, why);
      gone[k] = 1;
      continue;
    }
    ChainSet specific;
    ChainRequest chains;
    try {
      chains = p.task->chain_request(*model_);
    } catch (const ModelError&) {}
    for (int t = 0; t < chains.size; ++t)
      if (!chains.terms[static_cast<std::size_t>(t)].abstract)
        specific.insert(chains.terms[static_cast<std::size_t>(t)].index);
    bool blocked = false;
    specific.for_each([&](ChainId c) { blocked = blocked || model_->chains[c].conflicts.intersects(kept); });
    if (!blocked) {
      Admission admission = try_admit(p, -1, -1, kept);  // not what a request before it waits for
      if (!admission && queueable_ && p.options.preempt) {
        std::string why;
        if (preempt_for(p, kept, why)) admission = try_admit(p, -1, -1, kept);
      }
      if (admission) {
        gone[k] = 1;
        continue;
      }
      if (!queueable_) {  // it can never run (a parameter is wrong): refuse it now
        log_entry(LogEvent::refused, p.id, 0, p.task->name()).detail.assign(admission.reason);
        remember(p.id, TaskStatus::refused, admission.reason);
        gone[k] = 1;
        continue;
      }
    }
    kept |= specific;
  }
  std::deque<Pending> left;
  for (std::size_t k = 0; k < queue_.size(); ++k)
    if (!gone[k]) left.push_back(std::move(queue_[k]));
  queue_.swap(left);
}

// The priority `pending` was given, or its task's.
template <class R>
int ExecutionManager<R>::priority_of(const Pending& pending) const noexcept {
  return pending.options.priority.value_or(pending.task->priority());
}

// The priority top-level run `index` stands at: its own, raised by any running state within it.
template <class R>
int ExecutionManager<R>::standing(int index) const noexcept {
  int priority = slots_[static_cast<std::size_t>(index)].priority;
  for (const auto& slot : slots_) {
    if (slot.phase != Phase::running || slot.parent < 0) continue;
    int top = slot.parent;
    while (slots_[static_cast<std::size_t>(top)].parent >= 0) top = slots_[static_cast<std::size_t>(top)].parent;
    if (top == index) priority = std::max(priority, slot.priority);
  }
  return priority;
}

// Frees the chains `pending` needs (beside `reserved`) by preempting top-level runs that stand
// below its priority: a plain run, or a machine that would lose all its chains, ends preempted; a
// machine that keeps some loses only those taken, and its states on them end preempted (it hears
// task-failed, and may recover with what it keeps). Nothing is preempted unless the request can
// then be admitted: its chains resolve and its preconditions hold without the victims' chains,
// and there is a free slot. True when something was preempted; `why` says why not otherwise.
template <class R>
bool ExecutionManager<R>::preempt_for(const Pending& pending, ChainSet reserved, std::string& why) {
  const int priority = priority_of(pending);
  ChainRequest chains;
  try {
    chains = pending.task->chain_request(*model_);
  } catch (const ModelError&) {
    return false;
  }
  ChainSet wanted;  // every chain it could be given, and what shares joints with them
  for (int t = 0; t < chains.size; ++t) {
    const auto& term = chains.terms[static_cast<std::size_t>(t)];
    const auto add = [&](ChainId c) { wanted |= ChainSet::of(c) | model_->chains[c].conflicts; };
    if (!term.abstract)
      add(term.index);
    else
      for (const ChainId c : model_->chains.abstract_chains()[term.index].candidates) add(c);
  }
  ChainSet shielded = reserved;  // held at this priority or higher: never preempted
  std::string shields;           // those of them in its way, for the refusal
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const Slot& slot = slots_[i];
    if (slot.phase != Phase::running || slot.parent >= 0) continue;
    const int stands = standing(static_cast<int>(i));
    if (stands < priority) continue;
    shielded |= slot.granted;
    if (slot.granted.intersects(wanted) && shields.size() < 200)
      shields += (shields.empty() ? "" : ", ") + std::string("'") + slot.name.str() + "' (#" + std::to_string(slot.id) +
                 ") at priority " + std::to_string(stands);
  }
  const ChainResolution resolution = model_->chains.resolve(chains, shielded);
  if (!resolution) {
    why = "it cannot preempt: at priority " + std::to_string(priority) +
          " it may take chains only from lower priorities, and " +
          (shields.empty() ? std::string("what it needs is reserved for a request before it")
                           : "what it needs is held by " + shields);
    return false;
  }
  ChainSet taken;
  resolution.granted.for_each([&](ChainId c) { taken |= ChainSet::of(c) | model_->chains[c].conflicts; });
  std::vector<int> victims;
  ChainSet after = in_use_;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const Slot& slot = slots_[i];
    if (slot.phase != Phase::running || slot.parent >= 0 || !slot.granted.intersects(taken)) continue;
    victims.push_back(static_cast<int>(i));
    after -= slot.macro && !taken.contains(slot.granted) ? slot.granted & taken : slot.granted;
  }
  if (victims.empty()) return false;  // its chains are free: something else keeps it out
  {
    const ConditionContext<R> context{*model_, *robot_, *world_, after};
    for (const auto& condition : pending.task->preconditions())
      if (const auto answer = condition.explain(context); !answer.holds) {
        why = "it does not preempt: even then, precondition " + answer.reason;
        return false;
      }
  }
  if (free_slot() < 0) {
    why = "it does not preempt: the execution manager is full";
    return false;
  }
  for (const int index : victims) {
    Slot& victim = slots_[static_cast<std::size_t>(index)];
    if (victim.phase != Phase::running) continue;
    FixedString<192> reason;
    reason.format("preempted by run %llu '%s' (priority %d over %d)", static_cast<unsigned long long>(pending.id),
                  pending.task->name().c_str(), priority, standing(index));
    const ChainSet lost = victim.granted & taken;
    LogEntry& entry = log_entry(LogEvent::preempted, victim.id, 0, victim.name.view());
    entry.chains = lost;
    entry.detail.assign(reason.view());
    if (victim.macro && lost != victim.granted)
      shrink(index, lost, reason.view());
    else
      end(index, TaskStatus::preempted, reason.view());
  }
  return true;
}

// Machine `index` (top level) loses `lost` from its reservation; its states holding any of them
// end preempted with `why`, and it hears task-failed from each.
template <class R>
void ExecutionManager<R>::shrink(int index, ChainSet lost, std::string_view why) {
  Slot& machine = slots_[static_cast<std::size_t>(index)];
  machine.granted -= lost;
  in_use_ -= lost;
  lost.for_each([&](ChainId c) {
    if (owner_[c] == index) owner_[c] = -1;
  });
  for (std::size_t i = 0; i < slots_.size() && machine.phase == Phase::running; ++i)
    if (slots_[i].phase == Phase::running && slots_[i].parent == index && slots_[i].granted.intersects(lost))
      end(static_cast<int>(i), TaskStatus::preempted, why);
}

}  // namespace taskmatrix
