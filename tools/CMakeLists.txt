# Programs that regenerate checked-in robot files (not needed at run time).
if(TARGET TaskMatrix::collision AND TARGET TaskMatrix::io)
  add_executable(generate_collision_exclusions generate_collision_exclusions.cpp)
  target_link_libraries(generate_collision_exclusions PRIVATE taskmatrix_warnings TaskMatrix::collision TaskMatrix::io
                        TaskMatrix::robots)
endif()

# taskmatrix: the Task Selection Interface (a shell over the matrix, the manager and a simulator).
find_package(CLI11 QUIET CONFIG)
if(CLI11_FOUND AND TARGET TaskMatrix::exec AND TARGET TaskMatrix::planning AND TARGET TaskMatrix::collision AND TARGET TaskMatrix::simbody)
  add_executable(taskmatrix_cli taskmatrix_cli.cpp)
  set_target_properties(taskmatrix_cli PROPERTIES OUTPUT_NAME taskmatrix)  # the program is `taskmatrix`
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
