#pragma once
/// \file matrix_tasks.hpp
/// The builders of the task elements `postural`, `pcanned`, `acanned` and `procedural` (rows of
/// MatrixElements<R>::tasks(); `macro` is detail/matrix_macro.hpp): each makes the task of one
/// element, after the loader has checked its attributes and read what every task says
/// (TaskCommon), and finishes it the same way (declared parameters, chains, conditions, tags).

#include <taskmatrix/io/detail/matrix_entries.hpp>
#include <taskmatrix/io/detail/matrix_reader.hpp>
#include <taskmatrix/io/detail/unavailable_skills.hpp>
#include <taskmatrix/io/detail/word_lists.hpp>
#include <taskmatrix/io/matrix_applicability.hpp>
#include <taskmatrix/io/matrix_context.hpp>
#include <taskmatrix/io/parameter_text.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/matrix/not_applicable.hpp>
#include <taskmatrix/task/canned.hpp>
#include <taskmatrix/task/plugin.hpp>
#include <taskmatrix/task/postural.hpp>

#include <memory>
#include <string>
#include <utility>

namespace taskmatrix::io::detail {

/// A task presented under another name (a plugin's task named by the element).
template <class R>
class RenamedTask final : public Task<R> {
public:
  /// `inner` called `name`, with its tags and conditions.
  RenamedTask(std::string name, std::shared_ptr<const Task<R>> inner)
      : Task<R>(std::move(name), inner->task_class(), inner->chains(), inner->schema()), inner_(std::move(inner)) {
    this->adopt_declarations(*inner_);
  }
  /// The inner task's request.
  ChainRequest chain_request(const RobotModel<R>& model) const override { return inner_->chain_request(model); }
  /// A run of the inner task.
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& parameters) const override {
    return inner_->instantiate(model, parameters);
  }

private:
  std::shared_ptr<const Task<R>> inner_;
};

/// Declared `parameters` must agree with the implementation's schema.
template <class R>
void check_declared(const ElementReader& reader, const pugi::xml_node& node, const Task<R>& task) {
  const auto parsed = reader.parameters(node);
  if (!parsed) return;
  const ParameterSchema& declared = *parsed;
  std::string takes = schema_text(task.schema());
  if (takes.empty()) takes = "none";
  for (const auto& spec : declared.specs()) {
    const ParameterSpec* real = task.schema().find(spec.name);
    if (!real)
      reader.fail(node, "parameters: the task has no parameter '" + spec.name + "' (it takes " + takes +
                            "): remove it or correct its name");
    if (real->type != spec.type)
      reader.fail(node, "parameters: '" + spec.name + "' is declared " + type_name(spec.type) +
                            " but the task takes it as " + type_name(real->type) + ": write " + spec.name + "=" +
                            type_name(real->type));
  }
}

/// `task`, made by an element's builder, checked (declared parameters, chains) and given the
/// conditions and tags every task element may have.
template <class R>
std::shared_ptr<const Task<R>> finish_task(MatrixLoader<R>& loader, TaskItem<R>& item, std::shared_ptr<Task<R>> task,
                                           const TaskCommon<R>& common) {
  check_declared(loader.reader(), item.node, *task);
  loader.rules().check_chains(item.node, *task, item.needs);
  for (const auto& c : common.pre) task->require(c);
  for (const auto& c : common.in) task->maintain(c);
  for (const auto& e : common.effects) task->effect(e.condition, e.value);
  for (const auto& t : common.tags) task->tag(t);
  task->priority(common.priority);
  return task;
}

/// `<postural>`: a PosturalTask driving `kinematic-chain` to `posture` with the planner.
template <class R>
std::shared_ptr<const Task<R>> build_postural_task(MatrixLoader<R>& loader, TaskItem<R>& item,
                                                   const TaskCommon<R>& common) {
  const pugi::xml_node& node = item.node;
  const ElementReader& reader = loader.reader();
  reader.no_children(node);
  const std::string chains =
      reader.required(node, "kinematic-chain", "the chains it moves (kinematic-chain=\"singlearm\")");
  const PostureTolerance t = loader.tolerance(node);
  Posture<R> target = loader.target_posture(node, item.info.uses, item.needs);
  const MatrixContext<R>& context = loader.context();
  std::shared_ptr<MotionPlanningSkill<R>> planner = context.planner;
  if (!planner) {
    if (context.planner_unavailable.empty())
      reader.fail(node, "postural task '" + item.name +
                            "' needs a motion-planning skill: set MatrixContext::planner before loading");
    const std::string why =
        "needs a motion-planning skill, and " + loader.model().name + " can have none: " + context.planner_unavailable;
    Applicability<R>::note(item.needs.skills, why);
    planner = std::make_shared<UnavailablePlanner<R>>(why);
  }
  std::shared_ptr<Task<R>> task = std::make_shared<PosturalTask<R>>(item.name, chains, std::move(target), planner, t);
  return finish_task(loader, item, std::move(task), common);
}

/// `<pcanned>` (`periodic`) and `<acanned>`: a CannedTask playing `trajectory-set`.
template <class R, bool periodic>
std::shared_ptr<const Task<R>> build_canned_task(MatrixLoader<R>& loader, TaskItem<R>& item,
                                                 const TaskCommon<R>& common) {
  const pugi::xml_node& node = item.node;
  const ElementReader& reader = loader.reader();
  reader.no_children(node);
  const std::string file = reader.required(node, "trajectory-set", "the motion it plays (trajectory-set=\"wave.xml\")");
  const auto played = loader.motion(node, file, item.info.uses, item.needs);
  std::shared_ptr<Task<R>> task = std::make_shared<CannedTask<R>>(item.name, played, periodic,
                                                                  reader.optional(node, "kinematic-chain").value_or(""),
                                                                  loader.context().inverse_dynamics);
  return finish_task(loader, item, std::move(task), common);
}

/// What the factory of a `<procedural>` element is given: its attributes, and the loader's
/// reading of the robot's files for it.
template <class R>
ProceduralSpec<R> procedural_spec(MatrixLoader<R>& loader, TaskItem<R>& item) {
  const pugi::xml_node& node = item.node;
  const ElementReader& reader = loader.reader();
  ProceduralSpec<R> spec;
  spec.name = item.name;
  spec.library = reader.required(node, "library", "the library that implements it (library=\"grasp.so\")");
  spec.chains = reader.optional(node, "kinematic-chain").value_or("");
  if (auto declared = reader.parameters(node)) spec.parameters = std::move(*declared);
  if (const auto text = reader.optional(node, "procedural-parameters"))
    for (const auto& word : words_of(*text)) {
      const auto equals = word.find('=');
      if (equals == std::string::npos || equals == 0)
        reader.fail(node,
                    "procedural-parameters: '" + word + "' must be written key=value (posture=grasp-posture.xml)");
      const std::string key = word.substr(0, equals);
      if (spec.procedural(key)) reader.fail(node, "procedural-parameters: '" + key + "' is given twice");
      spec.procedural_parameters.emplace_back(key, word.substr(equals + 1));
    }
  spec.context = &loader.context();
  spec.origin = reader.origin(node);
  auto& uses = item.info.uses;
  auto& needs = item.needs;
  MatrixLoader<R>* files = &loader;
  spec.posture = [files, node, &uses, &needs](const std::string& file) {
    return files->posture(node, file, uses, needs);
  };
  spec.motion = [files, node, &uses, &needs](const std::string& file) {
    return files->motion(node, file, uses, needs);
  };
  spec.not_applicable = [&needs](const std::string& reason) { Applicability<R>::note(needs.skills, reason); };
  return spec;
}

/// The task of a built-in library's `factory`, which must be called as the element says.
template <class R>
std::shared_ptr<Task<R>> built_in_task(MatrixLoader<R>& loader, TaskItem<R>& item, const ProceduralSpec<R>& spec,
                                       const ProceduralFactory<R>& factory) {
  const pugi::xml_node& node = item.node;
  const ElementReader& reader = loader.reader();
  if (reader.optional(node, "task"))
    reader.fail(node, "attribute 'task' names a task of a plugin file; '" + spec.library + "' is built in: remove it");
  std::shared_ptr<Task<R>> task;
  try {
    task = factory(spec);
  } catch (const LoadError& error) {
    if (error.file() == reader.file()) throw;
    reader.fail(node, error.what());
  } catch (const ModelError&) {
    // A factory may refuse the stand-ins of what this robot lacks: a task already known not to
    // apply (for a part the robot lacks) is then kept by what its element says.
    if (!item.needs.parts.empty())
      return Applicability<R>::placeholder(item.name, TaskClass::procedural, spec.chains, spec.parameters);
    if (!item.needs.unsupplied.empty())
      reader.fail(item.needs.unsupplied.front().node, item.needs.unsupplied.front().message);
    throw;
  }
  if (!task) reader.fail(node, "library '" + spec.library + "' made no task");
  if (task->name() != item.name)
    reader.fail(node,
                "library '" + spec.library + "' made a task called '" + task->name() + "', not '" + item.name + "'");
  return task;
}

/// The task of a plugin file, relative to the matrix file: the one the element's `task` names
/// (default: its name), under the element's name.
template <class R>
std::shared_ptr<Task<R>> plugin_task(MatrixLoader<R>& loader, TaskItem<R>& item, const ProceduralSpec<R>& spec) {
  const pugi::xml_node& node = item.node;
  const ElementReader& reader = loader.reader();
  if (!spec.procedural_parameters.empty())
    reader.fail(node,
                "procedural-parameters are for built-in libraries; a plugin makes its tasks by name only: remove them");
  const std::shared_ptr<const PluginLibrary> library = loader.plugin(node, spec.library);
  const std::string inner = reader.optional(node, "task").value_or(item.name);
  reader.check_name(node, "task", inner);
  std::shared_ptr<Task<R>> task;
  try {
    task = std::make_shared<PluginTask<R>>(library, inner, loader.model());
  } catch (const ModelError& error) {
    reader.fail(node, std::string(error.what()) + " (it has " + listed(library->task_names()) +
                          "): name one with task=\"...\"");
  }
  if (task->name() != item.name) task = std::make_shared<RenamedTask<R>>(item.name, std::move(task));
  return task;
}

/// `<procedural>`: the task of `library`, built in (MatrixContext::procedures) or a plugin file.
template <class R>
std::shared_ptr<const Task<R>> build_procedural_task(MatrixLoader<R>& loader, TaskItem<R>& item,
                                                     const TaskCommon<R>& common) {
  const pugi::xml_node& node = item.node;
  const ElementReader& reader = loader.reader();
  reader.no_children(node);
  const ProceduralSpec<R> spec = procedural_spec(loader, item);
  const auto& procedures = loader.context().procedures;
  const auto factory = procedures.find(spec.library);
  std::shared_ptr<Task<R>> task = factory != procedures.end() ? built_in_task(loader, item, spec, factory->second)
                                                              : plugin_task(loader, item, spec);
  if (const auto chains = reader.optional(node, "kinematic-chain");
      chains && !dynamic_cast<const NotApplicableTask<R>*>(task.get()) && !same_chains(*chains, task->chains()))
    reader.fail(node, "kinematic-chain: library '" + spec.library + "' makes a task on '" + task->chains() +
                          "', not '" + *chains + "': write kinematic-chain=\"" + task->chains() + "\" or leave it out");
  return finish_task(loader, item, std::move(task), common);
}

}  // namespace taskmatrix::io::detail
