// Tasks and conditions written in Python (a subclass of taskmatrix.Task, a taskmatrix.Condition),
// run by the execution manager like any other; the macro builder; Graphviz drawings.
//
// A Python task runs outside hard real time: each start(), step() and stop() takes the GIL and
// calls into the interpreter (docs/python.md says what that costs, bench_python measures it).
// Whatever the Python code raises becomes a C++ exception the manager contains as it contains any
// task's (the run ends failed, "step threw: ValueError: ...", its chains held at the last safe
// set-point); a wrong return value fails the run the same way.
#include "matrix.hpp"

#include <taskmatrix/viz/graphviz.hpp>

#include <cstdint>

namespace taskmatrix::python {

namespace {

/// What a Python task's start/step/stop sees: the run's context, valid during the call only.
struct RunView {
  const TaskContext<R>* context = nullptr;
  GuardedCommand<R>* command = nullptr;
  Outbox* outbox = nullptr;
  Parameters* outputs = nullptr;
  std::string task;
  py::dict parameters;
  py::dict data;
  double started = 0;

  const TaskContext<R>& now() const {
    if (!context)
      throw std::runtime_error("taskmatrix.Run of task '" + task +
                               "': its robot, world and command are there only during start() and step()");
    return *context;
  }
  int joint(const py::handle& joint) const {
    if (py::isinstance<py::str>(joint)) return now().model.joint_index(joint.cast<std::string>());
    return joint.cast<int>();
  }
};

/// Calls `method` of the Python task with the run's view `handle` (a RunView owned by Python), with
/// the GIL, and reads its StepResult.
StepResult call(const GilObject& self, const char* method, const GilObject& handle, const std::string& task) {
  py::gil_scoped_acquire gil;
  try {
    const py::object result = self.get().attr(method)(handle.get());
    if (result.is_none()) return StepResult::running();
    if (py::isinstance<StepResult>(result)) return result.cast<StepResult>();
    throw std::runtime_error(std::string(method) + "() of Python task '" + task + "' returned a " +
                             std::string(py::str(py::type::of(result).attr("__name__"))) +
                             ": return taskmatrix.RUNNING (or None), taskmatrix.COMPLETED or taskmatrix.failed(why)");
  } catch (py::error_already_set& error) {
    throw std::runtime_error(describe_python_error(error));
  }
}

class PythonRun final : public TaskRun<R> {
public:
  PythonRun(std::shared_ptr<GilObject> self, std::string name, Parameters parameters)
      : self_(std::move(self)), name_(std::move(name)), parameters_(std::move(parameters)) {}
  ~PythonRun() override {
    if (!view_) return;
    py::gil_scoped_acquire gil;
    // The view is Python's: a task that kept `run` finds it empty (its methods raise), not dangling.
    view_->context = nullptr;
    view_->command = nullptr;
    view_->outbox = nullptr;
    view_->outputs = nullptr;
    handle_.reset();
  }

  StepResult start(TaskContext<R>& context, Outbox& outbox) override {
    {
      py::gil_scoped_acquire gil;
      RunView view;
      view.task = name_;
      view.parameters = parameters_to_dict(parameters_);
      view.started = context.time;
      view.outputs = &outputs_;
      py::object object = py::cast(std::move(view));
      view_ = &object.cast<RunView&>();
      handle_ = std::make_unique<GilObject>(std::move(object));
    }
    return with(context, nullptr, outbox, "start");
  }
  StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox& outbox) override {
    return with(context, &command, outbox, "step");
  }
  void stop() override {
    if (!view_) return;
    try {
      call(*self_, "stop", *handle_, name_);
    } catch (const std::exception&) {
      // stop() cannot fail the run further: it is ending already
    }
  }

private:
  StepResult with(TaskContext<R>& context, GuardedCommand<R>* command, Outbox& outbox, const char* method) {
    view_->context = &context;
    view_->command = command;
    view_->outbox = &outbox;
    struct Clear {
      RunView& v;
      ~Clear() {
        v.context = nullptr;
        v.command = nullptr;
        v.outbox = nullptr;
      }
    } clear{*view_};
    return call(*self_, method, *handle_, name_);
  }

  std::shared_ptr<GilObject> self_;
  std::string name_;
  Parameters parameters_;
  std::unique_ptr<GilObject> handle_;  // the Python object of the view
  RunView* view_ = nullptr;            // the view, inside handle_
};

class PythonTask final : public Task<R> {
public:
  PythonTask(std::shared_ptr<GilObject> self, std::string name, TaskClass task_class, std::string chains,
             ParameterSchema schema)
      : Task<R>(std::move(name), task_class, std::move(chains), std::move(schema)), self_(std::move(self)) {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>&, const Parameters& parameters) const override {
    return std::make_unique<PythonRun>(self_, name(), parameters);
  }

private:
  std::shared_ptr<GilObject> self_;
};

// The schema of a Python task: {"name": "float"} or {"name": ("float", default)}.
ParameterSchema schema_of(const std::string& task, const py::dict& declared) {
  std::vector<ParameterSpec> specs;
  for (const auto& [key, value] : declared) {
    ParameterSpec spec;
    spec.name = py::str(key);
    const bool pair = py::isinstance<py::tuple>(value) && py::len(value) == 2;
    const py::handle type = pair ? py::handle(value.cast<py::tuple>()[0]) : value;
    if (!py::isinstance<py::str>(type))
      throw ModelError("task '" + task + "': parameter '" + spec.name +
                       "' is declared by its type's name (\"float\") or (type, default), e.g. (\"float\", 2.0)");
    spec.type = ParameterSchema::parse_type(type.cast<std::string>());
    if (pair) spec.fallback = parameter_from(spec.type, value.cast<py::tuple>()[1], spec.name);
    specs.push_back(std::move(spec));
  }
  return ParameterSchema(std::move(specs));
}

std::shared_ptr<const Task<R>> wrap_python_task(const py::handle& object) {
  for (const char* attribute :
       {"name", "chains", "parameters", "task_class", "tags", "priority", "preconditions", "inconditions"})
    if (!py::hasattr(object, attribute))
      throw ModelError("Python task of class " + std::string(py::str(py::type::of(object).attr("__name__"))) +
                       " has no '" + attribute + "': call super().__init__(name, chains, ...) in its __init__");
  const std::string name = py::str(object.attr("name"));
  if (!py::hasattr(object, "step")) throw ModelError("Python task '" + name + "' has no step(self, run) method");
  auto task = std::make_shared<PythonTask>(
      std::make_shared<GilObject>(py::reinterpret_borrow<py::object>(object)), name,
      parse_task_class(py::str(object.attr("task_class")).cast<std::string>()), py::str(object.attr("chains")),
      schema_of(name, object.attr("parameters").cast<py::dict>()));
  for (const auto& tag : object.attr("tags")) task->tag(py::str(tag));
  task->priority(object.attr("priority").cast<int>());
  for (const auto& c : object.attr("preconditions")) task->require(condition_from(c));
  for (const auto& c : object.attr("inconditions")) task->maintain(condition_from(c));
  return task;
}

/// What a Python condition sees.
struct ConditionView {
  const ConditionContext<R>* context = nullptr;
  const ConditionContext<R>& now() const {
    if (!context) throw std::runtime_error("taskmatrix.ConditionView: used after its condition returned");
    return *context;
  }
};

/// True for a Python bool or a numpy one (what `array[i] > x` gives), not for other numbers.
bool is_bool(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return true;
  const py::handle type = py::type::of(value);
  return py::str(type.attr("__name__")).cast<std::string>().rfind("bool", 0) == 0 &&
         py::str(type.attr("__module__")).cast<std::string>() == "numpy";
}

/// A condition as Python holds it.
struct PyCondition {
  Condition<R> condition;
};

PyCondition make_python_condition(const std::string& name, const py::function& function) {
  auto fn = std::make_shared<GilObject>(function);
  auto body = [fn, name](const ConditionContext<R>& context, std::string* why) -> bool {
    py::gil_scoped_acquire gil;
    // The view is Python's (a function that keeps it finds it empty afterwards, not dangling).
    py::object handle = py::cast(ConditionView{&context});
    ConditionView& view = handle.cast<ConditionView&>();
    try {
      const py::object result = fn->get()(handle);
      view.context = nullptr;
      const bool pair = py::isinstance<py::tuple>(result) && py::len(result) == 2;
      const py::handle value = pair ? py::handle(py::cast<py::tuple>(result)[0]) : py::handle(result);
      if (!is_bool(value))
        throw std::runtime_error("condition '" + name + "' returned a " +
                                 std::string(py::str(py::type::of(value).attr("__name__"))) +
                                 ": return a bool, or (bool, why)");
      const bool holds = value.cast<bool>();
      if (pair) {
        if (!holds && why) *why = py::str(py::cast<py::tuple>(result)[1]);
        return holds;
      }
      if (!holds && why) *why = "'" + name + "' is false";
      return holds;
    } catch (py::error_already_set& error) {
      view.context = nullptr;
      throw std::runtime_error("condition '" + name + "' raised " + describe_python_error(error));
    }
  };
  return PyCondition{make_condition<R>(name, std::move(body))};
}

}  // namespace

std::shared_ptr<const Task<R>> task_from(const py::handle& value) {
  if (py::isinstance<TaskHandle>(value)) return value.cast<const TaskHandle&>().task;
  if (py::isinstance<Entry>(value)) return value.cast<const Entry&>().entry->task;
  const py::object base = py::module_::import("taskmatrix").attr("Task");
  if (py::isinstance(value, base)) return wrap_python_task(value);
  throw py::type_error(
      "a task is wanted (a taskmatrix.Task subclass instance, a matrix Entry or a TaskHandle), not a " +
      std::string(py::str(py::type::of(value).attr("__name__"))));
}

const RobotModel<R>* model_of(const py::handle& value) {
  if (py::isinstance<TaskHandle>(value)) return value.cast<const TaskHandle&>().model;
  if (py::isinstance<Entry>(value)) return &value.cast<const Entry&>().matrix->robot->model;
  return nullptr;
}

std::shared_ptr<const void> keep_of(const py::handle& value) {
  if (py::isinstance<TaskHandle>(value)) return value.cast<const TaskHandle&>().keep;
  if (py::isinstance<Entry>(value)) return value.cast<const Entry&>().matrix;
  return nullptr;
}

void check_robot_of(const py::handle& value, const RobotModel<R>& model, const char* where) {
  const RobotModel<R>* own = model_of(value);
  if (own && own != &model)
    throw ModelError(std::string(where) + ": task '" + task_from(value)->name() + "' was loaded for robot '" +
                     own->name + "' (another Robot object than this one's, '" + model.name +
                     "'): load it into a matrix of this robot, whose postures and motions it uses");
}

Condition<R> condition_from(const py::handle& value) {
  if (py::isinstance<PyCondition>(value)) return value.cast<const PyCondition&>().condition;
  throw py::type_error("a condition is wanted (taskmatrix.Condition(name, function)), not a " +
                       std::string(py::str(py::type::of(value).attr("__name__"))));
}

// What a Python task's start() and step() return.
static void bind_results(py::module_& m) {
  py::class_<StepResult>(m, "Result",
                         "What a Python task's start() or step() returns: RUNNING, COMPLETED or failed(why).")
      .def_property_readonly(
          "state",
          [](const StepResult& r) {
            return r.state == RunState::running ? "running" : r.state == RunState::completed ? "completed" : "failed";
          },
          "running, completed or failed.")
      .def_property_readonly(
          "reason", [](const StepResult& r) { return std::string(r.reason.view()); }, "Why it failed.")
      .def("__repr__", [](const StepResult& r) {
        return std::string("<Result ") +
               (r.state == RunState::running     ? "running"
                : r.state == RunState::completed ? "completed"
                                                 : "failed") +
               (r.reason.empty() ? "" : ": " + std::string(r.reason.view())) + ">";
      });
  m.attr("RUNNING") = StepResult::running();
  m.attr("COMPLETED") = StepResult::completed();
  m.def(
      "failed", [](const std::string& why) { return StepResult::failed(why); }, py::arg("why"),
      "The result of a step that failed because `why` (at most 191 bytes are kept).");
}

// What Python tasks and conditions see; conditions.
static void bind_runs_and_conditions(py::module_& m) {
  py::class_<RunView>(m, "Run",
                      "One run of a Python task, given to its start(run), step(run) and stop(run). Its robot, world "
                      "and command are there during start() and step() only; `data` keeps the run's own state.")
      .def_property_readonly(
          "task", [](const RunView& v) { return v.task; }, "The task's name.")
      .def_readonly("parameters", &RunView::parameters, "The run's parameters (defaults filled in), by name.")
      .def_readonly("data", &RunView::data, "A dict for the run's own state, from start() to stop().")
      .def_property_readonly(
          "time", [](const RunView& v) { return v.now().time; }, "Now, s (the manager's clock).")
      .def_property_readonly(
          "elapsed", [](const RunView& v) { return v.now().time - v.started; }, "s since the run started.")
      .def_property_readonly(
          "period", [](const RunView& v) { return v.now().step; }, "The control period, s.")
      .def_property_readonly(
          "position", [](const RunView& v) { return to_numpy(v.now().robot.position); },
          "The measured joint positions (a copy).")
      .def_property_readonly(
          "velocity", [](const RunView& v) { return to_numpy(v.now().robot.velocity); },
          "The measured joint velocities (a copy).")
      .def_property_readonly(
          "base",
          [](const RunView& v) {
            const auto& b = v.now().robot.base;
            return py::make_tuple(b.x, b.y, b.yaw);
          },
          "The base pose (x, y, yaw).")
      .def_property_readonly(
          "granted", [](const RunView& v) { return chain_names(v.now().model, v.now().granted); },
          "The names of the chains the run holds.")
      .def_property_readonly(
          "joints",
          [](const RunView& v) {
            std::vector<int> joints;
            v.now().granted.for_each([&](ChainId c) {
              for (int j : v.now().model.chains[c].joints) joints.push_back(j);
            });
            return joints;
          },
          "The joint indices the run may set (its granted chains' joints).")
      .def(
          "joint", [](const RunView& v, const std::string& name) { return v.now().model.joint_index(name); },
          py::arg("name"), "The index of joint `name`.")
      .def(
          "set",
          [](RunView& v, const py::object& joint, double position, double velocity, double acceleration) {
            if (!v.command) throw std::runtime_error("taskmatrix.Run.set: only step() commands the robot");
            return v.command->set(v.joint(joint), position, velocity, acceleration);
          },
          py::arg("joint"), py::arg("position"), py::arg("velocity") = 0.0, py::arg("acceleration") = 0.0,
          "Sets joint `joint`'s (index or name) reference this period. False when the joint is not in the run's "
          "chains: the write is refused and the run ends failed.")
      .def(
          "set_base",
          [](RunView& v, double forward, double left, double turn) {
            if (!v.command) throw std::runtime_error("taskmatrix.Run.set_base: only step() commands the robot");
            return v.command->set_base(BaseVelocity{forward, left, turn});
          },
          py::arg("forward"), py::arg("left") = 0.0, py::arg("turn") = 0.0,
          "Sets the base velocity (m/s, m/s, rad/s); False when the run does not hold the base.")
      .def(
          "person",
          [](const RunView& v, const std::string& name) {
            const auto* p = v.now().world.find_person(name);
            if (!p) throw ModelError("no person '" + name + "' in the world");
            return to_numpy(p->position);
          },
          py::arg("name"), "Where person `name` is (x, y, z).")
      .def(
          "object_pose",
          [](const RunView& v, const std::string& name) {
            const auto* o = v.now().world.find_object(name);
            if (!o) throw ModelError("no object '" + name + "' in the world");
            return pose_to_numpy(o->pose);
          },
          py::arg("name"), "The pose (4x4) of object `name`.")
      .def(
          "post",
          [](RunView& v, const std::string& message, const std::string& detail) {
            if (!v.outbox) throw std::runtime_error("taskmatrix.Run.post: only start() and step() post messages");
            Message posted;
            if (const auto kind = standard_message_kind(message))
              posted.kind = *kind;
            else
              posted.name.assign(message);
            posted.detail.assign(detail);
            posted.time = v.now().time;
            return v.outbox->post(posted);
          },
          py::arg("message"), py::arg("detail") = "",
          "Posts a message for the macro task the run is in (goal-achieved, or a word of your own).")
      .def(
          "output",
          [](RunView& v, const std::string& name, const py::object& value) {
            if (!v.outputs) throw std::runtime_error("taskmatrix.Run.output: the run has ended");
            v.outputs->set(name, parameter_guess(value, name));
          },
          py::arg("name"), py::arg("value"), "Sets an output other states may be wired to once the run completes.");

  py::class_<ConditionView>(m, "ConditionView", "What a Python condition reads: the robot's state and the world.")
      .def_property_readonly(
          "position", [](const ConditionView& v) { return to_numpy(v.now().robot.position); }, "The joint positions.")
      .def_property_readonly(
          "base",
          [](const ConditionView& v) {
            const auto& b = v.now().robot.base;
            return py::make_tuple(b.x, b.y, b.yaw);
          },
          "The base pose (x, y, yaw).")
      .def_property_readonly(
          "chains_in_use", [](const ConditionView& v) { return chain_names(v.now().model, v.now().chains_in_use); },
          "The chains held by running tasks.")
      .def(
          "person",
          [](const ConditionView& v, const std::string& name) -> py::object {
            const auto* p = v.now().world.find_person(name);
            return p ? py::object(to_numpy(p->position)) : py::object(py::none());
          },
          py::arg("name"), "Where person `name` is, or None.")
      .def(
          "object_pose",
          [](const ConditionView& v, const std::string& name) -> py::object {
            const auto* o = v.now().world.find_object(name);
            return o ? py::object(pose_to_numpy(o->pose)) : py::object(py::none());
          },
          py::arg("name"), "The pose (4x4) of object `name`, or None.")
      .def(
          "joint", [](const ConditionView& v, const std::string& name) { return v.now().model.joint_index(name); },
          py::arg("name"), "The index of joint `name`.");

  py::class_<PyCondition>(m, "Condition",
                          "A condition written in Python: function(view) returns a bool, or (bool, why). Used as a "
                          "task's precondition or incondition (an incondition runs every period: keep it short).")
      .def(py::init(&make_python_condition), py::arg("name"), py::arg("function"))
      .def_property_readonly(
          "name", [](const PyCondition& c) { return c.condition.name(); }, "Its name.");
}

// The macro builder.
static void bind_macro_builder(py::module_& m) {
  using Builder = MacroBuilder<R>;
  constexpr auto self = py::return_value_policy::reference_internal;
  py::class_<Builder>(m, "MacroBuilder", py::dynamic_attr(),
                      "Builds a macro task (a Message-Driven Machine): states running tasks, transitions on their "
                      "messages. Each method returns the builder; build() checks the machine (ModelError saying what "
                      "is wrong) and returns its TaskHandle.")
      .def(py::init<std::string>(), py::arg("name"))
      .def("chains", &Builder::chains, py::arg("chains"), self, "The chains it declares (space-separated).")
      .def("tag", &Builder::tag, py::arg("word"), self, "Adds a semantic tag.")
      .def(
          "parameter",
          [](Builder& b, const std::string& name, const std::string& type, const py::object& fallback) -> Builder& {
            const ParameterType t = ParameterSchema::parse_type(type);
            std::optional<ParameterValue> value;
            if (!fallback.is_none()) value = parameter_from(t, fallback, name);
            return b.parameter(name, t, value);
          },
          py::arg("name"), py::arg("type"), py::arg("default") = py::none(), self,
          "Declares a parameter of `type` (float, int, bool, string, vector, pose, object, person); without a "
          "default it is required.")
      .def(
          "require", [](Builder& b, const py::object& c) -> Builder& { return b.require(condition_from(c)); },
          py::arg("condition"), self, "Adds a precondition.")
      .def(
          "maintain", [](Builder& b, const py::object& c) -> Builder& { return b.maintain(condition_from(c)); },
          py::arg("condition"), self, "Adds an incondition.")
      .def(
          "state",
          [](py::object self, const std::string& name, const py::object& task) -> Builder& {
            // The machine runs on the robot its states were loaded for: one robot.
            if (const RobotModel<R>* model = model_of(task)) {
              const auto address = reinterpret_cast<std::uintptr_t>(model);
              if (py::hasattr(self, "_robot") && self.attr("_robot").cast<std::uintptr_t>() != address)
                throw ModelError("MacroBuilder.state('" + name +
                                 "'): its task was loaded for another robot than the machine's other states");
              self.attr("_robot") = address;
            }
            if (auto keep = keep_of(task)) {
              if (!py::hasattr(self, "_keep")) self.attr("_keep") = py::list();
              self.attr("_keep").attr("append")(task);
            }
            return self.cast<Builder&>().state(name, task_from(task));
          },
          py::arg("name"), py::arg("task"), self, "Adds a state running `task` (an Entry, TaskHandle or Python task).")
      .def(
          "wire",
          [](Builder& b, const std::string& target, const py::object& parameter, const py::object& state,
             const py::object& output) -> Builder& {
            if (!parameter.is_none() && state.is_none())
              return b.wire(target, from_parameter(parameter.cast<std::string>()));
            if (parameter.is_none() && !state.is_none() && !output.is_none())
              return b.wire(target, from_output(state.cast<std::string>(), output.cast<std::string>()));
            throw ModelError("wire('" + target + "'): give parameter=NAME (the machine's) or state=S, output=NAME");
          },
          py::arg("target"), py::arg("parameter") = py::none(), py::arg("state") = py::none(),
          py::arg("output") = py::none(), self,
          "Feeds the last state's parameter `target` from the machine's parameter, or from another state's output.")
      .def(
          "set",
          [](Builder& b, const std::string& target, const py::object& value) -> Builder& {
            return b.set(target, parameter_guess(value, target));
          },
          py::arg("target"), py::arg("value"), self, "Gives the last state's parameter `target` a fixed value.")
      .def(
          "final",
          [](Builder& b, const std::string& outcome) -> Builder& {
            if (outcome == "completed") return b.final(FinalOutcome::completed);
            if (outcome == "recovered") return b.final(FinalOutcome::recovered);
            if (outcome == "failed") return b.final(FinalOutcome::failed);
            throw ModelError("final('" + outcome + "'): the outcomes are completed, failed and recovered");
          },
          py::arg("outcome") = "completed", self,
          "Marks the last state final: the machine ends when it completes, with this outcome.")
      .def("state_priority", &Builder::state_priority, py::arg("priority"), self, "The last state's run priority.")
      .def("priority", &Builder::priority, py::arg("priority"), self, "The machine's priority.")
      .def("wait", &Builder::wait, py::arg("seconds"), self, "How long the last state may wait to be admitted.")
      .def("on_start", &Builder::on_start, self, "Starts a transition taken when the machine starts.")
      .def(
          "on",
          [](Builder& b, const std::string& from, const std::string& message) -> Builder& {
            return b.on(from, message);
          },
          py::arg("state"), py::arg("message"), self,
          "Starts a transition taken when `state` sends `message` (task-complete, task-failed, goal-achieved, ...).")
      .def("execute", &Builder::execute, py::arg("state"), self, "The transition starts `state`.")
      .def("terminate", &Builder::terminate, py::arg("state"), self, "The transition ends `state`.")
      .def(
          "when", [](Builder& b, const std::string& guard) -> Builder& { return b.when(guard); }, py::arg("guard"),
          self, "Guards the transition with a muParser expression over the machine's variables.")
      .def(
          "build",
          [](py::object self) {
            const RobotModel<R>* model =
                py::hasattr(self, "_robot")
                    ? reinterpret_cast<const RobotModel<R>*>(self.attr("_robot").cast<std::uintptr_t>())
                    : nullptr;
            // The machine keeps its states' handles (their matrices and robots) alive.
            auto keep = py::hasattr(self, "_keep") ? std::make_shared<GilObject>(py::list(self.attr("_keep")))
                                                   : std::shared_ptr<GilObject>();
            return TaskHandle{self.cast<Builder&>().build(), model, keep};
          },
          "Checks the machine and returns it.");
}

// Graphviz drawings of macro tasks.
static void bind_graphviz(py::module_& m) {
  m.def(
      "graphviz",
      [](const py::object& task) {
        const auto t = task_from(task);
        const auto* macro = dynamic_cast<const MacroTask<R>*>(t.get());
        if (!macro) throw ModelError("'" + t->name() + "' is not a macro task: only macro tasks are drawn");
        return graphviz(*macro);
      },
      py::arg("task"), "The Graphviz (dot) drawing of a macro task (paper Figs. 4 and 6).");
  m.def("render_graphviz", &render_graphviz, py::arg("dot_path"), py::arg("svg_path"),
        "Renders a .dot file to SVG with Graphviz's dot; False when dot is not installed.");
}

void bind_tasks(py::module_& m) {
  bind_results(m);
  bind_runs_and_conditions(m);
  bind_macro_builder(m);
  bind_graphviz(m);
}

}  // namespace taskmatrix::python
