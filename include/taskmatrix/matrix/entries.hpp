#pragma once
/// \file entries.hpp
/// The entries of the task matrix (conditions, postures, motions, tasks) and what every entry
/// carries: where it came from, how it was written, and what it refers to by name.

#include <taskmatrix/condition/condition.hpp>
#include <taskmatrix/core/posture.hpp>
#include <taskmatrix/motion/trajectory_set.hpp>
#include <taskmatrix/task/task.hpp>

#include <memory>
#include <string>
#include <vector>

namespace taskmatrix {

/// Where an entry came from, for messages: a file and line, or code.
struct Origin {
  std::string file;  ///< the matrix file, or empty for C++
  int line = 0;      ///< 1-based line, 0 when unknown
  /// `file:line`, or "C++".
  std::string describe() const {
    return file.empty() ? std::string("C++") : file + (line > 0 ? ":" + std::to_string(line) : "");
  }
};

/// The declarative form of an entry, as it was written (an XML element, its attributes and
/// children, in order), kept so the matrix can be written back. Empty for entries made in C++.
struct Definition {
  std::string element;                                          ///< `postural`, `pcanned`, `macro`, ...
  std::vector<std::pair<std::string, std::string>> attributes;  ///< in order
  std::vector<Definition> children;                             ///< in order
  /// The value of `name`, or nullptr.
  const std::string* attribute(std::string_view name) const noexcept {
    for (const auto& [key, value] : attributes)
      if (key == name) return &value;
    return nullptr;
  }
  /// Equality, for round-trip tests.
  friend bool operator==(const Definition& a, const Definition& b) {
    return a.element == b.element && a.attributes == b.attributes && a.children == b.children;
  }
};

/// What an entry refers to by name.
struct Reference {
  /// The kinds of entry.
  enum class Kind { condition, posture, motion, task };
  Kind kind = Kind::task;  ///< what it names
  std::string name;        ///< its name
};

/// The word for a reference kind in messages.
inline const char* reference_name(Reference::Kind kind) noexcept {
  switch (kind) {
    case Reference::Kind::condition:
      return "condition";
    case Reference::Kind::posture:
      return "posture";
    case Reference::Kind::motion:
      return "trajectory set";
    case Reference::Kind::task:
      return "task";
  }
  return "?";
}

/// Bookkeeping shared by every entry.
struct EntryInfo {
  Origin origin;                                 ///< where it was defined
  std::vector<Reference> uses;                   ///< what it refers to
  std::shared_ptr<const Definition> definition;  ///< how it was written (null: made in C++)
};

/// A condition entry.
template <class R>
struct ConditionEntry {
  Condition<R> condition;  ///< the condition (its name is the entry's name)
  EntryInfo info;          ///< origin, references, definition
  bool applicable = true;  ///< false: it is about something this robot lacks (set from the condition)
  std::string why_not;     ///< why it is not applicable; empty when it is
};

/// A posture entry (named by its file, `wave-posture.xml`, as tasks refer to it).
template <class R>
struct PostureEntry {
  std::shared_ptr<const Posture<R>> posture;  ///< the posture
  EntryInfo info;                             ///< origin, references, definition
};

/// A motion (trajectory set) entry, named by its file (`wave.xml`).
template <class R>
struct MotionEntry {
  std::shared_ptr<const TrajectorySet<R>> motion;  ///< the trajectory set
  EntryInfo info;                                  ///< origin, references, definition
};

/// A task entry: a task program or a macro task.
template <class R>
struct TaskEntry {
  std::shared_ptr<const Task<R>> task;  ///< the task (its name is the entry's name)
  std::string kind;                     ///< what it does; variants share it (default: the name)
  EntryInfo info;                       ///< origin, references, definition
  bool applicable = true;               ///< false: it cannot run on this robot (its task is a NotApplicableTask)
  std::string why_not;                  ///< why it is not applicable; empty when it is
};

}  // namespace taskmatrix
