# "Must not compile" tests: each case is a target outside ALL; its ctest builds it and passes only
# when the compiler stops with exactly one error, the expected static_assert identifier.
set(_tm_failtests
  "1 TASKMATRIX_ROBOT_TRAITS_MISSING_SCALAR"
  "2 TASKMATRIX_ROBOT_SCALAR_NOT_FLOATING_POINT"
  "3 TASKMATRIX_ROBOT_TRAITS_MISSING_DOF"
  "4 TASKMATRIX_ROBOT_DOF_INVALID"
  "5 TASKMATRIX_ROBOT_TRAITS_MISSING_NAME"
  "6 TASKMATRIX_ROBOT_TRAITS_MISSING_JOINT_NAMES"
  "7 TASKMATRIX_ROBOT_JOINT_NAMES_WRONG_SIZE"
  "8 TASKMATRIX_ROBOT_TRAITS_MISSING_KINEMATICS_POLICY"
  "9 TASKMATRIX_ROBOT_TRAITS_MISSING_COLLISION_POLICY"
  "10 TASKMATRIX_ROBOT_TRAITS_MISSING_DYNAMICS_POLICY"
  "11 TASKMATRIX_CONDITION_CALLABLE_SIGNATURE"
  "12 TASKMATRIX_ROBOT_TRAITS_MISSING_CHAIN_MAP_FILE")

# The control case compiles in the normal build, so a broken harness cannot pass as "fails".
add_executable(failtest_control robot_traits_failtest.cpp)
target_link_libraries(failtest_control PRIVATE TaskMatrix::io taskmatrix_warnings)
target_compile_definitions(failtest_control PRIVATE TASKMATRIX_FAILTEST=0)

foreach(_tm_case IN LISTS _tm_failtests)
  separate_arguments(_tm_case)
  list(GET _tm_case 0 _tm_number)
  list(GET _tm_case 1 _tm_identifier)
  set(_tm_target failtest_${_tm_number})
  add_executable(${_tm_target} EXCLUDE_FROM_ALL robot_traits_failtest.cpp)
  target_link_libraries(${_tm_target} PRIVATE TaskMatrix::io)
  target_compile_definitions(${_tm_target} PRIVATE TASKMATRIX_FAILTEST=${_tm_number})
  add_test(NAME "failtest_${_tm_identifier}"
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=${_tm_target}
                   -DIDENTIFIER=${_tm_identifier} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_one_error.cmake)
  set_tests_properties("failtest_${_tm_identifier}" PROPERTIES
    RESOURCE_LOCK build_tree
    LABELS failtest
    COST 10)
endforeach()
