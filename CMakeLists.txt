cmake_minimum_required(VERSION 3.16)
project(TaskMatrix VERSION 0.1.0 DESCRIPTION "A task matrix for humanoid robots" LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(_tm_top_level ON)
else()
  set(_tm_top_level OFF)
endif()
option(TASKMATRIX_BUILD_TESTS "Build the tests" ${_tm_top_level})
option(TASKMATRIX_BUILD_EXAMPLES "Build the examples" ${_tm_top_level})
option(TASKMATRIX_BUILD_BENCHMARKS "Build the benchmarks" OFF)
option(TASKMATRIX_BUILD_COMPILE_BENCHMARKS "Configure the compile-time benchmark (scripts/compile_time.py)" OFF)
option(TASKMATRIX_BUILD_TOOLS "Build the taskmatrix program and the robot-file generators" ${_tm_top_level})
option(TASKMATRIX_BUILD_PYTHON "Build the taskmatrix Python module (needs Python 3, pybind11 and numpy)" ${_tm_top_level})
option(TASKMATRIX_WERROR "Treat warnings as errors in the project's own targets" OFF)

if(_tm_top_level)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  find_program(TASKMATRIX_CCACHE ccache)
  if(TASKMATRIX_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${TASKMATRIX_CCACHE})
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/TaskMatrixDependencies.cmake)
taskmatrix_find_dependencies(QUIET)

set(TASKMATRIX_INSTALL_CMAKEDIR ${CMAKE_INSTALL_DATADIR}/cmake/TaskMatrix)
set(TASKMATRIX_INSTALL_ROBOTSDIR ${CMAKE_INSTALL_DATADIR}/taskmatrix/robots)
set(TASKMATRIX_INSTALL_VIZDIR ${CMAKE_INSTALL_INCLUDEDIR}/taskmatrix/viz)  # the replay page's script, with the headers

# --- The exported INTERFACE targets. No warning flags here: they are the user's to choose. ---
add_library(taskmatrix INTERFACE)
add_library(TaskMatrix::taskmatrix ALIAS taskmatrix)
target_include_directories(taskmatrix INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(taskmatrix INTERFACE cxx_std_17)
target_link_libraries(taskmatrix INTERFACE Eigen3::Eigen)
set(_tm_targets taskmatrix)

if(Simbody_FOUND)
  add_library(taskmatrix_simbody INTERFACE)
  add_library(TaskMatrix::simbody ALIAS taskmatrix_simbody)
  set_target_properties(taskmatrix_simbody PROPERTIES EXPORT_NAME simbody)
  target_link_libraries(taskmatrix_simbody INTERFACE taskmatrix SimTKsimbody SimTKmath SimTKcommon)
  list(APPEND _tm_targets taskmatrix_simbody)
endif()
if(fcl_FOUND AND assimp_FOUND AND Qhull_FOUND)
  add_library(taskmatrix_collision INTERFACE)
  add_library(TaskMatrix::collision ALIAS taskmatrix_collision)
  set_target_properties(taskmatrix_collision PROPERTIES EXPORT_NAME collision)
  # Meshes: read with assimp, made convex with qhull (the reentrant C library).
  target_link_libraries(taskmatrix_collision INTERFACE taskmatrix fcl assimp::assimp Qhull::qhull_r)
  list(APPEND _tm_targets taskmatrix_collision)
endif()
if(ompl_FOUND)
  add_library(taskmatrix_planning INTERFACE)
  add_library(TaskMatrix::planning ALIAS taskmatrix_planning)
  set_target_properties(taskmatrix_planning PROPERTIES EXPORT_NAME planning)
  target_link_libraries(taskmatrix_planning INTERFACE taskmatrix TaskMatrixDeps::ompl)
  list(APPEND _tm_targets taskmatrix_planning)
endif()
# Plugin libraries (task/plugin.hpp): inspected with libelf before dlopen.
if(TARGET TaskMatrixDeps::libelf)
  add_library(taskmatrix_plugin INTERFACE)
  add_library(TaskMatrix::plugin ALIAS taskmatrix_plugin)
  set_target_properties(taskmatrix_plugin PROPERTIES EXPORT_NAME plugin)
  target_link_libraries(taskmatrix_plugin INTERFACE taskmatrix TaskMatrixDeps::libelf ${CMAKE_DL_LIBS})
  list(APPEND _tm_targets taskmatrix_plugin)
else()
  message(STATUS "TaskMatrix: libelf not found: no TaskMatrix::plugin, no TaskMatrix::io (install Debian's libelf-dev)")
endif()
if(pugixml_FOUND AND urdfdom_FOUND AND TARGET taskmatrix_plugin)
  add_library(taskmatrix_io INTERFACE)
  add_library(TaskMatrix::io ALIAS taskmatrix_io)
  set_target_properties(taskmatrix_io PROPERTIES EXPORT_NAME io)
  # The matrix loader loads plugin libraries: TaskMatrix::plugin.
  target_link_libraries(taskmatrix_io INTERFACE taskmatrix taskmatrix_plugin pugixml::pugixml urdfdom::urdfdom_model
                        console_bridge::console_bridge)
  list(APPEND _tm_targets taskmatrix_io)
endif()

# The execution manager and macro tasks: their guards are muParser expressions.
if(muparser_FOUND)
  add_library(taskmatrix_exec INTERFACE)
  add_library(TaskMatrix::exec ALIAS taskmatrix_exec)
  set_target_properties(taskmatrix_exec PROPERTIES EXPORT_NAME exec)
  target_link_libraries(taskmatrix_exec INTERFACE taskmatrix muparser::muparser)
  list(APPEND _tm_targets taskmatrix_exec)

  # The pictures (viz/): timeline, replay page, trajectory plots, Graphviz drawings. The replay
  # page's script is a file beside its header, found through TASKMATRIX_VIZ_DIR (overridable at
  # run time by the environment variable of that name); installed, TaskMatrixConfig.cmake sets it.
  add_library(taskmatrix_viz INTERFACE)
  add_library(TaskMatrix::viz ALIAS taskmatrix_viz)
  set_target_properties(taskmatrix_viz PROPERTIES EXPORT_NAME viz)
  target_compile_definitions(taskmatrix_viz INTERFACE
    $<BUILD_INTERFACE:TASKMATRIX_VIZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/include/taskmatrix/viz">)
  target_link_libraries(taskmatrix_viz INTERFACE taskmatrix_exec)
  list(APPEND _tm_targets taskmatrix_viz)
endif()

# The project's robots: traits headers and their description files, found through
# TASKMATRIX_ROBOTS_DIR (overridable at run time by the environment variable of that name).
add_library(taskmatrix_robots INTERFACE)
add_library(TaskMatrix::robots ALIAS taskmatrix_robots)
set_target_properties(taskmatrix_robots PROPERTIES EXPORT_NAME robots)
target_include_directories(taskmatrix_robots INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/robots>
  $<INSTALL_INTERFACE:${TASKMATRIX_INSTALL_ROBOTSDIR}>)
# Installed, the folder is set by TaskMatrixConfig.cmake relative to where the package was put,
# so a relocated install (cmake --install --prefix elsewhere) still finds its robots.
target_compile_definitions(taskmatrix_robots INTERFACE
  $<BUILD_INTERFACE:TASKMATRIX_ROBOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/robots">)
target_link_libraries(taskmatrix_robots INTERFACE taskmatrix)
list(APPEND _tm_targets taskmatrix_robots)

# The scenario layer (include/taskmatrix/scenario/): the demos' table world, their task library
# and the run loop that checks every period with FCL, for any robot given by its files. It brings
# TaskMatrix::robots for the folder of the installed matrix files (demos.matrix.xml).
if(TARGET taskmatrix_exec AND TARGET taskmatrix_io AND TARGET taskmatrix_collision AND TARGET taskmatrix_planning
   AND TARGET taskmatrix_simbody)
  add_library(taskmatrix_scenario INTERFACE)
  add_library(TaskMatrix::scenario ALIAS taskmatrix_scenario)
  set_target_properties(taskmatrix_scenario PROPERTIES EXPORT_NAME scenario)
  target_link_libraries(taskmatrix_scenario INTERFACE taskmatrix_exec taskmatrix_io taskmatrix_collision
                        taskmatrix_planning taskmatrix_simbody taskmatrix_robots)
  list(APPEND _tm_targets taskmatrix_scenario)
endif()

# --- Install and export. ---
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY robots/ DESTINATION ${TASKMATRIX_INSTALL_ROBOTSDIR})
install(TARGETS ${_tm_targets} EXPORT TaskMatrixTargets)
install(EXPORT TaskMatrixTargets NAMESPACE TaskMatrix:: DESTINATION ${TASKMATRIX_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/TaskMatrixConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/TaskMatrixConfig.cmake
  INSTALL_DESTINATION ${TASKMATRIX_INSTALL_CMAKEDIR}
  PATH_VARS TASKMATRIX_INSTALL_ROBOTSDIR TASKMATRIX_INSTALL_VIZDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/TaskMatrixConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/TaskMatrixConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/TaskMatrixConfigVersion.cmake
              cmake/TaskMatrixDependencies.cmake
        DESTINATION ${TASKMATRIX_INSTALL_CMAKEDIR})

# --- The project's own targets: warnings on, and errors in CI. ---
if(TASKMATRIX_BUILD_TESTS OR TASKMATRIX_BUILD_EXAMPLES OR TASKMATRIX_BUILD_BENCHMARKS OR TASKMATRIX_BUILD_TOOLS OR
   TASKMATRIX_BUILD_PYTHON)
  add_library(taskmatrix_warnings INTERFACE)
  target_compile_options(taskmatrix_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${TASKMATRIX_WERROR}>:-Werror>)
endif()
if(TASKMATRIX_BUILD_TESTS)
  enable_testing()  # before the examples: some of them run as tests
endif()

# three.js for the replay pages (viz/replay_page.hpp), from the npm registry at build time, into
# the build tree (never into the sources). Target `threejs`; TASKMATRIX_THREE_MODULE is the file
# the pages inline. Without npm the demos say why they wrote no replay page.
if(TASKMATRIX_BUILD_TESTS OR TASKMATRIX_BUILD_EXAMPLES OR TASKMATRIX_BUILD_PYTHON)
  set(TASKMATRIX_THREE_VERSION 0.170.0 CACHE STRING "three.js version the replay pages inline")
  set(TASKMATRIX_THREE_MODULE ${CMAKE_BINARY_DIR}/web/node_modules/three/build/three.module.min.js)
  find_program(TASKMATRIX_NPM npm)
  if(TASKMATRIX_NPM)
    add_custom_command(OUTPUT ${TASKMATRIX_THREE_MODULE}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/web
      COMMAND ${TASKMATRIX_NPM} install --prefix ${CMAKE_BINARY_DIR}/web --no-audit --no-fund --no-save --loglevel=error
              three@${TASKMATRIX_THREE_VERSION}
      COMMAND ${CMAKE_COMMAND} -E touch_nocreate ${TASKMATRIX_THREE_MODULE}
      COMMENT "npm: three.js ${TASKMATRIX_THREE_VERSION} for the replay pages"
      VERBATIM)
    add_custom_target(threejs ALL DEPENDS ${TASKMATRIX_THREE_MODULE})
  else()
    message(STATUS "TaskMatrix: npm not found; the demos will write no replay page (install Debian's npm)")
    add_custom_target(threejs)
  endif()
endif()
# The demos' shared headers (the pick-and-place world, the scenarios, their pictures), used by the
# examples, the tests that run the demos and the taskmatrix program, by target (not exported).
if(TASKMATRIX_BUILD_TESTS OR TASKMATRIX_BUILD_EXAMPLES OR TASKMATRIX_BUILD_TOOLS OR TASKMATRIX_BUILD_PYTHON)
  add_library(taskmatrix_demo INTERFACE)
  target_include_directories(taskmatrix_demo INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/examples/common)
  target_link_libraries(taskmatrix_demo INTERFACE taskmatrix)
  # Every layer's instances for Humanoid26, DualArm and RuntimeRobot, compiled once
  # (examples/common/taskmatrix_demo/instances.hpp): linked by the programs and tests that include
  # that header. Built with the consumers' flags (same build), as the opt-in requires.
  add_library(taskmatrix_demo_instances STATIC
    examples/common/taskmatrix_demo/instances_humanoid26.cpp
    examples/common/taskmatrix_demo/instances_dualarm.cpp
    examples/common/taskmatrix_demo/instances_runtime_robot.cpp)
  target_link_libraries(taskmatrix_demo_instances PUBLIC taskmatrix_demo TaskMatrix::exec TaskMatrix::io TaskMatrix::robots
                        TaskMatrix::planning TaskMatrix::collision TaskMatrix::simbody PRIVATE taskmatrix_warnings)
  target_compile_definitions(taskmatrix_demo_instances INTERFACE TASKMATRIX_DEMO_INSTANCES)
  # Position-independent: the Python module (a shared object) links it too.
  set_target_properties(taskmatrix_demo_instances PROPERTIES POSITION_INDEPENDENT_CODE ON)  # tests/test_robots.hpp
endif()
if(TASKMATRIX_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(TASKMATRIX_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(TASKMATRIX_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(TASKMATRIX_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(TASKMATRIX_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(TASKMATRIX_BUILD_COMPILE_BENCHMARKS)
  add_subdirectory(benchmarks/compile)
endif()
