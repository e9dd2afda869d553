#pragma once
/// \file plugin.hpp
/// Tasks and conditions from dynamic libraries (the paper's `library="grasp.so"`). A plugin is
/// compiled once, against the run-time robot view (RuntimeRobot: dynamic sizes), so one binary
/// serves every robot: the host presents its compile-time robot through that view
/// (to_runtime_model) and PluginTask<R> converts state and commands at the boundary, into buffers
/// sized once, so a plugin run's step allocates nothing the host's would not.
///
/// The entry point is one C symbol, `taskmatrix_plugin`, returning a PluginDescriptor. The
/// descriptor carries an ABI version and the compiler that built it: the interface passes C++
/// objects, so host and plugin must agree on both, and the loader refuses the plugin when they
/// do not. Write a plugin with TASKMATRIX_PLUGIN (see examples/ and docs/writing-a-task.md).

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/runtime_robot.hpp>
#include <taskmatrix/task/task.hpp>

#include <dlfcn.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

/// The plugin interface version; a plugin built against another is refused.
#define TASKMATRIX_PLUGIN_ABI_VERSION 1u

namespace taskmatrix {

/// What a plugin library offers. Returned by its `taskmatrix_plugin` function.
struct PluginDescriptor {
  std::uint32_t abi_version;                                       ///< TASKMATRIX_PLUGIN_ABI_VERSION when it was built
  const char* compiler;                                            ///< the compiler's __VERSION__ when it was built
  const char* name;                                                ///< the library's name, for messages
  const char* const* task_names;                                   ///< the tasks it provides
  std::size_t task_count;                                          ///< how many
  Task<RuntimeRobot>* (*create_task)(const char* name);            ///< a new task (owned by the caller), or null
  const char* const* condition_names;                              ///< the conditions it provides
  std::size_t condition_count;                                     ///< how many
  Condition<RuntimeRobot>* (*create_condition)(const char* name);  ///< a new condition (owned by the caller), or null
};

/// The run-time view of a compile-time robot: the same tables with dynamic sizes.
template <class R>
RobotModel<RuntimeRobot> to_runtime_model(const RobotModel<R>& model) {
  RobotModel<RuntimeRobot> view;
  view.name = model.name;
  view.description = model.description;
  view.joint_names = model.joint_names;
  view.joint_of_index = model.joint_of_index;
  view.lower = model.lower.template cast<double>();
  view.upper = model.upper.template cast<double>();
  view.max_velocity = model.max_velocity.template cast<double>();
  view.max_acceleration = model.max_acceleration.template cast<double>();
  view.max_effort = model.max_effort.template cast<double>();
  view.chains = model.chains;
  view.mirror = model.mirror;
  view.base = model.base;
  return view;
}

/// A loaded plugin library; it stays loaded while anything made from it lives.
class PluginLibrary {
public:
  /// Loads `path`; throws LoadError for a missing or unloadable file, a missing entry point, or
  /// a plugin built for another ABI version or compiler.
  static std::shared_ptr<const PluginLibrary> open(const std::string& path) {
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) throw LoadError(path, 0, "", std::string("cannot load the plugin: ") + ::dlerror());
    std::shared_ptr<const PluginLibrary> library(new PluginLibrary(path, handle));
    ::dlerror();
    void* symbol = ::dlsym(handle, "taskmatrix_plugin");
    if (!symbol)
      throw LoadError(
          path, 0, "",
          "not a TaskMatrix plugin: it has no 'taskmatrix_plugin' entry point (define one with TASKMATRIX_PLUGIN)");
    using Entry = const PluginDescriptor* (*)();
    Entry entry = nullptr;
    static_assert(sizeof(entry) == sizeof(symbol), "function and object pointers differ in size");
    std::memcpy(&entry, &symbol, sizeof(entry));
    const PluginDescriptor* descriptor = entry();
    if (!descriptor) throw LoadError(path, 0, "", "the plugin's entry point returned nothing");
    if (descriptor->abi_version != TASKMATRIX_PLUGIN_ABI_VERSION)
      throw LoadError(path, 0, "",
                      "the plugin was built for TaskMatrix plugin ABI version " +
                          std::to_string(descriptor->abi_version) + "; this program expects version " +
                          std::to_string(TASKMATRIX_PLUGIN_ABI_VERSION) + ": rebuild it");
    if (!descriptor->compiler || std::strcmp(descriptor->compiler, __VERSION__) != 0)
      throw LoadError(path, 0, "",
                      std::string("the plugin was built by compiler '") +
                          (descriptor->compiler ? descriptor->compiler : "?") + "', this program by '" + __VERSION__ +
                          "': C++ objects cross the boundary, rebuild it with the same one");
    const_cast<PluginLibrary*>(library.get())->descriptor_ = descriptor;
    return library;
  }

  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;
  ~PluginLibrary() {
    if (handle_) ::dlclose(handle_);
  }

  /// The file it came from.
  const std::string& path() const noexcept { return path_; }
  /// What it offers.
  const PluginDescriptor& descriptor() const noexcept { return *descriptor_; }
  /// The names of its tasks.
  std::vector<std::string> task_names() const {
    return std::vector<std::string>(descriptor_->task_names, descriptor_->task_names + descriptor_->task_count);
  }
  /// The names of its conditions.
  std::vector<std::string> condition_names() const {
    return std::vector<std::string>(descriptor_->condition_names,
                                    descriptor_->condition_names + descriptor_->condition_count);
  }

private:
  PluginLibrary(std::string path, void* handle) : path_(std::move(path)), handle_(handle) {}
  std::string path_;
  void* handle_ = nullptr;
  const PluginDescriptor* descriptor_ = nullptr;
};

namespace detail {
template <class R>
class PluginRun final : public TaskRun<R> {
public:
  PluginRun(std::shared_ptr<const PluginLibrary> library, std::shared_ptr<const RobotModel<RuntimeRobot>> view,
            std::unique_ptr<TaskRun<RuntimeRobot>> inner)
      : library_(std::move(library)), view_(std::move(view)), inner_(std::move(inner)), state_(*view_) {
    command_.position = view_->constant(0);
    command_.velocity = view_->constant(0);
    command_.acceleration = view_->constant(0);
  }

  StepResult start(TaskContext<R>& context, Outbox& outbox) override {
    copy_state(context.robot);
    guard_ = std::make_unique<GuardedCommand<RuntimeRobot>>(*view_, context.granted);
    context_ = std::make_unique<TaskContext<RuntimeRobot>>(TaskContext<RuntimeRobot>{
        *view_, state_, context.world, context.time, context.step, context.granted, context.resolved});
    const StepResult result = inner_->start(*context_, outbox);
    this->outputs_ = inner_->outputs();
    return result;
  }

  StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox& outbox) override {
    copy_state(context.robot);
    context_->time = context.time;
    const double unset = std::numeric_limits<double>::quiet_NaN();
    command_.position.setConstant(unset);
    command_.velocity.setZero();
    command_.acceleration.setZero();
    command_.base_velocity = BaseVelocity{unset, unset, unset};
    guard_->bind(command_);
    const int violations_before = guard_->violations();
    const StepResult result = inner_->step(*context_, *guard_, outbox);
    if (guard_->violations() > violations_before)
      command.set(guard_->first_violation(), 0.0);  // the host's guard records it
    for (int joint = 0; joint < view_->dof(); ++joint)
      if (!std::isnan(command_.position(joint)))
        command.set(joint, command_.position(joint), command_.velocity(joint), command_.acceleration(joint));
    if (!std::isnan(command_.base_velocity.turn)) command.set_base(command_.base_velocity);
    return result;
  }

  void stop() override { inner_->stop(); }

private:
  void copy_state(const RobotState<R>& robot) {
    state_.position = robot.position.template cast<double>();  // sizes match: no allocation
    state_.velocity = robot.velocity.template cast<double>();
    state_.acceleration = robot.acceleration.template cast<double>();
    state_.base = robot.base;
    state_.base_velocity = robot.base_velocity;
  }

  std::shared_ptr<const PluginLibrary> library_;  // first: the plugin's code outlives the run made by it
  std::shared_ptr<const RobotModel<RuntimeRobot>> view_;
  std::unique_ptr<TaskRun<RuntimeRobot>> inner_;
  RobotState<RuntimeRobot> state_;
  RobotCommand<RuntimeRobot> command_;
  std::unique_ptr<GuardedCommand<RuntimeRobot>> guard_;
  std::unique_ptr<TaskContext<RuntimeRobot>> context_;
};
}  // namespace detail

/// A plugin's task presented as a Task<R>: same name, chains and parameters.
template <class R>
class PluginTask final : public Task<R> {
public:
  /// Task `name` from `library`, for robot `model`. Throws ModelError when the library has no such task.
  PluginTask(std::shared_ptr<const PluginLibrary> library, const std::string& name, const RobotModel<R>& model)
      : PluginTask(library, create(*library, name), model) {}

  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>&, const Parameters& parameters) const override {
    return std::make_unique<detail::PluginRun<R>>(library_, view_, inner_->instantiate(*view_, parameters));
  }

  /// The plugin library it comes from.
  const PluginLibrary& library() const noexcept { return *library_; }

private:
  PluginTask(std::shared_ptr<const PluginLibrary> library, Task<RuntimeRobot>* inner, const RobotModel<R>& model)
      : Task<R>(inner->name(), inner->task_class(), inner->chains(), inner->schema()),
        library_(std::move(library)),
        inner_(inner),
        view_(std::make_shared<const RobotModel<RuntimeRobot>>(to_runtime_model(model))) {
    for (const auto& tag : inner_->tags()) this->tag(tag);
  }
  static Task<RuntimeRobot>* create(const PluginLibrary& library, const std::string& name) {
    Task<RuntimeRobot>* task = library.descriptor().create_task(name.c_str());
    if (!task) throw ModelError("plugin '" + library.path() + "' has no task '" + name + "'");
    return task;
  }
  std::shared_ptr<const PluginLibrary>
      library_;  // declared first: destroyed last, after the task's code has run its destructor
  std::unique_ptr<Task<RuntimeRobot>> inner_;
  std::shared_ptr<const RobotModel<RuntimeRobot>> view_;
};

/// A plugin's condition as a Condition<R>. Evaluating it converts the robot state into the
/// run-time view (which allocates): use it as a precondition, not in the tick.
template <class R>
Condition<R> plugin_condition(std::shared_ptr<const PluginLibrary> library, const std::string& name,
                              const RobotModel<R>& model) {
  std::shared_ptr<Condition<RuntimeRobot>> inner(library->descriptor().create_condition(name.c_str()));
  if (!inner) throw ModelError("plugin '" + library->path() + "' has no condition '" + name + "'");
  auto view = std::make_shared<const RobotModel<RuntimeRobot>>(to_runtime_model(model));
  return make_condition<R>(name, [library, inner, view](const ConditionContext<R>& context, std::string* why) {
    RobotState<RuntimeRobot> state(*view);
    state.position = context.robot.position.template cast<double>();
    state.velocity = context.robot.velocity.template cast<double>();
    state.acceleration = context.robot.acceleration.template cast<double>();
    state.base = context.robot.base;
    const ConditionContext<RuntimeRobot> converted{*view, state, context.world, context.chains_in_use, context.owners};
    if (!why) return inner->holds(converted);
    const auto report = inner->explain(converted);
    *why = report.reason;
    return report.holds;
  });
}

}  // namespace taskmatrix

/// Defines a plugin's entry point. `tasks` and `conditions` are arrays of names; `create_task` and
/// `create_condition` make one by name (return nullptr for an unknown one).
#define TASKMATRIX_PLUGIN(plugin_name, tasks, create_task_function, conditions, create_condition_function)      \
  extern "C" __attribute__((visibility("default"))) const ::taskmatrix::PluginDescriptor* taskmatrix_plugin() { \
    static const ::taskmatrix::PluginDescriptor descriptor{TASKMATRIX_PLUGIN_ABI_VERSION,                       \
                                                           __VERSION__,                                         \
                                                           plugin_name,                                         \
                                                           tasks,                                               \
                                                           sizeof(tasks) / sizeof(tasks[0]),                    \
                                                           create_task_function,                                \
                                                           conditions,                                          \
                                                           sizeof(conditions) / sizeof(conditions[0]),          \
                                                           create_condition_function};                          \
    return &descriptor;                                                                                         \
  }
