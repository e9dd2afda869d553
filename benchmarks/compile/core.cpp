// Compile-time benchmark, set 1: the core a scheduler-side user includes (Eigen only), instantiated
// for Humanoid26 and for RuntimeRobot: conditions (piece 1), forward kinematics and IK (2), a
// canned task run in the kinematic simulator (3); see exercise_core.hpp.
// scripts/compile_time.py times it against a translation unit of the dependencies' headers alone.
#include "exercise_core.hpp"
