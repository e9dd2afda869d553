#pragma once
/// \file instances.hpp
/// Opt-in compiled instances: the common part of the per-layer headers of this folder.
///
/// TaskMatrix is header-only: every translation unit that uses a class template of ours for a
/// robot `R` instantiates it (and compiles it) again. A program can instead compile the heavy
/// templates once, in one translation unit of its own, and tell every other one not to:
///
///     // in every translation unit that uses the robot (after the robot's header):
///     #include <taskmatrix/instances/core.hpp>
///     TASKMATRIX_DECLARE_CORE_INSTANCES(MyRobot)   // extern template ...;
///
///     // in exactly one translation unit of the program (instances.cpp):
///     #include <taskmatrix/instances/core.hpp>
///     TASKMATRIX_DEFINE_CORE_INSTANCES(MyRobot)    // template ...;
///
/// One pair of macros per layer, so that a core-only user pulls no FCL, OMPL or Simbody:
/// core.hpp (Eigen), io.hpp (pugixml, urdfdom), exec.hpp (muParser; the matrix, the execution
/// manager, macro tasks, the matrix XML loader), collision.hpp (FCL), planning.hpp (OMPL),
/// simbody.hpp (Simbody). Each macro takes the robot's traits type, one name without commas
/// (use an alias for a template robot), and is used at global scope. Nothing changes for a
/// program that uses none of them. The declarations only save what the compiler would have
/// instantiated and generated for the listed templates; a definition compiled with other flags
/// than the users' (NDEBUG, -O) is the user's responsibility, as for any library.
///
/// Ready-made for the project's robots and RuntimeRobot, e.g.:
///
///     TASKMATRIX_DECLARE_CORE_INSTANCES(taskmatrix::RuntimeRobot)
///     TASKMATRIX_DECLARE_CORE_INSTANCES(taskmatrix::robots::Humanoid26)

/// The keyword(s) of an explicit instantiation declaration (the users' translation units).
#define TASKMATRIX_INSTANCE_DECLARE extern template
/// The keyword of an explicit instantiation definition (the one translation unit).
#define TASKMATRIX_INSTANCE_DEFINE template
