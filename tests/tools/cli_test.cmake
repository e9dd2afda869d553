# Runs the taskmatrix program on a script fed to its standard input and checks its exit code and
# that its output contains every line of the expectations file, in order.
#   cmake -DPROGRAM=... -DSCRIPT=... -DEXPECT=... -DEXIT_CODE=0 -DARGS="a;b" [-DREQUIRE=FILE] -P cli_test.cmake
# With REQUIRE, a missing FILE (a shared robot) prints "SKIPPED: ..." and runs nothing (the test's
# SKIP_REGULAR_EXPRESSION reports it as skipped).
if(DEFINED REQUIRE AND NOT EXISTS "${REQUIRE}")
  message("SKIPPED: ${REQUIRE} is not there (the shared robots live beside the project, never in it)")
  return()
endif()
execute_process(COMMAND ${PROGRAM} ${ARGS} INPUT_FILE ${SCRIPT} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE code)
message("${out}${err}")
if(NOT code EQUAL EXIT_CODE)
  message(FATAL_ERROR "taskmatrix exited with ${code}, expected ${EXIT_CODE}")
endif()
file(STRINGS ${EXPECT} expectations)
set(rest "${out}")
foreach(expected IN LISTS expectations)
  string(FIND "${rest}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the output lacks (after the previous expectation): ${expected}")
  endif()
  string(LENGTH "${expected}" length)
  math(EXPR at "${at} + ${length}")
  string(SUBSTRING "${rest}" ${at} -1 rest)
endforeach()
