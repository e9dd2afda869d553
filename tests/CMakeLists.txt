find_package(Catch2 REQUIRED)
include(Catch)

add_library(taskmatrix_catch_main STATIC main.cpp)
target_link_libraries(taskmatrix_catch_main PUBLIC Catch2::Catch2)

# Where the shared third-party robot lives (outside the project, never copied in).
set(TASKMATRIX_SHARED_ROBOTS_DIR "${PROJECT_SOURCE_DIR}/../shared/robots" CACHE PATH "Shared robots folder")

# taskmatrix_test(name sources... LINK targets...)
# The sources of one executable compile as one translation unit (CMake's unity build): the
# robots' templates are instantiated, and the dependencies' headers parsed, once per executable
# rather than once per file, which was most of the suite's build time. Helpers in one file must not
# share a name with another's. One file's cases: `test_matrix -# '[#online_additions_test]'`.
function(taskmatrix_test name)
  cmake_parse_arguments(ARG "" "" "LINK" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  target_link_libraries(${name} PRIVATE taskmatrix_catch_main taskmatrix_warnings taskmatrix_demo TaskMatrix::io TaskMatrix::robots ${ARG_LINK})
  target_compile_definitions(${name} PRIVATE
    TASKMATRIX_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    TASKMATRIX_SHARED_ROBOTS_DIR="${TASKMATRIX_SHARED_ROBOTS_DIR}"
    TASKMATRIX_TEST_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

# The robot-generic layers, grouped by what they link.
taskmatrix_test(test_core core/chain_table_test.cpp core/robot_model_test.cpp condition/condition_test.cpp
                sim/kinematic_simulator_test.cpp motion/joint_trajectory_test.cpp motion/operational_trajectory_test.cpp
                motion/bvh_test.cpp io/robot_loader_test.cpp)
# test_bvh: motion capture read and retargeted (issue 17), in test_core (it needs no adapter).
add_test(NAME test_bvh COMMAND test_core "-#" "[#bvh_test]")
taskmatrix_test(test_dynamics simbody/dynamic_model_test.cpp simbody/balance_test.cpp motion/retiming_test.cpp skill/kinematics_test.cpp
                sim/dynamic_simulator_test.cpp LINK TaskMatrix::simbody TaskMatrix::exec)
# test_balance: static balance (issue 17), in test_dynamics (it needs the Simbody model to compare with).
add_test(NAME test_balance COMMAND test_dynamics "-#" "[#balance_test]")
taskmatrix_test(test_skills collision/collision_model_test.cpp collision/grasp_test.cpp collision/force_closure_test.cpp
                collision/mesh_test.cpp planning/planner_test.cpp
                skill/locomotion_test.cpp skill/base_placement_test.cpp task/canned_postural_test.cpp task/procedural_test.cpp
                policies/policies_test.cpp skill/mimic_joints_test.cpp
                LINK taskmatrix_demo_instances TaskMatrix::planning TaskMatrix::collision TaskMatrix::simbody TaskMatrix::exec)
# test_policies: the robot policies plugged in (counting, Simbody and no-collision robots; issue
# 13). Its cases live in test_skills (they link the same adapters, and one translation unit fewer
# saves a minute of the suite's build); this entry runs them by their file's tag.
add_test(NAME test_policies COMMAND test_skills "-#" "[#policies_test]")
# test_force_closure: grasp quality (issue 17), likewise in test_skills.
add_test(NAME test_force_closure COMMAND test_skills "-#" "[#force_closure_test]")
# The scheduler, macro tasks and the allocation-free tick. The counting allocator stays a
# translation unit of its own, as it says: in one with the tests, the compiler sees through it.
set_source_files_properties(exec/counting_allocator.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
taskmatrix_test(test_exec exec/execution_manager_test.cpp exec/priority_test.cpp mdm/macro_task_test.cpp
                exec/tick_allocation_test.cpp exec/counting_allocator.cpp LINK TaskMatrix::exec)
# The manager on a real control loop (issue 15): planning on the manager's workers while a loop
# paced by the wall clock ticks (test_async_planning runs those cases), and the ControlLoop with
# its watchdog. An executable of its own, so ThreadSanitizer (scripts/long-checks.sh) builds one
# small translation unit for it.
taskmatrix_test(test_realtime exec/async_planning_test.cpp exec/control_loop_test.cpp exec/imitation_test.cpp
                LINK TaskMatrix::exec TaskMatrix::planning TaskMatrix::collision)
add_test(NAME test_async_planning COMMAND test_realtime "-#" "[#async_planning_test]")
# test_imitation: the imitative mode (issue 17), a capture stream followed in the control loop.
add_test(NAME test_imitation COMMAND test_realtime "-#" "[#imitation_test]")
taskmatrix_test(test_viz viz/timeline_test.cpp viz/replay_page_test.cpp viz/trajectory_plot_test.cpp LINK TaskMatrix::viz)
# The declarations here, the definitions in another translation unit: those of
# taskmatrix_demo_instances, which the demos and the heavier tests use too.
taskmatrix_test(test_instances core/instances_test.cpp LINK taskmatrix_demo_instances)

# The Simbody NDEBUG trap, in a -DNDEBUG -O2 build whatever the build type.
add_executable(test_simbody_ndebug simbody/ndebug_test.cpp)
target_link_libraries(test_simbody_ndebug PRIVATE taskmatrix_warnings TaskMatrix::io TaskMatrix::simbody TaskMatrix::robots)
target_compile_options(test_simbody_ndebug PRIVATE -O2)
target_compile_definitions(test_simbody_ndebug PRIVATE NDEBUG)
add_test(NAME simbody_ndebug_O2_runs_a_model COMMAND test_simbody_ndebug)

# The shared robots as published (../shared/robots, never copied into the project): the Unitree H1,
# and the G1 (floating root commented out, mesh collision geometry). One executable for both files
# (they share RuntimeRobot's templates), its own main (robots/shared_robots_main.cpp): the first
# argument picks one robot, whose absence from the shared folder exits 77 (skipped, saying why).
# The main first: in the one unity translation unit its CATCH_CONFIG_RUNNER precedes every catch.hpp.
add_executable(test_shared_robots robots/shared_robots_main.cpp robots/unitree_h1_test.cpp robots/unitree_g1_test.cpp)
set_target_properties(test_shared_robots PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
target_link_libraries(test_shared_robots PRIVATE Catch2::Catch2 taskmatrix_warnings taskmatrix_demo_instances TaskMatrix::io
                      TaskMatrix::simbody TaskMatrix::planning TaskMatrix::collision TaskMatrix::exec)
target_compile_definitions(test_shared_robots PRIVATE
  TASKMATRIX_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  TASKMATRIX_PROJECT_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots"
  TASKMATRIX_SHARED_ROBOTS_DIR="${TASKMATRIX_SHARED_ROBOTS_DIR}"
  TASKMATRIX_TEST_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
foreach(_tm_robot h1 g1)
  add_test(NAME unitree_${_tm_robot} COMMAND test_shared_robots ${_tm_robot})
  set_tests_properties(unitree_${_tm_robot} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
# The taskmatrix program on the shared robots loaded at run time (--urdf, --chains, --robot-dir):
# tests/tools/<robot>_session.txt against its .expect; skipped, saying why, without ../shared.
if(TARGET taskmatrix_cli)
  foreach(_tm_robot h1 g1)
    if(_tm_robot STREQUAL "h1")
      set(_tm_urdf ${TASKMATRIX_SHARED_ROBOTS_DIR}/unitree_h1/h1.urdf)
      set(_tm_exclusions "")
    else()
      set(_tm_urdf ${TASKMATRIX_SHARED_ROBOTS_DIR}/unitree_g1/g1_29dof_with_hand_rev_1_0.urdf)
      set(_tm_exclusions ";--exclusions;${CMAKE_CURRENT_SOURCE_DIR}/data/unitree_g1.exclusions.xml")
    endif()
    add_test(NAME taskmatrix_cli_${_tm_robot}
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:taskmatrix_cli> -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/tools/${_tm_robot}_session.txt
                     -DEXPECT=${CMAKE_CURRENT_SOURCE_DIR}/tools/${_tm_robot}_session.expect -DEXIT_CODE=0 -DREQUIRE=${_tm_urdf}
                     "-DARGS=--urdf;${_tm_urdf};--chains;${CMAKE_CURRENT_SOURCE_DIR}/data/unitree_${_tm_robot}.chains.xml;--robot-dir;${CMAKE_CURRENT_SOURCE_DIR}/data/unitree_${_tm_robot};--matrix;${PROJECT_SOURCE_DIR}/robots/demos.matrix.xml${_tm_exclusions}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli_test.cmake)
    set_tests_properties(taskmatrix_cli_${_tm_robot} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  endforeach()
endif()
add_subdirectory(failtest)

# Outside consumers: against an installed copy, and through add_subdirectory.
foreach(_tm_mode installed subdirectory)
  add_test(NAME package_consumer_${_tm_mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${_tm_mode} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_${_tm_mode}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer_test.cmake)
  # COST: a fresh build has no timings, so ctest would start the longest tests last; these first.
  set_tests_properties(package_consumer_${_tm_mode} PROPERTIES LABELS package TIMEOUT 600 COST 60)
endforeach()

# A user's own robot from the install (tests/package/own_robot_test.cmake): the installed tools and
# the scenario layer on a robot folder outside the source and the install. Label `long`: its
# outside build instantiates everything for two robots (minutes), so scripts/long-checks.sh runs
# it, not scripts/test.sh.
add_test(NAME package_own_robot
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_own_robot
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package/own_robot_test.cmake)
set_tests_properties(package_own_robot PROPERTIES LABELS "package;long" TIMEOUT 1200 COST 60)

# Plugins: a real one (the facing seed task) and two that must be refused.
add_library(taskmatrix_facing_plugin MODULE plugins/facing_plugin.cpp)
target_link_libraries(taskmatrix_facing_plugin PRIVATE TaskMatrix::taskmatrix taskmatrix_warnings)
set_target_properties(taskmatrix_facing_plugin PROPERTIES CXX_VISIBILITY_PRESET hidden PREFIX "")
add_library(taskmatrix_no_entry_plugin MODULE plugins/bad_plugins.cpp)
target_link_libraries(taskmatrix_no_entry_plugin PRIVATE TaskMatrix::taskmatrix)
add_library(taskmatrix_bad_version_plugin MODULE plugins/bad_plugins.cpp)
target_link_libraries(taskmatrix_bad_version_plugin PRIVATE TaskMatrix::taskmatrix)
target_compile_definitions(taskmatrix_bad_version_plugin PRIVATE BAD_VERSION)
# Libraries whose static constructor writes a marker file: one with no entry point (refused before
# it is loaded: no marker), one that is a plugin (loaded: the marker appears).
add_library(taskmatrix_marker_plugin MODULE plugins/marker_plugin.cpp)
target_link_libraries(taskmatrix_marker_plugin PRIVATE TaskMatrix::taskmatrix)
add_library(taskmatrix_marker_entry_plugin MODULE plugins/marker_plugin.cpp)
target_link_libraries(taskmatrix_marker_entry_plugin PRIVATE TaskMatrix::taskmatrix)
target_compile_definitions(taskmatrix_marker_entry_plugin PRIVATE WITH_ENTRY)
# The demos' replay pages in headless Chromium: ready, not blank, and the robot moves
# (viz/replay_render.cmake, viz/check_replay_png.py). Skipped, saying why, without Chromium.
if(TASKMATRIX_BUILD_EXAMPLES)
  find_program(TASKMATRIX_CHROMIUM NAMES chromium chromium-browser)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  foreach(_tm_page facing-and-waving pick-and-place-near)
    add_test(NAME replay_page_renders_${_tm_page}
             COMMAND ${CMAKE_COMMAND} -DCHROMIUM=${TASKMATRIX_CHROMIUM} -DPYTHON=${Python3_EXECUTABLE}
                     -DPAGE=${PROJECT_BINARY_DIR}/examples/${_tm_page}-replay.html -DWORK=${CMAKE_CURRENT_BINARY_DIR}/replay-${_tm_page}
                     -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/viz/check_replay_png.py -P ${CMAKE_CURRENT_SOURCE_DIR}/viz/replay_render.cmake)
    set_tests_properties(replay_page_renders_${_tm_page} PROPERTIES SKIP_RETURN_CODE 77 FIXTURES_REQUIRED replay_${_tm_page} COST 30)
  endforeach()
endif()
# The task matrix: its store, online additions (a thread edits it while the manager runs),
# plugins, and hostile input (issue 19): files (opening, confinement, plugins inspected before they
# load), structure (depth, size, time, URDF values), the XML layer (NUL, duplicates, DOCTYPE,
# names, encodings, ranges).
taskmatrix_test(test_matrix matrix/task_matrix_test.cpp matrix/persistent_map_test.cpp matrix/online_additions_test.cpp task/plugin_test.cpp
                io/hostile_files_test.cpp io/hostile_structure_test.cpp io/hostile_xml_test.cpp LINK taskmatrix_demo_instances TaskMatrix::exec ${CMAKE_DL_LIBS})
add_dependencies(test_matrix taskmatrix_facing_plugin taskmatrix_no_entry_plugin taskmatrix_bad_version_plugin
                 taskmatrix_marker_plugin taskmatrix_marker_entry_plugin)
target_compile_definitions(test_matrix PRIVATE
  TASKMATRIX_MARKER_PLUGIN="$<TARGET_FILE:taskmatrix_marker_plugin>"
  TASKMATRIX_MARKER_ENTRY_PLUGIN="$<TARGET_FILE:taskmatrix_marker_entry_plugin>"
  TASKMATRIX_FACING_PLUGIN="$<TARGET_FILE:taskmatrix_facing_plugin>"
  TASKMATRIX_NO_ENTRY_PLUGIN="$<TARGET_FILE:taskmatrix_no_entry_plugin>"
  TASKMATRIX_BAD_VERSION_PLUGIN="$<TARGET_FILE:taskmatrix_bad_version_plugin>")
# Task matrix files (the demos' machines are compared with include/taskmatrix/scenario/scenario.hpp,
# which needs Simbody), fault containment with the real skills, and the demos' ticks counted for
# allocations (every built-in task).
taskmatrix_test(test_matrix_file io/matrix_file_test.cpp exec/fault_containment_test.cpp
                exec/demo_allocation_test.cpp exec/counting_allocator.cpp
                LINK taskmatrix_demo_instances TaskMatrix::exec TaskMatrix::planning TaskMatrix::collision TaskMatrix::simbody ${CMAKE_DL_LIBS})
add_dependencies(test_matrix_file taskmatrix_facing_plugin)
target_compile_definitions(test_matrix_file PRIVATE TASKMATRIX_FACING_PLUGIN="$<TARGET_FILE:taskmatrix_facing_plugin>")

# The sequence planner (issue 17): effects, plans from goals over the demos' matrix, run with the
# real planning skill.
taskmatrix_test(test_sequence_planner sequence/sequence_planner_test.cpp
                LINK taskmatrix_demo_instances TaskMatrix::exec TaskMatrix::planning TaskMatrix::collision ${CMAKE_DL_LIBS})

# One matrix, three robots (paper VI-D): the demos' and Figure 2's matrix files on humanoid26,
# dualarm and the shared Unitree H1. Its own main: without the shared folder it still runs the two
# project robots and exits 0 on their result, saying why the H1 was left out (77 is kept as the
# skip code, as for unitree_h1).
add_executable(test_robot_independence robots/robot_independence_test.cpp)
target_link_libraries(test_robot_independence PRIVATE Catch2::Catch2 taskmatrix_warnings taskmatrix_demo_instances TaskMatrix::exec TaskMatrix::io TaskMatrix::planning
                      TaskMatrix::collision TaskMatrix::simbody TaskMatrix::robots)
target_compile_definitions(test_robot_independence PRIVATE
  TASKMATRIX_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  TASKMATRIX_SHARED_ROBOTS_DIR="${TASKMATRIX_SHARED_ROBOTS_DIR}"
  TASKMATRIX_TEST_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_test(NAME robot_independence COMMAND test_robot_independence)
set_tests_properties(robot_independence PROPERTIES SKIP_RETURN_CODE 77)
