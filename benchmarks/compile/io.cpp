// Compile-time benchmark, set 2: the core (pieces 1-3, exercise_core.hpp) and io (piece 4: the
// URDF and chain-map loader, posture and trajectory-set files; pugixml, urdfdom), instantiated
// for Humanoid26 and for RuntimeRobot. scripts/compile_time.py times it against a translation
// unit of the dependencies' headers alone.
#include "exercise_io.hpp"
