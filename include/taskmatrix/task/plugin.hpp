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
///
/// A library is inspected before it is loaded: it must be a regular file (core/file_access.hpp),
/// inside the allowed folders when the caller confines it, an ELF shared object for this machine
/// (read with libelf), and its dynamic symbol table must define `taskmatrix_plugin` and the
/// versioned marker `taskmatrix_plugin_abi_v<N>` that TASKMATRIX_PLUGIN defines. Anything else is
/// refused without dlopen, so none of its code (its constructors) runs. Link TaskMatrix::plugin
/// (libelf, libdl) to call PluginLibrary::open; TaskMatrix::io brings it.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/file_access.hpp>
#include <taskmatrix/runtime_robot.hpp>
#include <taskmatrix/task/task.hpp>

#include <dlfcn.h>
#include <gelf.h>
#include <libelf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

/// The plugin interface version; a plugin built against another is refused.
#define TASKMATRIX_PLUGIN_ABI_VERSION 1u
/// The symbol TASKMATRIX_PLUGIN defines beside the entry point, naming the ABI version (keep it
/// in step with TASKMATRIX_PLUGIN_ABI_VERSION): found in the library's ELF dynamic symbol table
/// before it is loaded.
#define TASKMATRIX_PLUGIN_ABI_MARKER taskmatrix_plugin_abi_v1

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

namespace detail {

/// The ELF machine of this program (0: unknown here, not checked before loading).
constexpr int host_elf_machine() noexcept {
#if defined(__x86_64__)
  return EM_X86_64;
#elif defined(__aarch64__)
  return EM_AARCH64;
#elif defined(__i386__)
  return EM_386;
#elif defined(__arm__)
  return EM_ARM;
#elif defined(__riscv)
  return EM_RISCV;
#elif defined(__powerpc64__)
  return EM_PPC64;
#elif defined(__s390x__)
  return EM_S390;
#else
  return 0;
#endif
}

/// An Elf handle, ended when it goes.
struct ElfHandle {
  Elf* elf;  ///< the handle (may be null)
  ~ElfHandle() {
    if (elf) elf_end(elf);
  }
};

/// The defined dynamic symbols of the open ELF file `fd` whose names start with `prefix`.
/// Throws LoadError (at `path`) when it is not an ELF shared object for this machine.
inline std::vector<std::string> plugin_symbols(const std::string& path, int fd, const std::string& prefix) {
  auto refuse = [&](const std::string& why) -> LoadError {
    return LoadError(path, 0, "",
                     "not a TaskMatrix plugin: " + why +
                         "; it was not loaded. Name a shared library built with TASKMATRIX_PLUGIN for this machine");
  };
  if (elf_version(EV_CURRENT) == EV_NONE) throw refuse("libelf cannot be initialised");
  const ElfHandle handle{elf_begin(fd, ELF_C_READ, nullptr)};
  if (!handle.elf || elf_kind(handle.elf) != ELF_K_ELF) throw refuse("it is not an ELF file");
  GElf_Ehdr header;
  if (!gelf_getehdr(handle.elf, &header)) throw refuse("its ELF header cannot be read");
  if (gelf_getclass(handle.elf) != (sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32))
    throw refuse(std::string("it is a ") + (sizeof(void*) == 8 ? "32" : "64") + "-bit ELF file, this program is " +
                 (sizeof(void*) == 8 ? "64" : "32") + "-bit");
  const unsigned char data = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ ? ELFDATA2LSB : ELFDATA2MSB;
  if (header.e_ident[EI_DATA] != data) throw refuse("its byte order is not this machine's");
  if (host_elf_machine() != 0 && header.e_machine != host_elf_machine())
    throw refuse("it is built for another machine (ELF machine " + std::to_string(header.e_machine) + ", this is " +
                 std::to_string(host_elf_machine()) + ")");
  if (header.e_type != ET_DYN) throw refuse("it is an ELF file but not a shared library");
  std::vector<std::string> names;
  bool table = false;
  for (Elf_Scn* section = elf_nextscn(handle.elf, nullptr); section; section = elf_nextscn(handle.elf, section)) {
    GElf_Shdr section_header;
    if (!gelf_getshdr(section, &section_header) || section_header.sh_type != SHT_DYNSYM) continue;
    table = true;
    Elf_Data* symbols = elf_getdata(section, nullptr);
    if (!symbols || section_header.sh_entsize == 0) throw refuse("its dynamic symbol table cannot be read");
    const std::size_t count = section_header.sh_size / section_header.sh_entsize;
    for (std::size_t i = 0; i < count; ++i) {
      GElf_Sym symbol;
      if (!gelf_getsym(symbols, static_cast<int>(i), &symbol)) throw refuse("its dynamic symbol table cannot be read");
      if (symbol.st_shndx == SHN_UNDEF) continue;  // used, not defined, by the library
      const int binding = GELF_ST_BIND(symbol.st_info);
      if (binding != STB_GLOBAL && binding != STB_WEAK) continue;
      const char* name = elf_strptr(handle.elf, section_header.sh_link, symbol.st_name);
      if (name && std::strncmp(name, prefix.c_str(), prefix.size()) == 0) names.emplace_back(name);
    }
  }
  if (!table) throw refuse("it has no dynamic symbol table");
  return names;
}

}  // namespace detail

/// A loaded plugin library; it stays loaded while anything made from it lives.
class PluginLibrary {
public:
  /// Loads `path`; throws LoadError for a missing file or one that is not a regular file, one
  /// that is not an ELF shared object for this machine, a missing entry point or ABI marker (all
  /// refused before the library is loaded: none of its code runs), an unloadable library, or a
  /// plugin built for another ABI version or compiler. With a confining `folders`, a library
  /// outside them is refused too (ConfinementError), also before it is touched.
  static std::shared_ptr<const PluginLibrary> open(const std::string& path, const Confinement& folders = {}) {
    std::string real;
    {
      FileLimits limits;
      limits.max_bytes = std::size_t{1} << 30;  // a library with its debug information: large, but a file
      const OpenFile file = [&] {
        try {
          return open_regular_file(path, limits, folders);
        } catch (const ConfinementError&) {
          throw;
        } catch (const LoadError& error) {
          throw LoadError(path, 0, "", "cannot load the plugin: " + error.message());
        }
      }();
      const std::string entry = "taskmatrix_plugin";
      const auto names = detail::plugin_symbols(path, file.fd.get(), entry);
      const auto has = [&](const std::string& name) {
        return std::find(names.begin(), names.end(), name) != names.end();
      };
      if (!has(entry))
        throw LoadError(path, 0, "",
                        "not a TaskMatrix plugin: it has no 'taskmatrix_plugin' entry point (define one with "
                        "TASKMATRIX_PLUGIN); it was not loaded");
      const std::string marker = entry + "_abi_v";
      const std::string ours = marker + std::to_string(TASKMATRIX_PLUGIN_ABI_VERSION);
      if (!has(ours)) {
        std::string theirs;
        for (const auto& name : names)
          if (name.compare(0, marker.size(), marker) == 0) theirs = name.substr(marker.size());
        throw LoadError(
            path, 0, "",
            (theirs.empty() ? std::string("the plugin has no ABI version marker ('") + ours +
                                  "'): it was built without TASKMATRIX_PLUGIN, or against an older TaskMatrix"
                            : "the plugin was built for TaskMatrix plugin ABI version " + theirs) +
                "; this program expects version " + std::to_string(TASKMATRIX_PLUGIN_ABI_VERSION) +
                ": rebuild it (it was not loaded)");
      }
      real = file.real_path.empty() ? path : file.real_path;  // what was inspected, not a name that may change
    }
    void* handle = ::dlopen(real.c_str(), RTLD_NOW | RTLD_LOCAL);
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
  extern "C" __attribute__((visibility("default"))) void TASKMATRIX_PLUGIN_ABI_MARKER() {}                      \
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
