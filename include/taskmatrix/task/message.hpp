#pragma once
/// \file message.hpp
/// Messages tasks send to tell the world what they are doing (paper IV): task-complete,
/// planning-started, goal-achieved, task-failed, force-quit and user messages. Fixed size, posted
/// into a fixed-capacity outbox: no allocation in the tick.

#include <taskmatrix/core/fixed_string.hpp>

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace taskmatrix {

/// The kinds of message.
enum class MessageKind { task_complete, planning_started, goal_achieved, task_failed, force_quit, user };

/// The standard messages' names, as transitions and matrix files write them: usable wherever a
/// message word is taken (`.on("wave", messages::task_complete)`). Each is NUL-terminated.
namespace messages {
/// A task did what it was asked to do (and ended).
inline constexpr std::string_view task_complete = "task-complete";
/// A task has started planning its motion.
inline constexpr std::string_view planning_started = "planning-started";
/// A recurrent task reached its goal (and goes on running).
inline constexpr std::string_view goal_achieved = "goal-achieved";
/// A task could not do what it was asked to do (and ended).
inline constexpr std::string_view task_failed = "task-failed";
/// A task was stopped from outside (and ended).
inline constexpr std::string_view force_quit = "force-quit";
}  // namespace messages

/// The name of a message kind as written in the matrix file (`task-complete`; `user` for users').
inline const char* message_name(MessageKind kind) noexcept {
  switch (kind) {
    case MessageKind::task_complete:
      return messages::task_complete.data();
    case MessageKind::planning_started:
      return messages::planning_started.data();
    case MessageKind::goal_achieved:
      return messages::goal_achieved.data();
    case MessageKind::task_failed:
      return messages::task_failed.data();
    case MessageKind::force_quit:
      return messages::force_quit.data();
    case MessageKind::user:
      return "user";
  }
  return "?";
}

/// The standard kind called `name` (`task-complete`, ...), or nothing for any other word (a user
/// message's name, `user` included).
inline std::optional<MessageKind> standard_message_kind(std::string_view name) noexcept {
  for (auto kind : {MessageKind::task_complete, MessageKind::planning_started, MessageKind::goal_achieved,
                    MessageKind::task_failed, MessageKind::force_quit})
    if (name == message_name(kind)) return kind;
  return std::nullopt;
}

/// One message.
struct Message {
  MessageKind kind = MessageKind::user;  ///< what it says
  FixedString<32> name;                  ///< the user message's name (empty for the standard kinds)
  FixedString<160> detail;               ///< a reason or note (task-failed carries the reason)
  double time = 0;                       ///< when it was sent, s
};

/// Where a run posts its messages during one step; the caller drains it.
class Outbox {
public:
  /// Most messages one step may post.
  static constexpr std::size_t capacity = 16;
  /// Posts `message`; false (and counted as dropped) when the outbox is full.
  bool post(const Message& message) noexcept {
    if (size_ == capacity) {
      ++dropped_;
      return false;
    }
    messages_[size_++] = message;
    return true;
  }
  /// Posts a message of `kind` at `time` with an optional detail.
  bool post(MessageKind kind, double time, std::string_view detail = {}) noexcept {
    Message message;
    message.kind = kind;
    message.time = time;
    message.detail.assign(detail);
    return post(message);
  }
  /// Messages posted since the last clear().
  const Message* begin() const noexcept { return messages_.data(); }
  /// End of the posted messages.
  const Message* end() const noexcept { return messages_.data() + size_; }
  /// Number posted.
  std::size_t size() const noexcept { return size_; }
  /// Messages that did not fit.
  std::size_t dropped() const noexcept { return dropped_; }
  /// Empties it (and forgets what was dropped).
  void clear() noexcept {
    size_ = 0;
    dropped_ = 0;
  }

private:
  std::array<Message, capacity> messages_{};
  std::size_t size_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace taskmatrix
