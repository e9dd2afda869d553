// taskmatrix.Matrix: the task matrix of one robot, with the standard skills (planning, grasping)
// its built-in tasks use; loading and saving XML, fragments, queries and the entries.
#include "matrix.hpp"

#include <taskmatrix/io/builtin_procedures.hpp>
#include <taskmatrix/io/matrix_writer.hpp>
#include <taskmatrix/matrix/not_applicable.hpp>
#include <taskmatrix/planning/standard_skills.hpp>

#include <sstream>

namespace taskmatrix::python {

Matrix::Matrix(RobotPtr r) : robot(std::move(r)), matrix(robot->model), context(robot->model, robot->resources) {
  planning::use_standard_skills(context, robot->allowed);
  context.missing_parts = io::MissingParts::keep;  // a task for a part the robot lacks is kept, not applicable
  io::add_builtin_procedures(context);
}

namespace {

std::string definition_xml(const Definition& definition) {
  pugi::xml_document document;
  io::detail::write_definition(document, definition);
  std::ostringstream out;
  document.save(out, "  ", pugi::format_default | pugi::format_no_declaration, pugi::encoding_utf8);
  return out.str();
}

// The task an entry stands for (a task kept as not applicable: the task it would be).
const Task<R>& inner_task(const TaskEntry<R>& entry) {
  const auto* kept = dynamic_cast<const NotApplicableTask<R>*>(entry.task.get());
  return kept && kept->inner() ? *kept->inner() : *entry.task;
}

py::list specs_of(const Task<R>& task) {
  py::list out;
  for (const auto& spec : task.schema().specs()) {
    py::dict d;
    d["name"] = spec.name;
    d["type"] = type_name(spec.type);
    d["required"] = !spec.fallback.has_value();
    d["default"] = spec.fallback ? parameter_to_python(*spec.fallback) : py::object(py::none());
    out.append(d);
  }
  return out;
}

std::vector<std::string> condition_names(const std::vector<Condition<R>>& conditions) {
  std::vector<std::string> names;
  for (const auto& c : conditions) names.push_back(c.name());
  return names;
}

TaskQuery query_of(const py::object& kind, const py::object& tag, const py::object& chain, const py::object& parameter,
                   const py::object& takes, const py::object& task_class, bool include_inapplicable) {
  TaskQuery q;
  if (!kind.is_none()) q.of_kind(kind.cast<std::string>());
  if (!tag.is_none()) q.tagged(tag.cast<std::string>());
  if (!chain.is_none()) q.on(chain.cast<std::string>());
  if (!parameter.is_none()) q.with_parameter(parameter.cast<std::string>());
  if (!takes.is_none()) q.taking(ParameterSchema::parse_type(takes.cast<std::string>()));
  if (!task_class.is_none()) q.of_class(parse_task_class(task_class.cast<std::string>()));
  q.including_inapplicable(include_inapplicable);
  return q;
}

}  // namespace

void bind_matrix(py::module_& m) {
  py::class_<TaskHandle>(m, "TaskHandle",
                         "A task program (a matrix entry's task, a macro task built in Python): request it, make it a "
                         "macro task's state, add it to a matrix.")
      .def_property_readonly(
          "name", [](const TaskHandle& t) { return t.task->name(); }, "Its name.")
      .def_property_readonly(
          "task_class", [](const TaskHandle& t) { return task_class_name(t.task->task_class()); },
          "Its class: pcanned, acanned, postural, procedural or macro.")
      .def_property_readonly(
          "chains", [](const TaskHandle& t) { return t.task->chains(); }, "The chains it declares, as written.")
      .def_property_readonly(
          "parameters", [](const TaskHandle& t) { return specs_of(*t.task); },
          "Its parameters: dicts with name, type, required and default.")
      .def_property_readonly(
          "priority", [](const TaskHandle& t) { return t.task->priority(); },
          "The priority its requests have when they give none.")
      .def("__repr__", [](const TaskHandle& t) { return "<TaskHandle " + t.task->name() + ">"; });

  py::class_<Entry>(m, "Entry", "A task in the matrix: the task, its kind, where it was defined, whether it applies.")
      .def_property_readonly(
          "name", [](const Entry& e) { return e.entry->task->name(); }, "The task's name.")
      .def_property_readonly(
          "kind", [](const Entry& e) { return e.entry->kind; }, "What it does; variants share it (default: the name).")
      .def_property_readonly(
          "task_class", [](const Entry& e) { return task_class_name(inner_task(*e.entry).task_class()); },
          "pcanned, acanned, postural, procedural or macro.")
      .def_property_readonly(
          "chains", [](const Entry& e) { return e.entry->task->chains(); }, "The chains it declares, as written.")
      .def_property_readonly(
          "tags", [](const Entry& e) { return inner_task(*e.entry).tags(); }, "Its semantic tags.")
      .def_property_readonly(
          "priority", [](const Entry& e) { return e.entry->task->priority(); },
          "The priority its requests have when they give none.")
      .def_property_readonly(
          "parameters", [](const Entry& e) { return specs_of(inner_task(*e.entry)); },
          "Its parameters: dicts with name, type, required and default.")
      .def_property_readonly(
          "preconditions", [](const Entry& e) { return condition_names(inner_task(*e.entry).preconditions()); },
          "The names of the conditions that must hold to start.")
      .def_property_readonly(
          "inconditions", [](const Entry& e) { return condition_names(inner_task(*e.entry).inconditions()); },
          "The names of the conditions that must keep holding while it runs.")
      .def_property_readonly(
          "applicable", [](const Entry& e) { return e.entry->applicable; },
          "False when the robot lacks a part it needs (why_not says which).")
      .def_property_readonly(
          "why_not", [](const Entry& e) { return e.entry->why_not; }, "Why it is not applicable; empty when it is.")
      .def_property_readonly(
          "file", [](const Entry& e) { return e.entry->info.origin.file; },
          "The matrix file it was defined in; empty for a task made in code.")
      .def_property_readonly(
          "line", [](const Entry& e) { return e.entry->info.origin.line; },
          "The 1-based line of its element, 0 when unknown.")
      .def_property_readonly(
          "definition",
          [](const Entry& e) -> py::object {
            if (!e.entry->info.definition) return py::none();
            return py::str(definition_xml(*e.entry->info.definition));
          },
          "Its XML element as written (as save() writes it), or None for a task made in code.")
      .def_property_readonly(
          "states",
          [](const Entry& e) {
            py::list out;
            if (const auto* macro = dynamic_cast<const MacroTask<R>*>(&inner_task(*e.entry)))
              for (const auto& s : macro->states()) {
                py::dict d;
                d["name"] = s.name;
                d["task"] = s.task->name();
                d["final"] = s.final;
                d["outcome"] = outcome_name(s.outcome);
                out.append(d);
              }
            return out;
          },
          "A macro task's states (dicts with name, task, final and outcome); empty for other tasks.")
      .def_property_readonly(
          "task",
          [](const Entry& e) {
            return TaskHandle{e.entry->task, &e.matrix->robot->model, e.matrix};
          },
          "The task, to request or to use in a macro task.")
      .def("__repr__", [](const Entry& e) {
        return "<Entry " + e.entry->task->name() + " [" + task_class_name(inner_task(*e.entry).task_class()) +
               "] chains '" + e.entry->task->chains() + "'" + (e.entry->applicable ? "" : " (not applicable)") + ">";
      });

  py::class_<Matrix, std::shared_ptr<Matrix>>(
      m, "Matrix",
      "The task matrix of one robot: tasks, conditions, postures and motions, loaded from XML (paper Fig. 2) "
      "or added from code, queried by kind, tag, chain and parameter. Every change makes a new version; a load "
      "that fails changes nothing.")
      .def(py::init<RobotPtr>(), py::arg("robot"),
           "An empty matrix for `robot`, with the standard skills its built-in tasks use (planning checked with "
           "FCL against the robot's geometry, grasping). Tasks for parts the robot lacks load as not applicable.")
      .def_property_readonly(
          "robot", [](const Matrix& x) { return x.robot; }, "The robot.")
      .def_property_readonly(
          "version", [](const Matrix& x) { return x.matrix.version(); },
          "The current version (each load or addition makes a new one).")
      .def(
          "load",
          [](Matrix& x, const std::string& path) {
            io::load_matrix(x.matrix, path, x.context);
            return x.matrix.version();
          },
          py::arg("path"),
          "Loads a matrix file; returns the new version. LoadError (with file, line and element) when the file is "
          "wrong: the matrix is then as it was.")
      .def(
          "add",
          [](Matrix& x, const std::string& xml, const std::string& name) {
            io::load_matrix_string(x.matrix, name, xml, x.context);
            return x.matrix.version();
          },
          py::arg("xml"), py::arg("name") = "python",
          "Adds an XML fragment (a whole <task-matrix> or a <tasks>/<conditions> element); `name` stands for the "
          "file in error messages. Returns the new version; on a LoadError nothing is added.")
      .def(
          "save", [](const Matrix& x, const std::string& path) { io::save_matrix_file(*x.matrix.snapshot(), path); },
          py::arg("path"), "Writes the matrix as XML (entries made in code are listed in a comment, not written).")
      .def(
          "to_xml",
          [](const Matrix& x) {
            std::ostringstream out;
            io::save_matrix(*x.matrix.snapshot(), out);
            return out.str();
          },
          "The matrix as XML text, as save() writes it.")
      .def(
          "add_task",
          [](Matrix& x, const py::object& task, const std::string& kind) {
            check_robot_of(task, x.robot->model, "Matrix.add_task");
            auto t = task_from(task);
            x.matrix.edit([&](MatrixEdit<R>& edit) { edit.add_task(t, kind); });
            return x.matrix.version();
          },
          py::arg("task"), py::arg("kind") = "",
          "Adds a task (a taskmatrix.Task subclass instance, a TaskHandle or a macro task) under `kind` (default: "
          "its name); ModelError when a task of that name is there already.")
      .def(
          "add_condition",
          [](Matrix& x, const py::object& condition) {
            auto c = condition_from(condition);
            x.matrix.edit([&](MatrixEdit<R>& edit) { edit.add_condition(c); });
            return x.matrix.version();
          },
          py::arg("condition"), "Adds a condition (a taskmatrix.Condition), which matrix files may then name.")
      .def(
          "tasks",
          [](const std::shared_ptr<Matrix>& x, const py::object& kind, const py::object& tag, const py::object& chain,
             const py::object& parameter, const py::object& takes, const py::object& task_class,
             bool include_inapplicable) {
            const auto snapshot = x->matrix.snapshot();
            std::vector<Entry> out;
            for (const auto* e :
                 snapshot->select(query_of(kind, tag, chain, parameter, takes, task_class, include_inapplicable)))
              out.push_back(Entry{snapshot, e, x});
            return out;
          },
          py::arg("kind") = py::none(), py::arg("tag") = py::none(), py::arg("chain") = py::none(),
          py::arg("parameter") = py::none(), py::arg("takes") = py::none(), py::arg("task_class") = py::none(),
          py::arg("include_inapplicable") = false,
          "The entries matching every filter given: kind, tag, chain (they can run on it: specific or abstract), "
          "parameter (they take one of that name), takes (one of that type: float, int, bool, string, vector, "
          "pose, object, person), task_class (pcanned, acanned, postural, procedural, macro). Tasks not "
          "applicable on this robot are left out unless include_inapplicable.")
      .def(
          "__getitem__",
          [](const std::shared_ptr<Matrix>& x, const std::string& name) {
            const auto snapshot = x->matrix.snapshot();
            return Entry{snapshot, &snapshot->at(name), x};  // at(): ModelError naming what there is
          },
          py::arg("name"), "The entry of task `name` (ModelError naming the tasks there are, when absent).")
      .def(
          "__contains__",
          [](const Matrix& x, const std::string& name) { return x.matrix.snapshot()->task(name) != nullptr; },
          py::arg("name"))
      .def("__len__", [](const Matrix& x) { return x.matrix.snapshot()->tasks().size(); })
      .def_property_readonly(
          "condition_names",
          [](const Matrix& x) {
            std::vector<std::string> names;
            for (const auto& [name, entry] : x.matrix.snapshot()->conditions()) names.push_back(name);
            return names;
          },
          "The conditions in the matrix, by name.")
      .def("__repr__", [](const Matrix& x) {
        return "<Matrix of " + x.robot->model.name + ": " + std::to_string(x.matrix.snapshot()->tasks().size()) +
               " tasks, version " + std::to_string(x.matrix.version()) + ">";
      });
}

}  // namespace taskmatrix::python
