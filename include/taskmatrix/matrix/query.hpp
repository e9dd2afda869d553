#pragma once
/// \file query.hpp
/// TaskQuery, what a query of the matrix selects, and Startable, whether a task can start now.

#include <taskmatrix/core/chain_set.hpp>
#include <taskmatrix/task/parameters.hpp>
#include <taskmatrix/task/task.hpp>

#include <optional>
#include <string>
#include <vector>

namespace taskmatrix {

/// What to select. Every field set narrows the answer; an empty query selects every task.
struct TaskQuery {
  std::optional<std::string> kind;      ///< tasks of this kind
  std::vector<std::string> tags;        ///< tasks carrying every one of these tags
  std::optional<TaskClass> task_class;  ///< tasks of this class
  std::vector<std::string> parameters;  ///< tasks taking every one of these parameters
  std::optional<ParameterType> takes;   ///< tasks taking a parameter of this type (an object reference)
  std::optional<std::string> runs_on;   ///< tasks that can run on this chain (specific or abstract)
  bool include_inapplicable = false;    ///< also tasks that are not applicable on this robot (left out by default)

  /// Tasks of kind `k`.
  TaskQuery& of_kind(std::string k) {
    kind = std::move(k);
    return *this;
  }
  /// Tasks tagged `t` (and any earlier tags).
  TaskQuery& tagged(std::string t) {
    tags.push_back(std::move(t));
    return *this;
  }
  /// Tasks of class `c`.
  TaskQuery& of_class(TaskClass c) {
    task_class = c;
    return *this;
  }
  /// Tasks taking parameter `p` (and any earlier ones).
  TaskQuery& with_parameter(std::string p) {
    parameters.push_back(std::move(p));
    return *this;
  }
  /// Tasks taking a parameter of type `t`.
  TaskQuery& taking(ParameterType t) {
    takes = t;
    return *this;
  }
  /// Tasks that can run on chain `c`.
  TaskQuery& on(std::string c) {
    runs_on = std::move(c);
    return *this;
  }
  /// Also the tasks that are not applicable on this robot (each entry says why).
  TaskQuery& including_inapplicable(bool yes = true) {
    include_inapplicable = yes;
    return *this;
  }
};

/// Whether a task can start now, and why not.
struct Startable {
  bool can_start = false;  ///< its parameters aside, it could be admitted now
  std::string reason;      ///< why not
};

}  // namespace taskmatrix
