#pragma once
/// \file transition.hpp
/// A macro task's transitions: on a message (MessagePattern) from a state or the machine's start,
/// if the guard holds (a muParser expression or a C++ GuardFunction), execute or terminate a
/// state. Made by MacroBuilder (mdm/macro_task.hpp), which resolves the names to indices.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/mdm/guard_variables.hpp>
#include <taskmatrix/task/message.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace taskmatrix {

/// The name transitions use for the machine's own start (`on_start()`).
inline constexpr const char* macro_start_state = "start";

/// A message a transition listens for: a standard kind, or a user message by name.
struct MessagePattern {
  MessageKind kind = MessageKind::task_complete;  ///< the kind
  std::string name;                               ///< for user messages: the name
  /// Parses `task-complete`, `goal-achieved`, ... (the names in `messages::`); any other word is a
  /// user message of that name.
  static MessagePattern parse(std::string_view word) {
    if (const auto kind = standard_message_kind(word)) return {*kind, {}};
    if (word.empty()) throw ModelError("a transition needs a message to listen for (task-complete, task-failed, ...)");
    return {MessageKind::user, std::string(word)};
  }
  /// True when `message` matches.
  bool matches(const Message& message) const noexcept {
    return message.kind == kind && (kind != MessageKind::user || message.name == name);
  }
  /// The pattern as written.
  std::string text() const { return kind == MessageKind::user ? name : message_name(kind); }
};

/// A transition as dispatch reads it (MacroTask::dispatch_from): what it listens for and what it
/// does, 16 bytes, the transitions from one state contiguous, so a message touches a cache line or
/// two instead of the declared transitions' strings.
struct CompiledTransition {
  MessageKind kind = MessageKind::task_complete;  ///< what it listens for (a user message: check its name too)
  bool execute = true;                            ///< start (true) or terminate the target
  bool guarded = false;                           ///< it has a guard (string or C++): evaluate it first
  int target = -1;                                ///< the state acted on
  int index = -1;                                 ///< its index in MacroTask::transitions() (its guard, its name)
};

/// The transitions from one state listening for one kind of message, as dispatch reads them
/// (MacroTask::dispatch_cell): the span [begin, begin + count) of MacroTask's compiled table, with
/// what its first transition does copied in, so that the usual message (one plain transition, or
/// none) reads one 16-byte cell and nothing that depends on it.
struct DispatchCell {
  std::uint32_t begin = 0;   ///< where the span starts in the compiled table
  std::uint32_t count = 0;   ///< how many transitions it holds (0: none)
  std::int32_t target = -1;  ///< the first transition's target
  bool execute = true;       ///< the first transition starts (true) or terminates its target
  bool plain = false;        ///< the first needs no check: no guard, not a user message (whose name is checked)
};
static_assert(sizeof(DispatchCell) == 16, "a dispatch cell is 16 bytes: four to a cache line");

/// One transition: on `message` from `from` (a state, or the start), if its guard holds (the
/// expression `guard`, or the C++ `function`; neither: always), execute or terminate `target`.
struct Transition {
  std::string from;                               ///< state name, or `start`
  MessagePattern message;                         ///< what it listens for
  bool execute = true;                            ///< true: start `target`; false: terminate it
  std::string target;                             ///< the state acted on
  std::string guard;                              ///< muParser expression; empty means always (or the C++ guard)
  int from_index = -1;                            ///< resolved: -1 for the start
  int target_index = -1;                          ///< resolved
  std::shared_ptr<const GuardFunction> function;  ///< the C++ guard (when(callable)), or null

  /// True when the guard is C++ (when(callable)): it has no text and cannot be written to a file.
  bool guard_is_callable() const noexcept { return function != nullptr; }
  /// True when the transition has a guard of either kind.
  bool has_guard() const noexcept { return function != nullptr || !guard.empty(); }
};

}  // namespace taskmatrix
