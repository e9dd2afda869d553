// A real plugin: the facing seed task and a `person-present` condition, built once against the
// run-time robot view and loaded by name by tests/task/plugin_test.cpp for every robot.
#include <taskmatrix/task/facing.hpp>
#include <taskmatrix/task/plugin.hpp>

#include <string_view>

namespace {
using taskmatrix::RuntimeRobot;
const char* const tasks[] = {"facing"};
const char* const conditions[] = {"person-present"};

taskmatrix::Task<RuntimeRobot>* create_task(const char* name) {
  if (std::string_view(name) == "facing") return new taskmatrix::FacingTask<RuntimeRobot>();
  return nullptr;
}

taskmatrix::Condition<RuntimeRobot>* create_condition(const char* name) {
  if (std::string_view(name) != "person-present") return nullptr;
  return new taskmatrix::Condition<RuntimeRobot>(taskmatrix::make_condition<RuntimeRobot>(
      "person-present", [](const taskmatrix::ConditionContext<RuntimeRobot>& context, std::string* why) {
        if (!context.world.people.empty()) return true;
        if (why) *why = "'person-present': nobody is in the world";
        return false;
      }));
}
}  // namespace

TASKMATRIX_PLUGIN("seed-facing", tasks, create_task, conditions, create_condition)
