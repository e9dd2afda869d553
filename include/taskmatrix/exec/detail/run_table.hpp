#pragma once
/// \file run_table.hpp
/// The execution manager's slot bookkeeping: the fixed table of slots its runs live in (sized
/// once, so the tick never allocates), the live list of running slots in admission order, which
/// slot holds each chain, and the chains top-level runs hold. Granting and releasing chains,
/// resolving a request inside a macro task's reservation and finding slots are here; what runs
/// do is ExecutionManager's.

#include <taskmatrix/core/chain_table.hpp>
#include <taskmatrix/core/fixed_string.hpp>
#include <taskmatrix/exec/execution_log.hpp>
#include <taskmatrix/exec/manager_options.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/task/task.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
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
  int stop_request = 0;  // 1 preempt, 2 force-quit (set between ticks)
};

// A request not admitted yet: posted, queued, or a state its machine asked for.
template <class R>
struct Pending {
  TaskId id;
  std::shared_ptr<const Task<R>> task;
  Parameters parameters;
  RequestOptions options;
  double since;
};

// How a freed run ended, for status(), reason() and outputs().
struct Record {
  TaskStatus status;
  std::string reason;
  Parameters outputs;
};

// Chains resolved for a request: the resolution, and inside a machine the chains it wanted outside
// the reservation (`struck`) and whether the choice finally fell inside.
struct Grant {
  ChainResolution resolution;
  ChainSet struck;
  bool inside = false;
};

// The slots, the live list and the chain owners. ExecutionManager derives from it.
template <class R>
class RunTable {
protected:
  explicit RunTable(std::size_t capacity) : slots_(capacity), live_(slots_.size(), -1) { owner_.fill(-1); }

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
};

}  // namespace taskmatrix::detail::manager
