// The look-at task as a plugin library: built once, against the run-time robot view, it serves
// every robot. Load it with `load_plugin path/to/look_at_plugin.so`.
#include <taskmatrix/task/plugin.hpp>

#include "look_at.hpp"

#include <string_view>

namespace {
const char* const tasks[] = {"look-at"};
const char* const conditions[] = {"anyone-here"};

taskmatrix::Task<taskmatrix::RuntimeRobot>* create_task(const char* name) {
  return std::string_view(name) == "look-at" ? new taskmatrix::examples::LookAt<taskmatrix::RuntimeRobot>() : nullptr;
}

taskmatrix::Condition<taskmatrix::RuntimeRobot>* create_condition(const char* name) {
  if (std::string_view(name) != "anyone-here") return nullptr;
  return new taskmatrix::Condition<taskmatrix::RuntimeRobot>(taskmatrix::make_condition<taskmatrix::RuntimeRobot>(
      "anyone-here",
      [](const taskmatrix::ConditionContext<taskmatrix::RuntimeRobot>& c) { return !c.world.people.empty(); }));
}
}  // namespace

TASKMATRIX_PLUGIN("look-at-example", tasks, create_task, conditions, create_condition)
