#pragma once
// The project's own use of the opt-in compiled instances (include/taskmatrix/instances/,
// docs/adding-a-robot.md, "Compile time"): every layer's heavy templates for Humanoid26, DualArm
// and RuntimeRobot are declared `extern template` here and defined once, one robot per
// translation unit, in the static library taskmatrix_demo_instances (instances_*.cpp beside this
// file). The demos, the taskmatrix program and the heaviest test executables include this header
// first and link that library: each of them used to instantiate and compile the same matrix loader,
// execution manager, planner, collision and dynamic models again, which was most of the test
// command's build time. The code is the same templates; only where it is compiled changes.

#include <taskmatrix/runtime_robot.hpp>

#include <dualarm/dualarm.hpp>
#include <humanoid26/humanoid26.hpp>

#include <taskmatrix/instances/collision.hpp>
#include <taskmatrix/instances/core.hpp>
#include <taskmatrix/instances/exec.hpp>
#include <taskmatrix/instances/io.hpp>
#include <taskmatrix/instances/matrix_file.hpp>
#include <taskmatrix/instances/planning.hpp>
#include <taskmatrix/instances/simbody.hpp>

/// Declares (KW = TASKMATRIX_INSTANCE_DECLARE) or defines (KW = TASKMATRIX_INSTANCE_DEFINE) every
/// layer's instances for the robot R.
#define TASKMATRIX_DEMO_INSTANCES_WITH(KW, R)  \
  TASKMATRIX_CORE_INSTANCES_WITH(KW, R)        \
  TASKMATRIX_IO_INSTANCES_WITH(KW, R)          \
  TASKMATRIX_EXEC_INSTANCES_WITH(KW, R)        \
  TASKMATRIX_MATRIX_FILE_INSTANCES_WITH(KW, R) \
  TASKMATRIX_COLLISION_INSTANCES_WITH(KW, R)   \
  TASKMATRIX_PLANNING_INSTANCES_WITH(KW, R)    \
  TASKMATRIX_SIMBODY_INSTANCES_WITH(KW, R)

TASKMATRIX_DEMO_INSTANCES_WITH(TASKMATRIX_INSTANCE_DECLARE, taskmatrix::robots::Humanoid26)
TASKMATRIX_DEMO_INSTANCES_WITH(TASKMATRIX_INSTANCE_DECLARE, taskmatrix::robots::DualArm)
TASKMATRIX_DEMO_INSTANCES_WITH(TASKMATRIX_INSTANCE_DECLARE, taskmatrix::RuntimeRobot)
