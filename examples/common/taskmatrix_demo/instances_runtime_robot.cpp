// Every layer's instances for RuntimeRobot, compiled once for the demos, the taskmatrix
// program and the tests that include instances.hpp (one robot per file, so that the build's two
// jobs share the work).
#include <taskmatrix_demo/instances.hpp>

TASKMATRIX_DEMO_INSTANCES_WITH(TASKMATRIX_INSTANCE_DEFINE, taskmatrix::RuntimeRobot)
