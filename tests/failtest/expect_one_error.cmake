# Builds TARGET in BUILD_DIR and passes only when the build fails with exactly one compiler error
# whose text contains IDENTIFIER: one mistake, one message.
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${TARGET}
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
set(all "${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "${TARGET} compiled, but it must not")
endif()
string(REGEX MATCHALL "error:" errors "${all}")
list(LENGTH errors count)
string(FIND "${all}" "${IDENTIFIER}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${TARGET} failed without ${IDENTIFIER}:\n${all}")
endif()
if(NOT count EQUAL 1)
  message(FATAL_ERROR "${TARGET} gave ${count} errors, expected exactly one (${IDENTIFIER}):\n${all}")
endif()
message(STATUS "${TARGET}: the one error is ${IDENTIFIER}")
