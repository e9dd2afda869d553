// Compile-time benchmark: the one translation unit that defines the opt-in compiled instances
// (include/taskmatrix/instances/) that the sets declare when compiled with
// TASKMATRIX_COMPILE_WITH_INSTANCES=1, for Humanoid26 and RuntimeRobot. scripts/compile_time.py
// reports its one-off cost in its own row. It is also a documented example of the one
// translation unit a program adds when it opts in.
#include <taskmatrix/runtime_robot.hpp>

#include <humanoid26/humanoid26.hpp>

#include <taskmatrix/instances/collision.hpp>
#include <taskmatrix/instances/core.hpp>
#include <taskmatrix/instances/exec.hpp>
#include <taskmatrix/instances/io.hpp>
#include <taskmatrix/instances/matrix_file.hpp>
#include <taskmatrix/instances/planning.hpp>
#include <taskmatrix/instances/simbody.hpp>

// Every layer's instances, for both robots.
TASKMATRIX_DEFINE_CORE_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DEFINE_IO_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DEFINE_EXEC_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DEFINE_MATRIX_FILE_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DEFINE_COLLISION_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DEFINE_PLANNING_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DEFINE_SIMBODY_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DEFINE_CORE_INSTANCES(taskmatrix::RuntimeRobot)
TASKMATRIX_DEFINE_IO_INSTANCES(taskmatrix::RuntimeRobot)
TASKMATRIX_DEFINE_EXEC_INSTANCES(taskmatrix::RuntimeRobot)
TASKMATRIX_DEFINE_MATRIX_FILE_INSTANCES(taskmatrix::RuntimeRobot)
TASKMATRIX_DEFINE_COLLISION_INSTANCES(taskmatrix::RuntimeRobot)
TASKMATRIX_DEFINE_PLANNING_INSTANCES(taskmatrix::RuntimeRobot)
TASKMATRIX_DEFINE_SIMBODY_INSTANCES(taskmatrix::RuntimeRobot)
