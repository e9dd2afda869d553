// taskmatrix.Session: a robot in a simulator (kinematic, or Simbody's), its world, and the
// execution manager running the matrix's tasks on it; the log and the pictures.
//
// Each period does what scenario::run does: service, tick, simulate, carry held objects, check the
// robot against itself and the world with FCL, record. While it simulates the module lets go of
// the GIL (other Python threads run); a Python task's start/step/stop takes it back.
#include "matrix.hpp"

#include <taskmatrix/scenario/scenario.hpp>
#include <taskmatrix/viz/replay_page.hpp>
#include <taskmatrix/viz/timeline_svg.hpp>

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace taskmatrix::python {

namespace {

// The simulator, either kind, behind one interface.
struct Simulator {
  virtual ~Simulator() = default;
  virtual const RobotState<R>& state() const = 0;
  virtual double time() const = 0;
  virtual double step_size() const = 0;
  virtual void step(const RobotCommand<R>& command) = 0;
  virtual RobotCommand<R> hold() const = 0;
};
template <class S>
struct SimulatorOf final : Simulator {
  template <class... A>
  explicit SimulatorOf(A&&... a) : sim(std::forward<A>(a)...) {}
  const RobotState<R>& state() const override { return sim.state(); }
  double time() const override { return sim.time(); }
  double step_size() const override { return sim.step_size(); }
  void step(const RobotCommand<R>& command) override { sim.step(command); }
  RobotCommand<R> hold() const override { return sim.hold(); }
  S sim;
};

/// The log entry as Python reads it.
struct LogRecord {
  double time;
  std::string event, name, message, status, detail;
  TaskId task, parent;
  std::vector<std::string> chains;
};

/// What Session.run found.
struct RunOutcome {
  TaskId id = 0;
  std::string status, reason;
  double time = 0;
  int collisions = 0;
  std::string first_collision;
};

class Session {
public:
  /// Held by each call from Python for its duration: one thread at a time uses a session (a step
  /// in one thread and a request in another would race in the manager). Waiting for it, the
  /// caller lets go of the GIL (the holder may need it for a Python task's step). A call from the
  /// session's own tick (a Python task or condition calling the session) is refused: it would
  /// change the manager in the middle of its tick.
  class Use {
  public:
    explicit Use(const Session& s) : s_(s) {
      if (s.owner_.load() == std::this_thread::get_id())
        throw std::runtime_error(
            "taskmatrix.Session: called from inside its own tick (a task's step or a condition): a task reads the "
            "robot and the world through its Run, and requests other tasks through a macro task");
      if (!s.mutex_.try_lock()) {
        py::gil_scoped_release release;
        s.mutex_.lock();
      }
      s.owner_ = std::this_thread::get_id();
      // One thread at a time: the one holding the session is the manager's control thread, so its
      // requests and queries act at once (not posted and waited for).
      if (s.manager_) s.manager_->claim_control_thread();
    }
    Use(const Use&) = delete;
    Use& operator=(const Use&) = delete;
    ~Use() {
      s_.owner_ = std::thread::id();
      s_.mutex_.unlock();
    }

  private:
    const Session& s_;
  };

  Session(std::shared_ptr<Matrix> matrix, bool dynamic, double period, const py::object& position, bool record,
          bool check_collisions, std::size_t planning_threads, double step_budget, std::size_t capacity,
          std::size_t log_capacity)
      : matrix_(std::move(matrix)), robot_(matrix_->robot), model_(robot_->model), kinematics_(model_) {
    RobotState<R> start(model_);
    start.position = position.is_none() ? rest_position(*robot_) : joint_vector(model_, position, "Session: position");
    if (dynamic)
      sim_ = std::make_unique<SimulatorOf<DynamicSimulator<R>>>(model_, period > 0 ? period : 0.002, start);
    else
      sim_ = std::make_unique<SimulatorOf<KinematicSimulator<R>>>(model_, period > 0 ? period : 0.005, start);
    dynamic_ = dynamic;
    ManagerOptions options;
    options.capacity = capacity;
    options.log_capacity = log_capacity;
    options.period = sim_->step_size();
    options.planning_threads = planning_threads;
    options.step_budget = step_budget;
    manager_ = std::make_unique<ExecutionManager<R>>(model_, sim_->state(), world_, options);
    command_ = sim_->hold();
    record_ = record;
    if (check_collisions) collision_ = std::make_unique<robot_collision<R>>(model_, robot_->allowed);
    robot_kinematics<R>::forward(model_, kinematics_, sim_->state().position, sim_->state().base);
    if (record_) recording_.add(sim_->time(), sim_->state(), world_);
  }
  ~Session() {
    // The runs (Python tasks among them) end with the manager, which may take the GIL.
    py::gil_scoped_release release;
    manager_.reset();
  }

  const Robot& robot() const { return *robot_; }
  const std::shared_ptr<Matrix>& matrix() const { return matrix_; }
  ExecutionManager<R>& manager() { return *manager_; }
  const Simulator& sim() const { return *sim_; }
  WorldState& world() { return world_; }
  bool dynamic() const { return dynamic_; }
  std::map<std::string, Eigen::Vector2d>& walking() { return walking_; }
  int collisions() const { return collisions_; }
  const std::string& first_collision() const { return first_collision_; }
  std::string support = "table";  ///< a held object may rest on this object

  std::shared_ptr<const Task<R>> task_of(const py::object& task) {
    if (py::isinstance<py::str>(task)) return matrix_->matrix.snapshot()->at(task.cast<std::string>()).task;
    check_robot_of(task, model_, "Session.request");
    if (auto keep = keep_of(task))  // what its runs refer to, kept while the session lasts
      if (std::find(kept_.begin(), kept_.end(), keep) == kept_.end()) kept_.push_back(std::move(keep));
    return task_from(task);
  }

  Admission request(const py::object& task, const py::dict& parameters, const py::object& priority, bool preempt,
                    bool queue, double timeout) {
    const auto t = task_of(task);
    RequestOptions options;
    options.queue = queue;
    options.timeout = timeout;
    options.preempt = preempt;
    if (!priority.is_none()) options.priority = priority.cast<int>();
    const Parameters p = parameters_for(*t, parameters);
    return manager_->request(t, p, options);
  }

  // Simulates `periods` control periods, or until run `until` ends (0: no run).
  void simulate(long periods, TaskId until) {
    py::gil_scoped_release release;
    for (long i = 0; i < periods && !(until != 0 && ended(manager_->status(until))); ++i) period();
    manager_->service();  // hand the last outputs over, free the runs
  }

  RunOutcome run(const py::object& task, const py::dict& parameters, const py::object& priority, bool preempt,
                 double limit) {
    RunOutcome outcome;
    const int before = collisions_;
    const Admission admission = request(task, parameters, priority, preempt, false, 1e9);
    outcome.id = admission.id;
    if (!admission) {
      outcome.status = status_name(admission.status);
      outcome.reason = admission.reason;
      return outcome;
    }
    const double start = sim_->time();
    simulate(periods(limit), admission.id);
    outcome.status = status_name(manager_->status(admission.id));
    outcome.reason = manager_->reason(admission.id);
    outcome.time = sim_->time() - start;
    outcome.collisions = collisions_ - before;
    outcome.first_collision = outcome.collisions ? first_collision_ : std::string();
    return outcome;
  }

  long periods(double seconds) const {
    if (!(seconds >= 0) || seconds > 1e7)
      throw ModelError("a duration of 0 to 1e7 s is wanted, not " + std::to_string(seconds));
    return static_cast<long>(std::ceil(seconds / sim_->step_size() - 1e-9));
  }

  std::vector<LogRecord> log() const {
    Use use(*this);
    std::vector<LogRecord> out;
    manager_->log().for_each([&](const LogEntry& e) {
      out.push_back({e.time, event_name(e.event), std::string(e.name.view()),
                     e.event == LogEvent::message ? (e.message == MessageKind::user ? std::string(e.message_name.view())
                                                                                    : message_name(e.message))
                                                  : std::string(),
                     e.event == LogEvent::ended ? status_name(e.status) : "", std::string(e.detail.view()), e.task,
                     e.parent, chain_names(model_, e.chains)});
    });
    return out;
  }
  std::string trace() const {
    Use use(*this);
    std::ostringstream out;
    manager_->log().for_each([&](const LogEntry& e) { write_trace_line(out, e); });
    return out.str();
  }

  void replay_page(const std::string& path, const std::string& title, const std::string& three_module) const {
    Use use(*this);
    if (!record_) throw ModelError("replay_page: this session does not record (make it with record=True)");
    ReplayOptions options;
    if (!title.empty()) options.title = title;
    options.three_module = three_module;
#ifdef TASKMATRIX_THREE_MODULE
    if (options.three_module.empty() && !std::getenv("TASKMATRIX_THREE_MODULE"))
      options.three_module = TASKMATRIX_THREE_MODULE;
#endif
    write_replay_html_file(path, model_, recording_, &manager_->log(), options);
  }

  // Tick statistics: the manager's tick alone (Python tasks' steps included), wall-clock.
  double tick_last = 0, tick_max = 0, tick_total = 0;
  long ticks = 0;

private:
  void period() {
    const double dt = sim_->step_size();
    for (auto& person : world_.people)
      if (const auto it = walking_.find(person.name); it != walking_.end())
        person.position.head<2>() += it->second * dt;
    manager_->service();
    const auto started = std::chrono::steady_clock::now();
    manager_->tick(sim_->time(), command_);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    tick_last = took;
    tick_max = std::max(tick_max, took);
    tick_total += took;
    ++ticks;
    sim_->step(command_);
    robot_kinematics<R>::forward(model_, kinematics_, sim_->state().position, sim_->state().base);
    carry_held_objects(model_, kinematics_, world_);
    if (record_) recording_.add(sim_->time(), sim_->state(), world_);
    if (!collision_) return;
    if (!checked_once_ || scenario::detail::collision_world_changed(checked_, world_)) {
      collision_->set_world(world_);
      checked_ = world_;
      checked_once_ = true;
    }
    collision_->update(kinematics_);
    contacts_.clear();
    self_.clear();
    collision_->world_collision(&contacts_);
    collision_->self_collision(&self_);
    contacts_.erase(
        std::remove_if(contacts_.begin(), contacts_.end(),
                       [&](const collision::WorldContact& c) { return !c.held.empty() && c.object == support; }),
        contacts_.end());
    if ((!contacts_.empty() || !self_.empty()) && collisions_++ == 0)
      first_collision_ = collision_->describe(contacts_) + (contacts_.empty() || self_.empty() ? "" : ", ") +
                         collision_->describe(self_) + " at " + std::to_string(sim_->time()) + " s";
  }

  mutable std::mutex mutex_;                      // see Use
  mutable std::atomic<std::thread::id> owner_{};  // the thread in a call, while it is
  std::shared_ptr<Matrix> matrix_;
  RobotPtr robot_;
  const RobotModel<R>& model_;
  std::unique_ptr<Simulator> sim_;
  bool dynamic_ = false;
  WorldState world_;
  std::map<std::string, Eigen::Vector2d> walking_;
  std::unique_ptr<ExecutionManager<R>> manager_;
  RobotCommand<R> command_;
  robot_kinematics_data<R> kinematics_;
  std::unique_ptr<robot_collision<R>> collision_;
  WorldState checked_;
  bool checked_once_ = false;
  std::vector<collision::WorldContact> contacts_;
  std::vector<std::pair<int, int>> self_;
  int collisions_ = 0;
  std::string first_collision_;
  bool record_ = true;
  Recording<R> recording_;
  std::vector<std::shared_ptr<const void>> kept_;  // what requested tasks refer to (their matrices)
};

/// The session's world, as Session.world gives it.
struct World {
  std::shared_ptr<Session> session;
};

// `t` s with millisecond digits, for reprs.
std::string seconds(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", t);
  return text;
}

py::dict object_dict(const RobotModel<R>& model, const WorldObject& o) {
  py::dict d;
  d["name"] = o.name;
  d["pose"] = pose_to_numpy(o.pose);
  d["shape"] = o.shape.kind == Shape::Kind::box        ? "box"
               : o.shape.kind == Shape::Kind::sphere   ? "sphere"
               : o.shape.kind == Shape::Kind::cylinder ? "cylinder"
                                                       : "mesh";
  d["held_by"] = o.held_by ? py::object(py::str(model.chains[*o.held_by].name)) : py::object(py::none());
  return d;
}

void put_object(World& w, const std::string& name, const std::string& shape, const std::vector<double>& size,
                const py::object& pose) {
  Session::Use use(*w.session);
  const std::size_t wanted = shape == "box" ? 3 : shape == "cylinder" ? 2 : shape == "sphere" ? 1 : 0;
  if (wanted == 0) throw ModelError("unknown shape '" + shape + "': use box, cylinder or sphere");
  if (size.size() != wanted)
    throw ModelError("a " + shape + " has " + std::to_string(wanted) + " sizes (" +
                     (shape == "box"        ? "x, y, z extents"
                      : shape == "cylinder" ? "radius, length"
                                            : "radius") +
                     "), not " + std::to_string(size.size()));
  for (double s : size)
    if (!(s > 0) || !std::isfinite(s)) throw ModelError("object '" + name + "': sizes must be positive and finite");
  auto& objects = w.session->world().objects;
  for (const auto& o : objects)
    if (o.name == name) throw ModelError("the world has an object '" + name + "' already: remove() it first");
  const Shape s = shape == "box"        ? Shape::box(size[0], size[1], size[2])
                  : shape == "cylinder" ? Shape::cylinder(size[0], size[1])
                                        : Shape::sphere(size[0]);
  objects.push_back({name, pose_from(pose, "object pose"), s, {}});
}

}  // namespace

// What the manager answers: admissions, log records, run outcomes, whether a task can start.
static void bind_answers(py::module_& m) {
  py::class_<Admission>(m, "Admission", "The answer to a request: admitted (true), queued or refused, and why.")
      .def_readonly("id", &Admission::id, "The run's id (also for queued and refused requests).")
      .def_property_readonly(
          "status", [](const Admission& a) { return status_name(a.status); }, "running (admitted), queued or refused.")
      .def_readonly("reason", &Admission::reason, "Why it was refused or is waiting.")
      .def("__bool__", [](const Admission& a) { return static_cast<bool>(a); })
      .def("__repr__", [](const Admission& a) {
        return "<Admission #" + std::to_string(a.id) + " " + status_name(a.status) +
               (a.reason.empty() ? "" : ": " + a.reason) + ">";
      });
  py::class_<LogRecord>(m, "LogRecord", "One entry of the execution log.")
      .def_readonly("time", &LogRecord::time, "Manager time, s.")
      .def_readonly("event", &LogRecord::event, "queued, refused, admitted, message, ended or preempted.")
      .def_readonly("task", &LogRecord::task, "The run (or request) concerned.")
      .def_readonly("parent", &LogRecord::parent, "The macro task run it is in, or 0.")
      .def_readonly("name", &LogRecord::name, "The task's name (`macro/state` inside a macro task).")
      .def_readonly("chains", &LogRecord::chains, "admitted: granted; ended: released; preempted: lost.")
      .def_readonly("message", &LogRecord::message, "For message entries: the message.")
      .def_readonly("status", &LogRecord::status, "For ended entries: how it ended.")
      .def_readonly("detail", &LogRecord::detail, "The reason or note.")
      .def("__repr__", [](const LogRecord& r) {
        return "<LogRecord " + seconds(r.time) + " #" + std::to_string(r.task) + " " + r.name + " " + r.event +
               (r.status.empty() ? "" : " " + r.status) + ">";
      });
  py::class_<RunOutcome>(m, "RunOutcome", "What Session.run found.")
      .def_readonly("id", &RunOutcome::id, "The run.")
      .def_readonly("status", &RunOutcome::status, "How it ended (completed, failed, recovered, ...).")
      .def_readonly("reason", &RunOutcome::reason, "Why, when it did not complete.")
      .def_readonly("time", &RunOutcome::time, "Simulated seconds it took.")
      .def_readonly("collisions", &RunOutcome::collisions,
                    "Control periods in which the robot touched an obstacle or itself (FCL).")
      .def_readonly("first_collision", &RunOutcome::first_collision, "What touched what, first.")
      .def("__bool__", [](const RunOutcome& o) { return o.status == "completed"; })
      .def("__repr__", [](const RunOutcome& o) {
        return "<RunOutcome #" + std::to_string(o.id) + " " + o.status + " after " + seconds(o.time) +
               (o.reason.empty() ? "" : ": " + o.reason) + ">";
      });
  py::class_<Startable>(m, "Startable", "Whether a task could be admitted now (its parameters aside), and why not.")
      .def_readonly("can_start", &Startable::can_start)
      .def_readonly("reason", &Startable::reason)
      .def("__bool__", [](const Startable& s) { return s.can_start; })
      .def("__repr__", [](const Startable& s) {
        return s.can_start ? std::string("<Startable: it can start>")
                           : "<Startable: it cannot start: " + s.reason + ">";
      });
}

// The session's world.
static void bind_world(py::module_& m) {
  py::class_<World>(m, "World", "The session's world: objects (obstacles and things to grasp) and people.")
      .def("add_object", &put_object, py::arg("name"), py::arg("shape"), py::arg("size"), py::arg("pose"),
           "Puts an object in the world: shape box (size: x, y, z extents), cylinder (radius, length along z) or "
           "sphere (radius), at `pose` (a position (3,) or a 4x4 transform).")
      .def(
          "add_person",
          [](World& w, const std::string& name, const py::object& position, const py::object& velocity) {
            Session::Use use(*w.session);
            auto& people = w.session->world().people;
            people.erase(std::remove_if(people.begin(), people.end(), [&](const Person& p) { return p.name == name; }),
                         people.end());
            people.push_back({name, vector3_from(position, "person position")});
            w.session->walking().erase(name);
            if (!velocity.is_none()) {
              const auto v =
                  vector3_from(py::make_tuple(velocity.cast<py::sequence>()[0], velocity.cast<py::sequence>()[1], 0.0),
                               "person velocity (vx, vy)");
              w.session->walking()[name] = v.head<2>();
            }
          },
          py::arg("name"), py::arg("position"), py::arg("velocity") = py::none(),
          "Puts (or moves) a person at `position`, walking at velocity (vx, vy) m/s when given.")
      .def(
          "add_table",
          [](World& w, double ahead, double cup_radius, bool in_reach) {
            Session::Use use(*w.session);
            auto& objects = w.session->world().objects;
            for (const char* name : {"table", "cup", "vase"})
              for (const auto& existing : objects)
                if (existing.name == name) throw ModelError("the world has an object '" + existing.name + "' already");
            const auto& model = w.session->robot().model;
            const auto& context = w.session->matrix()->context;
            const JointVector<R> q = w.session->sim().state().position;
            double raised = 0;
            WorldState table;
            if (in_reach && context.grasping && context.planner) {
              py::gil_scoped_release release;  // grasp and stand searches: up to seconds on a big robot
              table = scenario::table_world_in_reach(model, q, ahead, *context.grasping, *context.planner, cup_radius,
                                                     &raised);
            } else {
              table = scenario::table_world(model, q, ahead, cup_radius);
            }
            for (auto& o : table.objects) objects.push_back(std::move(o));
            return raised;
          },
          py::arg("ahead") = 0.0, py::arg("cup_radius") = 0.014, py::arg("in_reach") = true,
          "The demos' pick-and-place world: a table beside the right arm, its cup level with 0.6 of the right "
          "shoulder's height as it is now and `ahead` m further forward (14 mm radius fits the humanoid's hand), "
          "and a vase behind. With `in_reach` (and the matrix's planning and grasping skills) the table is raised "
          "in 5 cm steps until the hand's grasp of the cup is one the arm reaches from a stand "
          "(scenario::table_world_in_reach); returns the raise in metres (0 when none was needed or none works).")
      .def(
          "place_for",
          [](const World& w) {
            Session::Use use(*w.session);
            return to_numpy(scenario::place_for(w.session->world()));
          },
          "Where pick-and-place puts the cup: 25 cm further along the table.")
      .def(
          "remove",
          [](World& w, const std::string& name) {
            Session::Use use(*w.session);
            auto& world = w.session->world();
            const auto before = world.objects.size() + world.people.size();
            world.objects.erase(std::remove_if(world.objects.begin(), world.objects.end(),
                                               [&](const WorldObject& o) { return o.name == name; }),
                                world.objects.end());
            world.people.erase(std::remove_if(world.people.begin(), world.people.end(),
                                              [&](const Person& p) { return p.name == name; }),
                               world.people.end());
            w.session->walking().erase(name);
            return before != world.objects.size() + world.people.size();
          },
          py::arg("name"), "Removes the object or person `name`; False when there is none.")
      .def_property_readonly(
          "objects",
          [](const World& w) {
            Session::Use use(*w.session);
            py::list out;
            for (const auto& o : w.session->world().objects) out.append(object_dict(w.session->robot().model, o));
            return out;
          },
          "The objects: dicts with name, pose (4x4), shape and held_by (the hand's chain, or None).")
      .def_property_readonly(
          "people",
          [](const World& w) {
            Session::Use use(*w.session);
            py::dict out;
            for (const auto& p : w.session->world().people) out[py::str(p.name)] = to_numpy(p.position);
            return out;
          },
          "The people: name -> position.");
}

// The session.
static void bind_session_class(py::module_& m) {
  py::class_<Session, std::shared_ptr<Session>>(
      m, "Session",
      "A robot in a simulator with its world and the execution manager running the matrix's tasks: request "
      "them, step the simulation, read what happened.")
      .def(py::init<std::shared_ptr<Matrix>, bool, double, const py::object&, bool, bool, std::size_t, double,
                    std::size_t, std::size_t>(),
           py::arg("matrix"), py::arg("dynamic") = false, py::arg("period") = 0.0, py::arg("position") = py::none(),
           py::arg("record") = true, py::arg("check_collisions") = true, py::arg("planning_threads") = 0,
           py::arg("step_budget") = 0.0, py::arg("capacity") = 256, py::arg("log_capacity") = 16384,
           "The matrix's robot at `position` (default: its rest posture) in the kinematic simulator (period 5 ms) "
           "or, when `dynamic`, Simbody's (2 ms, computed-torque tracking). Every period is checked with FCL for "
           "contact with the world and self-collision (check_collisions) and recorded for the replay page "
           "(record). planning_threads > 0 plans off the control thread; step_budget (s) ends a task whose step "
           "takes longer.")
      .def_property_readonly(
          "robot",
          [](const Session& s) {
            Session::Use use(s);
            return s.matrix()->robot;
          },
          "The robot.")
      .def_property_readonly("matrix", &Session::matrix, "The matrix whose tasks it runs.")
      .def_property_readonly("dynamic", &Session::dynamic, "True in Simbody's simulator.")
      .def_property_readonly(
          "time",
          [](const Session& s) {
            Session::Use use(s);
            return s.sim().time();
          },
          "Simulated time, s.")
      .def_property_readonly(
          "period",
          [](const Session& s) {
            Session::Use use(s);
            return s.sim().step_size();
          },
          "The control period, s.")
      .def_property_readonly(
          "position",
          [](const Session& s) {
            Session::Use use(s);
            return to_numpy(s.sim().state().position);
          },
          "The robot's joint positions.")
      .def_property_readonly(
          "velocity",
          [](const Session& s) {
            Session::Use use(s);
            return to_numpy(s.sim().state().velocity);
          },
          "The robot's joint velocities.")
      .def_property_readonly(
          "base",
          [](const Session& s) {
            Session::Use use(s);
            const auto& b = s.sim().state().base;
            return py::make_tuple(b.x, b.y, b.yaw);
          },
          "The base pose (x, y, yaw).")
      .def_property_readonly(
          "world", [](const std::shared_ptr<Session>& s) { return World{s}; }, "The world (objects, people).")
      .def_property(
          "support",
          [](const Session& s) {
            Session::Use use(s);
            return s.support;
          },
          [](Session& s, const std::string& object) {
            Session::Use use(s);
            s.support = object;
          },
          "The object a held object may rest on without counting as a collision (default: table).")
      .def_property_readonly(
          "collisions",
          [](const Session& s) {
            Session::Use use(s);
            return s.collisions();
          },
          "Control periods so far in which the robot touched an obstacle or itself.")
      .def_property_readonly(
          "first_collision",
          [](const Session& s) {
            Session::Use use(s);
            return s.first_collision();
          },
          "What touched what, first.")
      .def(
          "request",
          [](Session& s, const py::object& task, const py::object& parameters, const py::object& priority, bool preempt,
             bool queue, double timeout, const py::kwargs& more) {
            Session::Use use(s);
            py::dict p = parameters.is_none() ? py::dict() : py::dict(parameters);
            for (const auto& [k, v] : more) p[k] = v;
            return s.request(task, p, priority, preempt, queue, timeout);
          },
          py::arg("task"), py::arg("parameters") = py::none(), py::kw_only(), py::arg("priority") = py::none(),
          py::arg("preempt") = false, py::arg("queue") = false, py::arg("timeout") = 1e9,
          "Requests a run of `task` (a matrix task's name, an Entry, a TaskHandle or a Python task) with its "
          "parameters (a dict, or keyword arguments). priority (default: the task's) and preempt take chains from "
          "runs of lower priority; queue waits (timeout s) instead of being refused. Returns the Admission; a "
          "refusal is an answer, not an exception.")
      .def(
          "step",
          [](Session& s, const py::object& seconds) {
            Session::Use use(s);
            s.simulate(seconds.is_none() ? 1 : s.periods(seconds.cast<double>()), 0);
          },
          py::arg("seconds") = py::none(), "Simulates `seconds` (default: one control period).")
      .def(
          "run_until_done",
          [](Session& s, TaskId id, double limit) {
            Session::Use use(s);
            s.simulate(s.periods(limit), id);
            return status_name(s.manager().status(id));
          },
          py::arg("id"), py::arg("limit") = 120.0,
          "Simulates until run `id` ends or `limit` s pass; returns its status.")
      .def(
          "run",
          [](Session& s, const py::object& task, const py::object& parameters, const py::object& priority, bool preempt,
             double limit, const py::kwargs& more) {
            Session::Use use(s);
            py::dict p = parameters.is_none() ? py::dict() : py::dict(parameters);
            for (const auto& [k, v] : more) p[k] = v;
            return s.run(task, p, priority, preempt, limit);
          },
          py::arg("task"), py::arg("parameters") = py::none(), py::kw_only(), py::arg("priority") = py::none(),
          py::arg("preempt") = false, py::arg("limit") = 120.0,
          "Requests `task` and simulates until it ends (or `limit` s pass): its RunOutcome.")
      .def(
          "status",
          [](Session& s, TaskId id) {
            Session::Use use(s);
            return status_name(s.manager().status(id));
          },
          py::arg("id"),
          "Where run `id` stands: queued, running, completed, failed, recovered, preempted, force-quit, refused, "
          "timed-out or unknown.")
      .def(
          "reason",
          [](Session& s, TaskId id) {
            Session::Use use(s);
            return s.manager().reason(id);
          },
          py::arg("id"), "Why run `id` failed or was refused, or what it recovered from.")
      .def(
          "outputs",
          [](Session& s, TaskId id) {
            Session::Use use(s);
            return parameters_to_dict(s.manager().outputs(id));
          },
          py::arg("id"), "The outputs of run `id` (the grasped object, the reached pose).")
      .def(
          "preempt",
          [](Session& s, TaskId id) {
            Session::Use use(s);
            return s.manager().preempt(id);
          },
          py::arg("id"), "Ends run `id` as preempted at the next tick; False when it is not running.")
      .def(
          "force_quit",
          [](Session& s, TaskId id) {
            Session::Use use(s);
            return s.manager().force_quit(id);
          },
          py::arg("id"), "Ends run `id` as force-quit at the next tick; False when it is not running.")
      .def(
          "running",
          [](Session& s) {
            Session::Use use(s);
            py::list out;
            s.manager().for_each_running([&](TaskId id, const std::string& name, ChainSet granted, TaskId parent) {
              py::dict d;
              d["id"] = id;
              d["name"] = name;
              d["chains"] = chain_names(s.robot().model, granted);
              d["parent"] = parent;
              out.append(d);
            });
            return out;
          },
          "The runs alive: dicts with id, name, chains and parent.")
      .def(
          "holder",
          [](Session& s, const std::string& chain) {
            Session::Use use(s);
            return s.manager().holder(s.robot().model.chains.at(chain));
          },
          py::arg("chain"), "The run holding `chain`, or 0.")
      .def_property_readonly(
          "idle",
          [](Session& s) {
            Session::Use use(s);
            return s.manager().idle();
          },
          "True when nothing runs, waits or is posted.")
      .def(
          "can_start",
          [](Session& s, const std::string& name) {
            Session::Use use(s);
            const auto snapshot = s.matrix()->matrix.snapshot();
            return snapshot->can_start(snapshot->at(name), s.sim().state(), s.world(), s.manager().chains_in_use());
          },
          py::arg("name"),
          "Whether task `name` could be admitted now, its parameters aside, and why not (its chains held, a "
          "precondition false, not applicable on this robot).")
      .def(
          "startable",
          [](Session& s) {
            Session::Use use(s);
            std::vector<std::string> names;
            const auto snapshot = s.matrix()->matrix.snapshot();
            for (const auto& e : snapshot->tasks())
              if (snapshot->can_start(e, s.sim().state(), s.world(), s.manager().chains_in_use()).can_start)
                names.push_back(e.task->name());
            return names;
          },
          "The tasks that could be admitted now.")
      .def("log", &Session::log, "The execution log (LogRecord list).")
      .def("trace", &Session::trace, "The execution log as text, a line per entry.")
      .def(
          "timeline_svg",
          [](Session& s, const std::string& path) {
            Session::Use use(s);
            write_timeline_svg_file(path, s.manager().log(), s.robot().model.chains);
          },
          py::arg("path"), "Draws the log as a timeline, a row per chain (SVG).")
      .def("replay_page", &Session::replay_page, py::arg("path"), py::arg("title") = "", py::arg("three_module") = "",
           "Writes the replay page: the robot in 3D beside its timeline, to open in a browser. three.js comes from "
           "`three_module`, the environment variable TASKMATRIX_THREE_MODULE, or the build tree.")
      .def_property_readonly(
          "tick_stats",
          [](const Session& s) {
            Session::Use use(s);
            py::dict d;
            d["ticks"] = s.ticks;
            d["last"] = s.tick_last;
            d["max"] = s.tick_max;
            d["mean"] = s.ticks ? s.tick_total / static_cast<double>(s.ticks) : 0.0;
            return d;
          },
          "The manager's tick, wall-clock s (last, max, mean over ticks): what Python tasks' steps cost.");
}

void bind_session(py::module_& m) {
  bind_answers(m);
  bind_world(m);
  bind_session_class(m);
}

}  // namespace taskmatrix::python
