#pragma once
/// \file task_class_names.hpp
/// The words for task classes, as matrix files name their elements and queries take them
/// (`pcanned`, `acanned`, `postural`, `procedural`, `macro`): for programs that read or print a
/// class (the `taskmatrix` program, the Python module).

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/task/task.hpp>

#include <string>
#include <string_view>

namespace taskmatrix {

/// The word for `task_class` (`pcanned` for canned_periodic, ...).
inline const char* task_class_name(TaskClass task_class) noexcept {
  switch (task_class) {
    case TaskClass::canned_periodic:
      return "pcanned";
    case TaskClass::canned_aperiodic:
      return "acanned";
    case TaskClass::postural:
      return "postural";
    case TaskClass::procedural:
      return "procedural";
    case TaskClass::macro:
      return "macro";
  }
  return "?";
}

/// The class named `word` (also `periodic` and `aperiodic` for the canned ones); ModelError naming
/// the words otherwise.
inline TaskClass parse_task_class(std::string_view word) {
  if (word == "pcanned" || word == "periodic") return TaskClass::canned_periodic;
  if (word == "acanned" || word == "aperiodic") return TaskClass::canned_aperiodic;
  if (word == "postural") return TaskClass::postural;
  if (word == "procedural") return TaskClass::procedural;
  if (word == "macro") return TaskClass::macro;
  throw ModelError("unknown task class '" + std::string(word) +
                   "': use pcanned, acanned, postural, procedural or macro");
}

}  // namespace taskmatrix
