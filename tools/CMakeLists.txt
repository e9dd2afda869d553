# taskmatrix: the Task Selection Interface (a shell over the matrix, the manager and a simulator).
find_package(CLI11 QUIET CONFIG)
if(CLI11_FOUND AND TARGET TaskMatrix::exec AND TARGET TaskMatrix::planning AND TARGET TaskMatrix::collision AND TARGET TaskMatrix::simbody)
  add_executable(taskmatrix_cli taskmatrix_cli.cpp)
  set_target_properties(taskmatrix_cli PROPERTIES OUTPUT_NAME taskmatrix)  # the program is `taskmatrix`
  # Installed, the program finds the install's robots folder from where it is, not the source tree's.
  file(RELATIVE_PATH _tm_robots_from_bin /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${TASKMATRIX_INSTALL_ROBOTSDIR})
  target_compile_definitions(taskmatrix_cli PRIVATE TASKMATRIX_CLI_ROBOTS_FROM_BIN="${_tm_robots_from_bin}")
  target_link_libraries(taskmatrix_cli PRIVATE taskmatrix_warnings taskmatrix_demo_instances CLI11::CLI11 TaskMatrix::exec TaskMatrix::viz TaskMatrix::io
                        TaskMatrix::robots TaskMatrix::planning TaskMatrix::collision TaskMatrix::simbody ${CMAKE_DL_LIBS})
  install(TARGETS taskmatrix_cli)
endif()
if(TARGET taskmatrix_cli AND TASKMATRIX_BUILD_TESTS)
  foreach(_tm_case session errors)
    if(_tm_case STREQUAL "session")
      set(_tm_exit 0)
    else()
      set(_tm_exit 1)
    endif()
    add_test(NAME taskmatrix_cli_${_tm_case}
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:taskmatrix_cli> -DSCRIPT=${PROJECT_SOURCE_DIR}/tests/tools/${_tm_case}.txt
                     -DEXPECT=${PROJECT_SOURCE_DIR}/tests/tools/${_tm_case}.expect -DEXIT_CODE=${_tm_exit}
                     "-DARGS=--matrix;${PROJECT_SOURCE_DIR}/robots/demos.matrix.xml"
                     -P ${PROJECT_SOURCE_DIR}/tests/tools/cli_test.cmake)
  endforeach()
endif()
if(TARGET taskmatrix_cli AND TASKMATRIX_BUILD_TESTS)
  add_test(NAME taskmatrix_robot_commands
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:taskmatrix_cli> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DSHARED_DIR=${PROJECT_SOURCE_DIR}/../shared -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/robot_commands
                   -P ${PROJECT_SOURCE_DIR}/tests/tools/robot_commands_test.cmake)
  set_tests_properties(taskmatrix_robot_commands PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:" TIMEOUT 300)
endif()
