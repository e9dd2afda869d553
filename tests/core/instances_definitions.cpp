// The one translation unit of test_instances that defines the opt-in compiled instances
// (include/taskmatrix/instances/) that core/instances_test.cpp declares.
#include <taskmatrix/runtime_robot.hpp>

#include <humanoid26/humanoid26.hpp>

#include <taskmatrix/instances/core.hpp>
#include <taskmatrix/instances/io.hpp>

TASKMATRIX_DEFINE_CORE_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DEFINE_IO_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DEFINE_CORE_INSTANCES(taskmatrix::RuntimeRobot)
TASKMATRIX_DEFINE_IO_INSTANCES(taskmatrix::RuntimeRobot)
