# Runs PROGRAM and passes only when it exits with code 1 (a crash or a 0 fails).
execute_process(COMMAND ${PROGRAM} --benchmark_min_time=0.001 RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc STREQUAL "1")
  message(FATAL_ERROR "${PROGRAM} exited '${rc}', not 1: a failed benchmark check must fail the run\n${err}")
endif()
message("${PROGRAM} exited 1, as a failed check must: ${err}")
