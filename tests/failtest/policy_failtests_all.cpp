// Every case of policy_failtest.cpp in one compilation (tests/failtest/CMakeLists.txt,
// expect_errors.cmake): it must fail with exactly one error per case, each case's static_assert
// identifier exactly once, so no mistake is silent and none brings a cascade.
#define TASKMATRIX_POLICY_FAILTESTS_ALL
#define TASKMATRIX_FAILTEST 101
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 102
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 103
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 104
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 105
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 106
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 107
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 108
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 109
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 110
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 201
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 202
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 203
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 204
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 205
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 206
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 207
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 208
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 209
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 210
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 211
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 212
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 301
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 302
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 303
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 304
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 305
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 306
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 307
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 308
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 309
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 310
#include "policy_failtest.cpp"
#undef TASKMATRIX_FAILTEST

int main() { return 0; }
