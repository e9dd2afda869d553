#pragma once
/// \file execution_log.hpp
/// The execution manager's log (paper IV): who was requested, queued, admitted or refused, which
/// chains each run was granted, every message sent, and how and when each run ended. Fixed-size
/// entries in a ring allocated once, so the tick writes to it without allocating. The timeline
/// picture, the demos' traces and the tests read it.

#include <taskmatrix/core/chain_set.hpp>
#include <taskmatrix/core/fixed_string.hpp>
#include <taskmatrix/task/message.hpp>

#include <cstdint>
#include <ostream>
#include <vector>

namespace taskmatrix {

/// A run's identity in one execution manager (0: none). Never reused.
using TaskId = std::uint64_t;

/// How a run ended, or where a request stands.
enum class TaskStatus : std::uint8_t {
  unknown,     ///< no such request
  queued,      ///< waiting for its chains or preconditions
  running,     ///< admitted and running
  completed,   ///< ended successfully
  failed,      ///< ended by its own failure, a failed incondition or a command outside its chains
  preempted,   ///< ended by preempt()
  force_quit,  ///< ended by force_quit(), by its macro task, or because its macro task ended
  refused,     ///< never admitted
  timed_out,   ///< queued, and its timeout passed before it could be admitted
  recovered,   ///< a macro task that ended through a recovery path (a final state marked
               ///< recovered): the job was not done, the failure was caught; the reason names it
};

/// The word for `status` in traces (`force-quit`).
inline const char* status_name(TaskStatus status) noexcept {
  switch (status) {
    case TaskStatus::unknown:
      return "unknown";
    case TaskStatus::queued:
      return "queued";
    case TaskStatus::running:
      return "running";
    case TaskStatus::completed:
      return "completed";
    case TaskStatus::failed:
      return "failed";
    case TaskStatus::preempted:
      return "preempted";
    case TaskStatus::force_quit:
      return "force-quit";
    case TaskStatus::refused:
      return "refused";
    case TaskStatus::timed_out:
      return "timed-out";
    case TaskStatus::recovered:
      return "recovered";
  }
  return "?";
}

/// True for the statuses a run ends with.
inline bool ended(TaskStatus status) noexcept {
  return status != TaskStatus::queued && status != TaskStatus::running && status != TaskStatus::unknown;
}

/// What a log entry records.
enum class LogEvent : std::uint8_t {
  queued,     ///< a request waits (detail: why it cannot run yet)
  refused,    ///< a request was refused (detail: which condition or chain, held by whom)
  admitted,   ///< a run was admitted (chains: what it was granted)
  message,    ///< a run sent a message (message, detail)
  ended,      ///< a run ended (status, detail: the reason)
  preempted,  ///< a run lost chains to a higher-priority request (chains: those; detail: by whom)
};

/// The word for `event` in traces.
inline const char* event_name(LogEvent event) noexcept {
  switch (event) {
    case LogEvent::queued:
      return "queued";
    case LogEvent::refused:
      return "refused";
    case LogEvent::admitted:
      return "admitted";
    case LogEvent::message:
      return "message";
    case LogEvent::ended:
      return "ended";
    case LogEvent::preempted:
      return "preempted";
  }
  return "?";
}

/// One entry. Plain data of fixed size.
struct LogEntry {
  double time = 0;                          ///< manager time, s
  LogEvent event = LogEvent::message;       ///< what happened
  TaskId task = 0;                          ///< the run (or request) concerned
  TaskId parent = 0;                        ///< the macro task it runs in, or 0
  FixedString<64> name;                     ///< the task's name (`macro/state` inside a macro task)
  ChainSet chains;                          ///< admitted: granted; ended: released
  MessageKind message = MessageKind::user;  ///< for message entries
  FixedString<32> message_name;             ///< the user message's name
  TaskStatus status = TaskStatus::unknown;  ///< for ended entries
  FixedString<160> detail;                  ///< reason, note
};

/// A ring of log entries, allocated once. When full, the oldest entries are overwritten (and
/// counted in overwritten()).
class ExecutionLog {
public:
  /// A log keeping the last `capacity` entries.
  explicit ExecutionLog(std::size_t capacity = 8192) : entries_(capacity == 0 ? 1 : capacity) {}

  /// Appends an entry; allocation-free.
  LogEntry& append() noexcept {
    LogEntry& entry = entries_[(first_ + size_) % entries_.size()];
    if (size_ < entries_.size())
      ++size_;
    else {
      first_ = (first_ + 1) % entries_.size();
      ++overwritten_;
    }
    entry = LogEntry{};
    return entry;
  }
  /// Number of entries kept.
  std::size_t size() const noexcept { return size_; }
  /// The i-th kept entry, oldest first.
  const LogEntry& operator[](std::size_t i) const noexcept { return entries_[(first_ + i) % entries_.size()]; }
  /// Entries lost to the ring's capacity.
  std::size_t overwritten() const noexcept { return overwritten_; }
  /// Calls `f(entry)` for every kept entry, oldest first.
  template <class F>
  void for_each(F&& f) const {
    for (std::size_t i = 0; i < size_; ++i) f((*this)[i]);
  }
  /// Forgets every entry.
  void clear() noexcept { first_ = size_ = 0; }

private:
  std::vector<LogEntry> entries_;
  std::size_t first_ = 0, size_ = 0, overwritten_ = 0;
};

/// Writes `entry` as one readable trace line: `  12.340 s  #3 grasp  ended failed: ...`.
inline std::ostream& write_trace_line(std::ostream& out, const LogEntry& entry) {
  char time[32];
  std::snprintf(time, sizeof time, "%8.3f s", entry.time);
  out << time << "  #" << entry.task << ' ' << entry.name.view() << "  " << event_name(entry.event);
  switch (entry.event) {
    case LogEvent::message:
      out << ' ' << (entry.message == MessageKind::user ? entry.message_name.c_str() : message_name(entry.message));
      break;
    case LogEvent::ended:
      out << ' ' << status_name(entry.status);
      break;
    default:
      break;
  }
  if (!entry.detail.empty()) out << ": " << entry.detail.view();
  return out << '\n';
}

}  // namespace taskmatrix
