// What Python costs (issue 18, docs/python.md): one control period driven from Python against the
// same period in C++, and a task written in Python against the same task in C++, on the same robot
// (humanoid26, loaded as RuntimeRobot, as the module loads it) in the same kinematic simulator.
//
// The Python side is the taskmatrix module itself, imported into an interpreter this binary embeds
// (pybind11's embed): `session.step()` is called through the CPython API, as a Python loop's call
// is (less the loop's own ~20 ns per iteration). Its period does what the C++ period here does:
// service, tick, simulate, forward kinematics, carry held objects (Session(..., record=False,
// check_collisions=False): no recording, no FCL, which the C++ side does not do either).
//
// - BM_Period/cpp/idle, BM_Period/python/idle: nothing running: the binding's own cost (argument
//   parsing, releasing and taking back the GIL).
// - BM_Period/cpp/task, BM_Period/python/task: one task holding the head, writing one joint every
//   period: a C++ TaskRun, and a taskmatrix.Task subclass in Python (each step takes the GIL and
//   calls its step(run), which reads the run's data and sets the joint).
// - BM_Tick/cpp_task, BM_Tick/python_task: the manager's tick alone with that task (manual time: the
//   tick's wall-clock, Session.tick_stats on the Python side).
//
// Checks (a failure fails the run): the task is still running at the end and has held its joint
// where it commands it; the periods counted on the Python side are those asked for.
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/skill/grasping.hpp>

#include <pybind11/embed.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>

namespace py = pybind11;
using namespace taskmatrix;
using R = RuntimeRobot;

namespace {

constexpr double period = 0.005;  // the module's kinematic simulator's
constexpr double held = 0.05;     // rad: where the task holds neck_tilt

const RobotModel<R>& humanoid() {
  static const RobotModel<R> model = io::load_robot_model<R>(installed_robot("humanoid26"));
  return model;
}

// The C++ task: holds the head's tilt joint at `held`, every period.
class Hold final : public Task<R> {
public:
  Hold() : Task<R>("hold", TaskClass::procedural, "head", ParameterSchema{}) {}
  class Run final : public TaskRun<R> {
  public:
    explicit Run(int joint) : joint_(joint) {}
    StepResult step(TaskContext<R>&, GuardedCommand<R>& command, Outbox&) override {
      command.set(joint_, held);
      return StepResult::running();
    }

  private:
    int joint_;
  };
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& m, const Parameters&) const override {
    return std::make_unique<Run>(m.joint_index("neck_tilt"));
  }
};

// The C++ side: what Session does each period, without recording or FCL.
struct CppSession {
  CppSession()
      : sim(humanoid(), period),
        manager(humanoid(), sim.state(), world, ManagerOptions{256, 16384, period}),
        command(sim.hold()),
        kinematics(humanoid()) {}
  void step() {
    manager.service();
    manager.tick(sim.time(), command);
    sim.step(command);
    robot_kinematics<R>::forward(humanoid(), kinematics, sim.state().position, sim.state().base);
    carry_held_objects(humanoid(), kinematics, world);
  }
  WorldState world;
  KinematicSimulator<R> sim;
  ExecutionManager<R> manager;
  RobotCommand<R> command;
  robot_kinematics_data<R> kinematics;
};

const char* const python_side = R"PY(
import taskmatrix as tm

class Hold(tm.Task):
    def __init__(self):
        super().__init__("hold", chains="head")

    def start(self, run):
        run.data["joint"] = run.joint("neck_tilt")

    def step(self, run):
        run.set(run.data["joint"], 0.05)
        return tm.RUNNING

def make(with_task):
    session = tm.Session(tm.Matrix(tm.humanoid26()), record=False, check_collisions=False)
    run = session.request(Hold()) if with_task else None
    return session, run
)PY";

void BM_Period_Cpp(benchmark::State& state) {
  CppSession s;
  const bool with_task = state.range(0) != 0;
  TaskId id = 0;
  if (with_task) id = s.manager.request(std::make_shared<const Hold>()).id;
  for (auto _ : state) s.step();
  const int joint = humanoid().joint_index("neck_tilt");
  // Google Benchmark's first, short runs leave no time to get there (the simulator eases in: 5 s is plenty).
  const bool there = state.iterations() < 1000 || std::abs(s.sim.state().position(joint) - held) < 1e-3;
  if (with_task && (s.manager.status(id) != TaskStatus::running || !there))
    bench::fail(state, std::string("the C++ task is not holding neck_tilt at 0.05 rad: it is ") +
                           status_name(s.manager.status(id)) + ", the joint at " +
                           std::to_string(s.sim.state().position(joint)));
  state.SetLabel(with_task ? "C++ task on the head" : "idle");
}

void BM_Period_Python(benchmark::State& state) {
  const bool with_task = state.range(0) != 0;
  py::dict scope;
  py::exec(python_side, scope);
  const py::tuple made = scope["make"](with_task);
  const py::object session = made[0];
  const py::object step = session.attr("step");
  for (auto _ : state) step();
  const long ticks = session.attr("tick_stats")["ticks"].cast<long>();
  if (ticks != static_cast<long>(state.iterations())) bench::fail(state, "the session did not step once per call");
  if (with_task) {
    const auto id = made[1].attr("id");
    const double q = session.attr("position")[py::int_(humanoid().joint_index("neck_tilt"))].cast<double>();
    const bool there = state.iterations() < 1000 || std::abs(q - held) < 1e-3;  // as BM_Period_Cpp
    if (session.attr("status")(id).cast<std::string>() != "running" || !there)
      bench::fail(state, "the Python task is not holding neck_tilt at 0.05 rad");
  }
  state.SetLabel(with_task ? "Python task on the head" : "idle");
}

void BM_Tick_CppTask(benchmark::State& state) {
  CppSession s;
  const TaskId id = s.manager.request(std::make_shared<const Hold>()).id;
  s.step();
  for (auto _ : state) {
    s.manager.service();
    const auto started = std::chrono::steady_clock::now();
    s.manager.tick(s.sim.time(), s.command);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    s.sim.step(s.command);
  }
  if (s.manager.status(id) != TaskStatus::running) bench::fail(state, "the C++ task stopped");
}

void BM_Tick_PythonTask(benchmark::State& state) {
  py::dict scope;
  py::exec(python_side, scope);
  const py::tuple made = scope["make"](true);
  const py::object session = made[0];
  const py::object step = session.attr("step");
  step();
  for (auto _ : state) {
    step();
    state.SetIterationTime(session.attr("tick_stats")["last"].cast<double>());
  }
  if (session.attr("status")(made[1].attr("id")).cast<std::string>() != "running")
    bench::fail(state, "the Python task stopped");
}

BENCHMARK(BM_Period_Cpp)->Arg(0)->Arg(1)->Name("BM_Period/cpp")->ArgName("task");
BENCHMARK(BM_Period_Python)->Arg(0)->Arg(1)->Name("BM_Period/python")->ArgName("task");
BENCHMARK(BM_Tick_CppTask)->UseManualTime()->Name("BM_Tick/cpp_task");
BENCHMARK(BM_Tick_PythonTask)->UseManualTime()->Name("BM_Tick/python_task");

}  // namespace

int main(int argc, char** argv) {
  py::scoped_interpreter interpreter;
  py::module_::import("sys").attr("path").attr("insert")(0, TASKMATRIX_PYTHON_DIR);
  return bench::run_main(argc, argv);
}
