#pragma once
/// \file run_table.hpp
/// The execution manager's slot bookkeeping: the fixed table of slots its runs live in (sized
/// once, so the tick never allocates), the live list of running slots in admission order, which
/// slot holds each chain, and the chains top-level runs hold. Granting and releasing chains,
/// resolving a request inside a macro task's reservation and finding slots are here; what runs
/// do is ExecutionManager's.

#include <taskmatrix/core/chain_table.hpp>
#include <taskmatrix/core/fixed_string.hpp>
#include <taskmatrix/exec/detail/status_board.hpp>
#include <taskmatrix/exec/execution_log.hpp>
#include <taskmatrix/exec/manager_options.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/task/task.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace taskmatrix::detail::manager {

// Where a slot stands: empty, holding a running run, or holding one that ended and awaits service.
enum class Phase : std::uint8_t { free, running, ended };

// One run in the manager, in its slot.
template <class R>
struct Slot {
  TaskId id = 0;
  Phase phase = Phase::free;
  TaskStatus status = TaskStatus::unknown;
  std::shared_ptr<const Task<R>> task;
  std::unique_ptr<TaskRun<R>> run;
  MacroRun<R>* macro = nullptr;  // the run, when it is a machine
  std::optional<GuardedCommand<R>> guard;
  ChainSet granted;        // what it holds (a machine: its reservation)
  ChainSet children_held;  // a machine: what its running states hold
  std::array<ChainId, max_request_terms> resolved{};
  int parent = -1;  // the machine it is a state of
  int state = -1;   // which state
  double started = 0, ended = 0;
  FixedString<64> name;  // for the log: `machine/state` or the task's name
  FixedString<192> reason;
  Outbox outbox;
  int priority = 0;            // its own (a state: its state's, else its machine's)
  int stop_request = 0;        // 1 preempt, 2 force-quit (set between ticks)
  bool in_service = false;     // its service() is running on a planning worker: not stepped, stopped or freed
  bool stop_deferred = false;  // ended while in service: stop() when the job is back
};

// A request not admitted yet: posted, queued, or a state its machine asked for.
template <class R>
struct Pending {
  TaskId id;
  std::shared_ptr<const Task<R>> task;
  Parameters parameters;
  RequestOptions options;
  double since;
  std::shared_ptr<std::promise<Admission>> answer{};  // request() from another thread waits on it
};

// Requests posted from any thread, under a mutex only post() and service() take.
template <class R>
class Inbox {
public:
  // Hands `pending` in.
  void push(Pending<R> pending) {
    std::lock_guard<std::mutex> lock(mutex_);
    items_.push_back(std::move(pending));
  }
  // Everything handed in so far, oldest first.
  std::deque<Pending<R>> take() {
    std::deque<Pending<R>> taken;
    std::lock_guard<std::mutex> lock(mutex_);
    taken.swap(items_);
    return taken;
  }
  // True when `id` waits here.
  bool contains(TaskId id) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& pending : items_)
      if (pending.id == id) return true;
    return false;
  }
  // True when nothing waits.
  bool empty() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return items_.empty();
  }

private:
  mutable std::mutex mutex_;
  std::deque<Pending<R>> items_;
};

// Stop requests (preempt, force-quit) handed to the tick from other threads, lock-free: a fixed
// set of cells, each empty (0) or holding an id and a kind; the tick empties them.
class StopRequests {
public:
  static constexpr std::size_t capacity = 64;  // requests waiting at once
  // Queues stopping `id` as `kind` (1 preempt, 2 force-quit); false when every cell is taken.
  bool push(TaskId id, int kind) noexcept {
    const std::uint64_t value = (id << 2) | static_cast<std::uint64_t>(kind);
    for (auto& cell : cells_) {
      std::uint64_t empty = 0;
      if (cell.compare_exchange_strong(empty, value, std::memory_order_acq_rel)) {
        pending_.fetch_add(1, std::memory_order_release);
        return true;
      }
    }
    return false;
  }
  // Calls `f(id, kind)` for each queued request and empties its cell. Allocation-free.
  template <class F>
  void drain(F&& f) noexcept {
    if (pending_.load(std::memory_order_acquire) <= 0) return;
    for (auto& cell : cells_)
      if (const std::uint64_t value = cell.exchange(0, std::memory_order_acq_rel); value != 0) {
        pending_.fetch_sub(1, std::memory_order_relaxed);
        f(value >> 2, static_cast<int>(value & 3));
      }
  }

private:
  std::array<std::atomic<std::uint64_t>, capacity> cells_{};
  std::atomic<int> pending_{0};
};

// How a freed run ended, for status(), reason() and outputs().
struct Record {
  TaskStatus status;
  std::string reason;
  Parameters outputs;
};

// The outcomes of freed runs and refused requests, the newest `capacity` kept (a bounded ring:
// a robot that runs for months does not grow): older ids answer unknown.
class History {
public:
  explicit History(std::size_t capacity) : capacity_(capacity == 0 ? 1 : capacity) {}
  // Keeps `record` for `id`, forgetting the oldest beyond the capacity.
  void remember(TaskId id, Record record) {
    const auto [it, fresh] = records_.insert_or_assign(id, std::move(record));
    (void)it;
    if (fresh) order_.push_back(id);
    while (order_.size() > capacity_) {
      records_.erase(order_.front());
      order_.pop_front();
    }
  }
  // The record of `id`, or null when it never ended or was forgotten.
  const Record* find(TaskId id) const {
    const auto it = records_.find(id);
    return it == records_.end() ? nullptr : &it->second;
  }
  // Records kept.
  std::size_t size() const noexcept { return records_.size(); }

private:
  std::size_t capacity_;
  std::unordered_map<TaskId, Record> records_;
  std::deque<TaskId> order_;  // oldest first
};

// Chains resolved for a request: the resolution, and inside a machine the chains it wanted outside
// the reservation (`struck`) and whether the choice finally fell inside.
struct Grant {
  ChainResolution resolution;
  ChainSet struck;
  bool inside = false;
};

// The slots, the live list, the chain owners and the history of ended runs, and the queries on
// them that ExecutionManager (which derives from it) makes public. On the control thread (the one
// that ticks; before the first tick or service(), any thread) a query reads the slots themselves;
// on any other thread it reads the StatusBoard the control thread published last, which is at
// most one tick behind.
template <class R>
class RunTable {
public:
  /// Why run `id` ended, failed or was refused (empty otherwise). From any thread.
  std::string reason(TaskId id) const {
    if (!on_control_thread()) {
      std::lock_guard<std::mutex> lock(board_.mutex());
      if (const BoardEntry<R>* entry = board_.find(id)) return entry->reason.str();
      const Record* record = history_.find(id);
      return record ? record->reason : std::string();
    }
    if (const Slot<R>* slot = find(id)) return slot->reason.str();
    const Record* record = history_.find(id);
    return record ? record->reason : std::string();
  }
  /// The outputs of run `id` (a macro task: its states' outputs, the last finished last); none
  /// while a planning worker is serving it. From another thread than the control thread, only
  /// once the run has been freed (the service() after it ended); none before.
  Parameters outputs(TaskId id) const {
    if (!on_control_thread()) {
      std::lock_guard<std::mutex> lock(board_.mutex());
      const Record* record = history_.find(id);
      return record ? record->outputs : Parameters{};
    }
    if (const Slot<R>* slot = find(id)) {
      if (slot->in_service) return {};
      Parameters out = slot->run->outputs();
      if (slot->macro) {  // states that ended since the last service() have not been handed over yet
        std::vector<const Slot<R>*> states;
        for (const auto& s : slots_)
          if (s.phase == Phase::ended && s.parent >= 0 && &slots_[static_cast<std::size_t>(s.parent)] == slot &&
              (s.status == TaskStatus::completed || s.status == TaskStatus::recovered))
            states.push_back(&s);
        std::sort(states.begin(), states.end(), [](const Slot<R>* a, const Slot<R>* b) { return a->ended < b->ended; });
        for (const Slot<R>* s : states)
          for (const auto& [name, value] : s->run->outputs().entries()) out.set(name, value);
      }
      return out;
    }
    const Record* record = history_.find(id);
    return record ? record->outputs : Parameters{};
  }

  /// The chains held by top-level runs (macro tasks hold their whole reservation). From any thread.
  ChainSet chains_in_use() const {
    if (on_control_thread()) return in_use_;
    std::lock_guard<std::mutex> lock(board_.mutex());
    return board_.in_use();
  }
  /// The innermost run holding `chain`, or 0. From any thread.
  TaskId holder(ChainId chain) const {
    if (!on_control_thread()) {
      std::lock_guard<std::mutex> lock(board_.mutex());
      return board_.owner(chain);
    }
    const int slot = owner_[chain];
    return slot < 0 ? 0 : slots_[static_cast<std::size_t>(slot)].id;
  }
  /// Calls `f(id, task name, granted chains, parent id)` for every running run. From any thread
  /// (on another, `f` is called on a copy, outside the lock: it may call the manager).
  template <class F>
  void for_each_running(F&& f) const {
    if (!on_control_thread()) {
      std::vector<BoardEntry<R>> running;
      {
        std::lock_guard<std::mutex> lock(board_.mutex());
        for (const auto& entry : board_.entries())
          if (entry.id != 0 && entry.status == TaskStatus::running) running.push_back(entry);
      }
      for (const auto& entry : running) f(entry.id, entry.task->name(), entry.granted, entry.parent);
      return;
    }
    for (const auto& slot : slots_)
      if (slot.phase == Phase::running)
        f(slot.id, slot.task->name(), slot.granted,
          slot.parent < 0 ? 0 : slots_[static_cast<std::size_t>(slot.parent)].id);
  }
  /// Runs alive (running or awaiting service). From any thread.
  std::size_t running() const {
    std::size_t n = 0;
    if (!on_control_thread()) {
      std::lock_guard<std::mutex> lock(board_.mutex());
      for (const auto& entry : board_.entries()) n += entry.id != 0 && entry.status == TaskStatus::running ? 1 : 0;
      return n;
    }
    for (const auto& slot : slots_) n += slot.phase == Phase::running ? 1 : 0;
    return n;
  }

  /// Makes the calling thread the control thread: the one whose queries read the slots and whose
  /// preempt() acts at once. tick() and service() claim it too; call this when handing a manager
  /// from one thread to another with neither running (ControlLoop does, on start and stop).
  void claim_control_thread() noexcept { control_thread_.store(std::this_thread::get_id(), std::memory_order_relaxed); }

protected:
  RunTable(std::size_t capacity, std::size_t history)
      : slots_(capacity), live_(slots_.size(), -1), history_(history), board_(slots_.size()) {
    owner_.fill(-1);
  }

  // Keeps how run or request `id` ended (under the board's lock: other threads read the history).
  void remember(TaskId id, TaskStatus status, const std::string& reason, Parameters outputs = {}) {
    Record record{status, reason, std::move(outputs)};
    std::lock_guard<std::mutex> lock(board_.mutex());
    history_.remember(id, std::move(record));
  }

  // True on the control thread, or when no thread has claimed it yet.
  bool on_control_thread() const noexcept {
    const std::thread::id control = control_thread_.load(std::memory_order_relaxed);
    return control == std::thread::id() || control == std::this_thread::get_id();
  }

  // The tick's publication, when a run ended in it: statuses, reasons and chains, with try_lock
  // (a reader holding the lock leaves it for later). Allocation-free; never waits.
  void publish_endings() noexcept {
    if (!board_stale_ || !board_.mutex().try_lock()) return;
    for (std::size_t i = 0; i < slots_.size(); ++i) board_.update_ending(i, slots_[i]);
    board_.update_chains(in_use_, owner_ids());
    board_.mutex().unlock();
    board_stale_ = false;
  }
  // service()'s and request()'s publication: everything, under the lock.
  template <class Queue>
  void publish_all(const Queue& queue) {
    std::lock_guard<std::mutex> lock(board_.mutex());
    for (std::size_t i = 0; i < slots_.size(); ++i) board_.update(i, slots_[i], parent_id(slots_[i]));
    board_.update_chains(in_use_, owner_ids());
    board_.update_queue(queue);
    board_stale_ = false;
  }
  // The id holding each chain (0: free).
  std::array<TaskId, max_chains> owner_ids() const noexcept {
    std::array<TaskId, max_chains> ids{};
    for (int c = 0; c < max_chains; ++c)
      ids[static_cast<std::size_t>(c)] = owner_[static_cast<std::size_t>(c)] < 0
                                             ? 0
                                             : slots_[static_cast<std::size_t>(owner_[static_cast<std::size_t>(c)])].id;
    return ids;
  }

  // The slot at `index`.
  Slot<R>& at(int index) noexcept { return slots_[static_cast<std::size_t>(index)]; }

  // The id of the machine a slot's run is a state of, or 0.
  TaskId parent_id(const Slot<R>& slot) const noexcept {
    return slot.parent < 0 ? 0 : slots_[static_cast<std::size_t>(slot.parent)].id;
  }

  // The chains `chains` asks for, at top level (parent < 0) from those free beside `reserved`, or
  // inside machine `parent`'s reservation: chains outside it are taken by whoever holds them, and a
  // candidate outside it is struck off until the choice falls inside.
  Grant resolve_chains(const ChainTable& table, const ChainRequest& chains, int parent, ChainSet reserved) const {
    Grant grant;
    if (parent < 0) {
      grant.resolution = table.resolve(chains, in_use_ | reserved);
      return grant;
    }
    const Slot<R>& machine = slots_[static_cast<std::size_t>(parent)];
    ChainSet blocked = (in_use_ - machine.granted) | machine.children_held;
    for (int attempt = 0; attempt < max_chains && !grant.inside; ++attempt) {
      grant.resolution = table.resolve(chains, blocked);
      if (!grant.resolution) break;
      grant.inside = machine.granted.contains(grant.resolution.granted);
      grant.struck |= grant.resolution.granted - machine.granted;
      blocked |= grant.struck;
    }
    return grant;
  }

  // Gives slot `index` (just filled, running) its chains: it joins the live list and owns them;
  // top level, they are in use; inside a machine, the machine's states hold them.
  void grant_chains(int index, ChainSet granted) noexcept {
    Slot<R>& slot = at(index);
    live_[live_count_++] = index;  // a free slot existed, so the live list has room
    if (slot.parent < 0)
      in_use_ |= granted;
    else
      slots_[static_cast<std::size_t>(slot.parent)].children_held |= granted;
    granted.for_each([&](ChainId c) { owner_[c] = index; });
  }

  // Takes slot `index`'s chains back: each goes to its machine when the machine still runs and
  // reserved it, else it is free.
  void release(int index) noexcept {
    Slot<R>& slot = at(index);
    if (slot.parent < 0)
      in_use_ -= slot.granted;
    else
      slots_[static_cast<std::size_t>(slot.parent)].children_held -= slot.granted;
    slot.granted.for_each([&](ChainId chain) {
      if (owner_[chain] == index) {
        const int parent = slot.parent;
        owner_[chain] = parent >= 0 && slots_[static_cast<std::size_t>(parent)].phase == Phase::running &&
                                slots_[static_cast<std::size_t>(parent)].granted.contains(chain)
                            ? parent
                            : -1;
      }
    });
  }

  // Drops the runs that ended from the live list (order kept). Allocation-free.
  void compact_live() noexcept {
    std::size_t kept = 0;
    for (std::size_t k = 0; k < live_count_; ++k)
      if (slots_[static_cast<std::size_t>(live_[k])].phase == Phase::running) live_[kept++] = live_[k];
    live_count_ = kept;
  }

  // preempt() and force_quit(): on the control thread (the one that last ticked or serviced), at
  // once, false when `id` is not running; from another thread queued for the next tick, false
  // when `id` was never issued (0, or not below `issued`) or the queue is full. Lock-free.
  bool stop_from_any_thread(TaskId id, int kind, TaskId issued) noexcept {
    if (std::this_thread::get_id() == control_thread_.load(std::memory_order_relaxed)) return request_stop(id, kind);
    return id != 0 && id < issued && stops_.push(id, kind);
  }
  // The tick's and service()'s part: this is the control thread; the stops other threads asked
  // for are applied. Allocation-free.
  void take_stops() noexcept {
    control_thread_.store(std::this_thread::get_id(), std::memory_order_relaxed);
    stops_.drain([this](TaskId id, int kind) { request_stop(id, kind); });
  }

  // Asks running run `id` to stop at the next tick (1 preempt, 2 force-quit); false when it is not running.
  bool request_stop(TaskId id, int kind) noexcept {
    for (auto& slot : slots_)
      if (slot.id == id && slot.phase == Phase::running) {
        slot.stop_request = kind;
        return true;
      }
    return false;
  }

  // The slot of run `id` (running or ended), or nullptr.
  const Slot<R>* find(TaskId id) const noexcept {
    for (const auto& slot : slots_)
      if (slot.id == id && slot.phase != Phase::free) return &slot;
    return nullptr;
  }

  // A free slot's index, or -1.
  int free_slot() const noexcept {
    for (std::size_t i = 0; i < slots_.size(); ++i)
      if (slots_[i].phase == Phase::free) return static_cast<int>(i);
    return -1;
  }

  // `task 'name' (#id)` of the innermost run holding `chain`, or empty.
  std::string holder_name(ChainId chain) const {
    const int slot = owner_[chain];
    if (slot < 0) return {};
    const Slot<R>& s = slots_[static_cast<std::size_t>(slot)];
    return "task '" + s.name.str() + "' (#" + std::to_string(s.id) + ")";
  }

  std::vector<Slot<R>> slots_;
  std::vector<int> live_;  // indices of the running slots, admission order, first live_count_
  std::size_t live_count_ = 0;
  std::array<int, max_chains> owner_{};  // the innermost slot holding each chain, or -1
  ChainSet in_use_;                      // what top-level runs hold
  History history_;                      // how freed runs and refused requests ended (written under board_'s lock)
  StatusBoard<R> board_;                 // what other threads read
  bool board_stale_ = false;             // a run ended since the last publication
  StopRequests stops_;                   // from other threads, for the tick
  std::atomic<std::thread::id> control_thread_{};
};

}  // namespace taskmatrix::detail::manager
