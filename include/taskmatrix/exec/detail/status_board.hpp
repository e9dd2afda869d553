#pragma once
/// \file status_board.hpp
/// What threads other than the control thread read of the execution manager: for every slot its
/// run's id, status, parent, chains, task and reason; the chains in use and who holds each; the
/// ids waiting in the queue. The control thread publishes it: at the end of a tick() in which a
/// run ended, with try_lock only (when a reader holds the lock the tick leaves it for the next
/// tick or service(): the tick never waits), and at the end of every service() and request(),
/// under the lock. Readers copy what they need under the lock. The history of freed runs is
/// guarded by the same lock (RunTable::remember takes it).

#include <taskmatrix/core/chain_set.hpp>
#include <taskmatrix/core/fixed_string.hpp>
#include <taskmatrix/exec/execution_log.hpp>
#include <taskmatrix/task/task.hpp>

#include <array>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

namespace taskmatrix::detail::manager {

// One slot as other threads see it.
template <class R>
struct BoardEntry {
  TaskId id = 0;                            // 0: the slot is free
  TaskStatus status = TaskStatus::unknown;  // running, or how it ended (until it is freed)
  TaskId parent = 0;                        // the machine it is a state of, or 0
  ChainSet granted;
  std::shared_ptr<const Task<R>> task;
  FixedString<192> reason;
};

// The published copy (see the file's comment).
template <class R>
class StatusBoard {
public:
  explicit StatusBoard(std::size_t slots) : entries_(slots) { owners_.fill(0); }

  // The lock readers, the control thread's full publication and RunTable::remember take.
  std::mutex& mutex() const noexcept { return mutex_; }

  // The control thread, in the tick (lock held): what a tick may change of slot `index` (its
  // status and reason, when it ended). Allocation-free.
  template <class Slot>
  void update_ending(std::size_t index, const Slot& slot) noexcept {
    BoardEntry<R>& entry = entries_[index];
    if (entry.id != slot.id || entry.status == slot.status) return;
    entry.status = slot.status;
    entry.reason = slot.reason;
  }
  // The control thread, between ticks (lock held): everything about slot `index`.
  template <class Slot>
  void update(std::size_t index, const Slot& slot, TaskId parent) {
    BoardEntry<R>& entry = entries_[index];
    if (slot.id == 0) {
      if (entry.id != 0) entry = BoardEntry<R>{};
      return;
    }
    entry.id = slot.id;
    entry.status = slot.status;
    entry.parent = parent;
    entry.granted = slot.granted;
    if (entry.task != slot.task) entry.task = slot.task;
    entry.reason = slot.reason;
  }
  // The control thread (lock held): the chains in use and their holders' ids. Allocation-free.
  void update_chains(ChainSet in_use, const std::array<TaskId, max_chains>& owners) noexcept {
    in_use_ = in_use;
    owners_ = owners;
  }
  // The control thread, between ticks (lock held): the queue's ids.
  template <class Queue>
  void update_queue(const Queue& queue) {
    queued_.clear();
    for (const auto& pending : queue) queued_.push_back(pending.id);
  }

  // Readers (lock held): the entry of `id`, or null.
  const BoardEntry<R>* find(TaskId id) const noexcept {
    if (id == 0) return nullptr;
    for (const auto& entry : entries_)
      if (entry.id == id) return &entry;
    return nullptr;
  }
  // Readers (lock held): true when `id` waits in the queue.
  bool is_queued(TaskId id) const noexcept {
    for (TaskId q : queued_)
      if (q == id) return true;
    return false;
  }
  const std::vector<BoardEntry<R>>& entries() const noexcept { return entries_; }
  std::size_t queued() const noexcept { return queued_.size(); }
  ChainSet in_use() const noexcept { return in_use_; }
  TaskId owner(ChainId chain) const noexcept { return owners_[chain]; }

private:
  mutable std::mutex mutex_;
  std::vector<BoardEntry<R>> entries_;  // one per slot, sized once
  std::vector<TaskId> queued_;
  ChainSet in_use_;
  std::array<TaskId, max_chains> owners_{};
};

}  // namespace taskmatrix::detail::manager
