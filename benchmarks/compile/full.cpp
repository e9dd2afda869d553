// Compile-time benchmark, set 3: what a whole application includes (the taskmatrix program, the
// demos): the core and io (pieces 1-4), then the matrix XML (5), the execution manager with a
// macro task (6), the FCL collision model (7), OMPL planning and FCL grasping as skills (8) and
// the Simbody dynamic simulator (9), instantiated for Humanoid26 and for RuntimeRobot.
// scripts/compile_time.py times it against a translation unit of the dependencies' headers alone.
#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/collision/grasp_skill.hpp>
#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/sim/dynamic_simulator.hpp>
#include <taskmatrix/simbody/dynamic_model.hpp>

#include "exercise_io.hpp"

#if TASKMATRIX_COMPILE_WITH_INSTANCES
#include <taskmatrix/instances/collision.hpp>
#include <taskmatrix/instances/exec.hpp>
#include <taskmatrix/instances/matrix_file.hpp>
#include <taskmatrix/instances/planning.hpp>
#include <taskmatrix/instances/simbody.hpp>
/// Every layer but the core and io (declared by the exercise headers) for robot `R`.
#define TASKMATRIX_COMPILE_DECLARE_FULL(R)    \
  TASKMATRIX_DECLARE_EXEC_INSTANCES(R)        \
  TASKMATRIX_DECLARE_MATRIX_FILE_INSTANCES(R) \
  TASKMATRIX_DECLARE_COLLISION_INSTANCES(R)   \
  TASKMATRIX_DECLARE_PLANNING_INSTANCES(R) TASKMATRIX_DECLARE_SIMBODY_INSTANCES(R)
TASKMATRIX_COMPILE_DECLARE_FULL(taskmatrix::robots::Humanoid26)
TASKMATRIX_COMPILE_DECLARE_FULL(taskmatrix::RuntimeRobot)
#endif

namespace taskmatrix::compile_benchmark {

/// Piece 5: a task matrix loaded from a file, with the built-in procedures.
template <class R>
std::size_t matrix_file(const RobotModel<R>& model, const std::string& path) {
  TaskMatrix<R> matrix(model);
  io::MatrixContext<R> context(model, taskmatrix::installed_robot(model.name));
  io::add_builtin_procedures(context);
  io::load_matrix(matrix, path, context);
  return matrix.snapshot()->tasks().size();
}

/// Piece 6: the execution manager running a task of a matrix and a macro task made in C++.
template <class R>
int manager(const RobotModel<R>& model, const TaskMatrix<R>& matrix, const std::string& task) {
  KinematicSimulator<R> sim(model, 0.001, RobotState<R>(model));
  WorldState world;
  ExecutionManager<R> manager(model, sim.state(), world, ManagerOptions{16, 1024, 0.001});
  const auto step = matrix.snapshot()->at(task).task;
  const auto machine = MacroBuilder<R>("twice")
                           .state("first", step)
                           .state("second", step)
                           .final()
                           .on_start()
                           .execute("first")
                           .on("first", "task-complete")
                           .execute("second")
                           .build();
  const Admission one = manager.request(step);
  const Admission two = manager.request(machine);
  auto command = sim.hold();
  manager.service();
  manager.tick(sim.time(), command);
  sim.step(command);
  return static_cast<int>(one.id + two.id);
}

/// Piece 7: self-collision of the robot from its exclusions file.
template <class R>
bool collision_check(const RobotModel<R>& model) {
  collision::CollisionModel<R> check(
      model, collision::read_collision_exclusions(model, taskmatrix::installed_robot(model.name)));
  const RobotState<R> state(model);
  check.update(state.position, state.base);
  return check.self_collision();
}

/// Piece 8: the planning and grasping skills a matrix's procedural tasks use.
template <class R>
bool skills(const RobotModel<R>& model) {
  io::MatrixContext<R> context(model, taskmatrix::installed_robot(model.name));
  context.planner = std::make_shared<planning::PlanningSkill<R>>(model, taskmatrix::installed_robot(model.name));
  context.grasping = std::make_shared<collision::GraspSkill<R>>(model, taskmatrix::installed_robot(model.name));
  const RobotState<R> state(model);
  return context.planner->valid(state.position, state.base, WorldState{}, nullptr);
}

/// Piece 9: a step of the Simbody dynamic simulator.
template <class R>
double dynamics(const RobotModel<R>& model) {
  DynamicSimulator<R> sim(model, 0.001, RobotState<R>(model));
  sim.step(sim.hold());
  return sim.time();
}

}  // namespace taskmatrix::compile_benchmark

#if TASKMATRIX_COMPILE_PIECE_WANTED(5)
template std::size_t taskmatrix::compile_benchmark::matrix_file(
    const taskmatrix::RobotModel<taskmatrix::robots::Humanoid26>&, const std::string&);
template std::size_t taskmatrix::compile_benchmark::matrix_file(const taskmatrix::RobotModel<taskmatrix::RuntimeRobot>&,
                                                                const std::string&);
#endif
#if TASKMATRIX_COMPILE_PIECE_WANTED(6)
template int taskmatrix::compile_benchmark::manager(const taskmatrix::RobotModel<taskmatrix::robots::Humanoid26>&,
                                                    const taskmatrix::TaskMatrix<taskmatrix::robots::Humanoid26>&,
                                                    const std::string&);
template int taskmatrix::compile_benchmark::manager(const taskmatrix::RobotModel<taskmatrix::RuntimeRobot>&,
                                                    const taskmatrix::TaskMatrix<taskmatrix::RuntimeRobot>&,
                                                    const std::string&);
#endif
#if TASKMATRIX_COMPILE_PIECE_WANTED(7)
template bool taskmatrix::compile_benchmark::collision_check(
    const taskmatrix::RobotModel<taskmatrix::robots::Humanoid26>&);
template bool taskmatrix::compile_benchmark::collision_check(const taskmatrix::RobotModel<taskmatrix::RuntimeRobot>&);
#endif
#if TASKMATRIX_COMPILE_PIECE_WANTED(8)
template bool taskmatrix::compile_benchmark::skills(const taskmatrix::RobotModel<taskmatrix::robots::Humanoid26>&);
template bool taskmatrix::compile_benchmark::skills(const taskmatrix::RobotModel<taskmatrix::RuntimeRobot>&);
#endif
#if TASKMATRIX_COMPILE_PIECE_WANTED(9)
template double taskmatrix::compile_benchmark::dynamics(const taskmatrix::RobotModel<taskmatrix::robots::Humanoid26>&);
template double taskmatrix::compile_benchmark::dynamics(const taskmatrix::RobotModel<taskmatrix::RuntimeRobot>&);
#endif
