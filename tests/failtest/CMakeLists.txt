# "Must not compile" tests: the cases of one kind are one target outside ALL; its ctest builds it and
# passes only when the compiler stops with exactly one error per case, each case's static_assert
# identifier exactly once (expect_errors.cmake).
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

# One compilation holds every case (robot_traits_failtests_all.cpp): 12 cases cost one compile.
set(_tm_traits_identifiers "")
foreach(_tm_case IN LISTS _tm_failtests)
  separate_arguments(_tm_case)
  list(GET _tm_case 1 _tm_identifier)
  list(APPEND _tm_traits_identifiers ${_tm_identifier})
endforeach()
string(REPLACE ";" "," _tm_traits_identifiers_arg "${_tm_traits_identifiers}")
add_executable(failtest_traits EXCLUDE_FROM_ALL robot_traits_failtests_all.cpp)
target_link_libraries(failtest_traits PRIVATE TaskMatrix::io)
add_test(NAME failtest_traits
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=failtest_traits
                 "-DIDENTIFIERS=${_tm_traits_identifiers_arg}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_errors.cmake)
set_tests_properties(failtest_traits PROPERTIES RESOURCE_LOCK build_tree LABELS failtest COST 10)

# The robot policies: one case per thing a kinematics (1xx), collision (2xx) or dynamics (3xx)
# policy must provide (policy_failtest.cpp); the same harness.
set(_tm_policy_failtests
  "101 TASKMATRIX_KINEMATICS_POLICY_MISSING_DATA"
  "102 TASKMATRIX_KINEMATICS_POLICY_DATA_NOT_CONSTRUCTIBLE"
  "103 TASKMATRIX_KINEMATICS_POLICY_MISSING_FORWARD"
  "104 TASKMATRIX_KINEMATICS_POLICY_MISSING_FRAME"
  "105 TASKMATRIX_KINEMATICS_POLICY_FRAME_TYPE"
  "106 TASKMATRIX_KINEMATICS_POLICY_MISSING_POSE"
  "107 TASKMATRIX_KINEMATICS_POLICY_POSE_TYPE"
  "108 TASKMATRIX_KINEMATICS_POLICY_MISSING_JACOBIAN"
  "109 TASKMATRIX_KINEMATICS_POLICY_MISSING_POSE_AND_JACOBIAN"
  "110 TASKMATRIX_KINEMATICS_POLICY_POSE_AND_JACOBIAN_TYPE"
  "201 TASKMATRIX_ROBOT_HAS_NO_COLLISION_MODEL"
  "202 TASKMATRIX_COLLISION_POLICY_NOT_CONSTRUCTIBLE"
  "203 TASKMATRIX_COLLISION_POLICY_MISSING_UPDATE"
  "204 TASKMATRIX_COLLISION_POLICY_MISSING_UPDATE_FROM_KINEMATICS"
  "205 TASKMATRIX_COLLISION_POLICY_MISSING_SET_WORLD"
  "206 TASKMATRIX_COLLISION_POLICY_MISSING_IN_COLLISION"
  "207 TASKMATRIX_COLLISION_POLICY_MISSING_COLLISIONS"
  "208 TASKMATRIX_COLLISION_POLICY_MISSING_SELF_COLLISION"
  "209 TASKMATRIX_COLLISION_POLICY_MISSING_WORLD_COLLISION"
  "210 TASKMATRIX_COLLISION_POLICY_MISSING_DISTANCE"
  "211 TASKMATRIX_COLLISION_POLICY_MISSING_HAND_LINKS"
  "212 TASKMATRIX_COLLISION_POLICY_MISSING_DESCRIBE"
  "301 TASKMATRIX_ROBOT_HAS_NO_DYNAMIC_MODEL"
  "302 TASKMATRIX_DYNAMICS_POLICY_NOT_CONSTRUCTIBLE"
  "303 TASKMATRIX_DYNAMICS_POLICY_MISSING_SET_STATE"
  "304 TASKMATRIX_DYNAMICS_POLICY_MISSING_INVERSE_DYNAMICS"
  "305 TASKMATRIX_DYNAMICS_POLICY_MISSING_SYSTEM"
  "306 TASKMATRIX_DYNAMICS_POLICY_MISSING_FORCES"
  "307 TASKMATRIX_DYNAMICS_POLICY_MISSING_STATE"
  "308 TASKMATRIX_DYNAMICS_POLICY_MISSING_REALIZE_TOPOLOGY"
  "309 TASKMATRIX_DYNAMICS_POLICY_MISSING_JOINT_BODY"
  "310 TASKMATRIX_DYNAMICS_POLICY_MISSING_BASE_BODY")

add_executable(failtest_policies_control policy_failtest.cpp)
target_link_libraries(failtest_policies_control PRIVATE TaskMatrix::taskmatrix taskmatrix_warnings)
target_compile_definitions(failtest_policies_control PRIVATE TASKMATRIX_FAILTEST=0)

# One compilation holds every case (policy_failtests_all.cpp): 32 cases cost one compile, not 32.
set(_tm_policy_identifiers "")
foreach(_tm_case IN LISTS _tm_policy_failtests)
  separate_arguments(_tm_case)
  list(GET _tm_case 1 _tm_identifier)
  list(APPEND _tm_policy_identifiers ${_tm_identifier})
endforeach()
string(REPLACE ";" "," _tm_policy_identifiers_arg "${_tm_policy_identifiers}")
add_executable(failtest_policies EXCLUDE_FROM_ALL policy_failtests_all.cpp)
target_link_libraries(failtest_policies PRIVATE TaskMatrix::taskmatrix)
add_test(NAME failtest_policies
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=failtest_policies
                 "-DIDENTIFIERS=${_tm_policy_identifiers_arg}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_errors.cmake)
set_tests_properties(failtest_policies PROPERTIES RESOURCE_LOCK build_tree LABELS failtest COST 10)
