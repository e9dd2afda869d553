add_executable(posture_replay posture_replay.cpp)
target_link_libraries(posture_replay PRIVATE taskmatrix_warnings TaskMatrix::io TaskMatrix::robots)
add_executable(look_at_task look_at_task.cpp)
target_link_libraries(look_at_task PRIVATE taskmatrix_warnings TaskMatrix::io TaskMatrix::robots)
if(TASKMATRIX_BUILD_TESTS)
  add_test(NAME example_look_at_task COMMAND look_at_task)
endif()
if(TASKMATRIX_BUILD_TESTS)
  add_test(NAME example_posture_replay COMMAND posture_replay dualarm)
endif()

# A task plugin and a program that loads it.
add_library(look_at_plugin MODULE look_at_plugin.cpp)
target_link_libraries(look_at_plugin PRIVATE taskmatrix_warnings TaskMatrix::taskmatrix)
set_target_properties(look_at_plugin PROPERTIES CXX_VISIBILITY_PRESET hidden PREFIX "")
add_executable(load_plugin load_plugin.cpp)
target_link_libraries(load_plugin PRIVATE taskmatrix_warnings TaskMatrix::io TaskMatrix::robots ${CMAKE_DL_LIBS})
add_dependencies(load_plugin look_at_plugin)
if(TASKMATRIX_BUILD_TESTS)
  add_test(NAME example_load_plugin COMMAND load_plugin $<TARGET_FILE:look_at_plugin>)
endif()

# The paper's demonstrations, run by the execution manager (the README's main command). They
# check their own outcome, so ctest runs each scenario as a test.
foreach(_tm_demo facing_and_waving pick_and_place)
  add_executable(${_tm_demo} ${_tm_demo}.cpp)
  target_link_libraries(${_tm_demo} PRIVATE taskmatrix_warnings taskmatrix_demo_instances TaskMatrix::exec TaskMatrix::viz TaskMatrix::io
                        TaskMatrix::robots TaskMatrix::planning TaskMatrix::collision TaskMatrix::simbody)
  # The replay page inlines three.js from the build tree.
  target_compile_definitions(${_tm_demo} PRIVATE TASKMATRIX_THREE_MODULE="${TASKMATRIX_THREE_MODULE}")
  add_dependencies(${_tm_demo} threejs)
endforeach()
if(TASKMATRIX_BUILD_TESTS)
  add_test(NAME example_facing_and_waving COMMAND facing_and_waving ${CMAKE_CURRENT_BINARY_DIR})
  foreach(_tm_scenario near far holding too-large)
    add_test(NAME example_pick_and_place_${_tm_scenario} COMMAND pick_and_place ${CMAKE_CURRENT_BINARY_DIR} ${_tm_scenario})
  endforeach()
  # They write the replay pages that tests/ renders in Chromium.
  set_tests_properties(example_facing_and_waving PROPERTIES FIXTURES_SETUP replay_facing-and-waving)
  set_tests_properties(example_pick_and_place_near PROPERTIES FIXTURES_SETUP replay_pick-and-place-near)
  # Facing-and-waving on the Unitree G1 as published (its STL meshes convex hulls in FCL), as
  # `scripts/demo.sh --robot g1` runs it; skipped, saying why, where ../shared is absent.
  set(TASKMATRIX_SHARED_ROBOTS_DIR "${PROJECT_SOURCE_DIR}/../shared/robots" CACHE PATH "Shared robots folder")
  set(_tm_g1 ${TASKMATRIX_SHARED_ROBOTS_DIR}/unitree_g1/g1_29dof_with_hand_rev_1_0.urdf)
  # Pick-and-place on it too: its Dex3 hands grasp (the chain map's <hand>), its table raised to
  # where its arm takes the cup.
  foreach(_tm_demo facing_and_waving pick_and_place)
    if(EXISTS ${_tm_g1})
      add_test(NAME example_${_tm_demo}_g1
               COMMAND ${_tm_demo} ${CMAKE_CURRENT_BINARY_DIR} g1 --urdf ${_tm_g1}
                       --chains ${PROJECT_SOURCE_DIR}/tests/data/unitree_g1.chains.xml
                       --robot-dir ${PROJECT_SOURCE_DIR}/tests/data/unitree_g1
                       --exclusions ${PROJECT_SOURCE_DIR}/tests/data/unitree_g1.exclusions.xml)
    else()
      add_test(NAME example_${_tm_demo}_g1
               COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: the G1 is not at ${_tm_g1} (the shared folder beside the project)")
      set_tests_properties(example_${_tm_demo}_g1 PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
    endif()
  endforeach()
endif()
# The same demos in the Simbody dynamic simulator.
if(TASKMATRIX_BUILD_TESTS)
  add_test(NAME example_facing_and_waving_dynamic COMMAND facing_and_waving ${CMAKE_CURRENT_BINARY_DIR} --dynamic)
  foreach(_tm_scenario near far holding too-large)
    add_test(NAME example_pick_and_place_${_tm_scenario}_dynamic COMMAND pick_and_place ${CMAKE_CURRENT_BINARY_DIR} ${_tm_scenario} --dynamic)
  endforeach()
endif()

# A user's own robot with its own kinematics policy (issue 13; docs/adding-a-robot.md, "Policies").
add_executable(custom_kinematics custom_kinematics/custom_kinematics.cpp)
target_link_libraries(custom_kinematics PRIVATE taskmatrix_warnings TaskMatrix::exec TaskMatrix::io
                      TaskMatrix::planning TaskMatrix::collision)
target_compile_definitions(custom_kinematics PRIVATE
  TASKMATRIX_CUSTOM_KINEMATICS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/custom_kinematics")
if(TASKMATRIX_BUILD_TESTS)
  add_test(NAME example_custom_kinematics COMMAND custom_kinematics)
endif()

# A robot in another process over a local socket, driven by the ControlLoop as a real robot's
# driver would be; its watchdog trips when the robot freezes (issue 15; docs/execution.md).
find_package(Threads REQUIRED)
add_executable(hardware_loopback hardware_loopback/hardware_loopback.cpp)
target_link_libraries(hardware_loopback PRIVATE taskmatrix_warnings TaskMatrix::exec TaskMatrix::io TaskMatrix::robots
                      Threads::Threads)
if(TASKMATRIX_BUILD_TESTS)
  add_test(NAME example_hardware_loopback COMMAND hardware_loopback)
  set_tests_properties(example_hardware_loopback PROPERTIES PASS_REGULAR_EXPRESSION "all checks passed")
endif()

# The imitative mode: a BVH clip played as a live feed into a run the ControlLoop steps (issue 17;
# docs/motion-capture.md).
add_executable(imitate imitate.cpp)
target_link_libraries(imitate PRIVATE taskmatrix_warnings TaskMatrix::exec TaskMatrix::io TaskMatrix::robots
                      Threads::Threads)
if(TASKMATRIX_BUILD_TESTS)
  add_test(NAME example_imitate COMMAND imitate)
  set_tests_properties(example_imitate PROPERTIES PASS_REGULAR_EXPRESSION "all checks passed")
endif()

# The README's C++ blocks, compiled and run as written (scripts/readme_code.py makes one program of
# them): the README cannot drift from the library.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_FOUND AND TARGET TaskMatrix::scenario)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/readme_code.cpp
                     COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/readme_code.py ${PROJECT_SOURCE_DIR}/README.md
                             ${CMAKE_CURRENT_BINARY_DIR}/readme_code.cpp
                     DEPENDS ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/scripts/readme_code.py
                     COMMENT "README.md: its C++ blocks as one program")
  add_executable(readme_code ${CMAKE_CURRENT_BINARY_DIR}/readme_code.cpp)
  target_link_libraries(readme_code PRIVATE taskmatrix_warnings taskmatrix_demo_instances TaskMatrix::scenario)
  if(TASKMATRIX_BUILD_TESTS)
    add_test(NAME readme_code COMMAND readme_code)
    set_tests_properties(readme_code PROPERTIES PASS_REGULAR_EXPRESSION "completed after")
  endif()
endif()
