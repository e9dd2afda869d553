#pragma once
/// \file matrix_entries.hpp
/// What one load knows of the entries it reads: where each is, how far it is resolved, what it
/// became, and why it may not apply on this robot (Needs, decided by matrix_applicability.hpp).

#include <taskmatrix/condition/condition.hpp>
#include <taskmatrix/matrix/entries.hpp>
#include <taskmatrix/task/task.hpp>

#include <pugixml.hpp>

#include <algorithm>
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace taskmatrix::io::detail {

/// A file named by an entry that the robot's folder does not have. It fails the load, unless the
/// entry turns out not applicable on this robot for a part it lacks.
struct Unsupplied {
  pugi::xml_node node;  ///< where the file is named
  std::string message;  ///< the load error, when it is not excused
  std::string reason;   ///< the reason the entry does not apply, when it is
};

/// A condition an entry uses that is not applicable on this robot.
struct ConditionNeed {
  std::string reason;              ///< why, as the entry's reason says it
  bool tentative = false;          ///< only because a file is not supplied: refused when a task that applies uses it
  std::vector<std::size_t> roots;  ///< the conditions of this load whose files are not supplied, that it comes from
};

/// Why an entry cannot apply on this robot, gathered while it is built (all empty: it applies).
struct Needs {
  std::vector<std::string> parts;         ///< standard parts the robot lacks (and files for them)
  std::vector<std::string> skills;        ///< skills the robot can have none of
  std::vector<std::string> states;        ///< a macro task's states that are not applicable
  std::vector<ConditionNeed> conditions;  ///< conditions it uses that are not applicable
  std::vector<Unsupplied> unsupplied;     ///< files the robot does not supply
  /// Not applicable for what it is itself (not only for the conditions it uses).
  bool own() const noexcept { return !parts.empty() || !skills.empty() || !states.empty(); }
};

/// A condition element of this load.
template <class R>
struct ConditionItem {
  pugi::xml_node node;                    ///< its element
  std::string name;                       ///< its name
  int mark = 0;                           ///< 1: being resolved, 2: done
  int depth = 0;                          ///< levels: 1, or one more than the deepest condition it combines
  std::optional<Condition<R>> condition;  ///< what it became
  EntryInfo info;                         ///< its origin, definition and uses
  Needs needs;                            ///< why it may not apply here
  std::vector<std::size_t> roots;         ///< see ConditionNeed::roots (itself, when its own file is not supplied)
  bool used = false;                      ///< a task of this load uses it
};

/// A task element of this load.
template <class R>
struct TaskItem {
  pugi::xml_node node;                  ///< its element
  std::string name;                     ///< its name
  int mark = 0;                         ///< 1: being built, 2: done
  int depth = 0;                        ///< levels: 1, or one more than its states' deepest task
  std::shared_ptr<const Task<R>> task;  ///< what it became
  std::string kind;                     ///< its kind (default: its name)
  EntryInfo info;                       ///< its origin, definition and uses
  Needs needs;                          ///< why it may not apply here
};

/// The conditions and tasks of one load, in file order, and where each is by name.
template <class R>
struct LoadEntries {
  std::vector<ConditionItem<R>> conditions;            ///< in file order
  std::map<std::string, std::size_t> condition_index;  ///< name -> index in `conditions`
  std::vector<TaskItem<R>> tasks;                      ///< in file order
  std::map<std::string, std::size_t> task_index;       ///< name -> index in `tasks`
};

/// What every task element says besides its own attributes, read before the element's builder
/// runs: its pre- and inconditions (resolved) and its tags.
template <class R>
struct TaskCommon {
  std::vector<Condition<R>> pre;   ///< `preconditions`
  std::vector<Condition<R>> in;    ///< `inconditions`
  std::vector<Effect<R>> effects;  ///< its `<effect>` children
  std::vector<std::string> tags;   ///< `tags`
  int priority = 0;                ///< `priority`: its requests' priority when they give none
};

/// The loader of one document into one edit (detail/matrix_loader.hpp), which the element
/// builders are given: it resolves the references they make.
template <class R>
class MatrixLoader;

/// Records that an entry uses `name` (once).
inline void use(std::vector<Reference>& uses, Reference::Kind kind, const std::string& name) {
  if (std::none_of(uses.begin(), uses.end(), [&](const Reference& r) { return r.kind == kind && r.name == name; }))
    uses.push_back({kind, name});
}

}  // namespace taskmatrix::io::detail
