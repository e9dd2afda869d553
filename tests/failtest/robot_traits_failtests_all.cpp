// Every case of robot_traits_failtest.cpp in one compilation (tests/failtest/CMakeLists.txt,
// expect_errors.cmake): it must fail with exactly one error per case, each case's static_assert
// identifier exactly once, so no mistake is silent and none brings a cascade.
#define TASKMATRIX_TRAITS_FAILTESTS_ALL
#define TASKMATRIX_FAILTEST 1
#include "robot_traits_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 2
#include "robot_traits_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 3
#include "robot_traits_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 4
#include "robot_traits_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 5
#include "robot_traits_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 6
#include "robot_traits_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 7
#include "robot_traits_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 8
#include "robot_traits_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 9
#include "robot_traits_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 10
#include "robot_traits_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 11
#include "robot_traits_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 12
#include "robot_traits_failtest.cpp"
#undef TASKMATRIX_FAILTEST

int main() { return 0; }
