# Builds TARGET in BUILD_DIR and passes only when the build fails with exactly one compiler error
# per identifier in IDENTIFIERS (comma-separated), each identifier's static_assert exactly once: many
# mistakes in one compilation, one message each.
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${TARGET}
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
set(all "${out}${err}")
string(REPLACE "," ";" IDENTIFIERS "${IDENTIFIERS}")
if(rc EQUAL 0)
  message(FATAL_ERROR "${TARGET} compiled, but it must not")
endif()
string(REGEX MATCHALL "error:" errors "${all}")
list(LENGTH errors count)
list(LENGTH IDENTIFIERS expected)
foreach(identifier IN LISTS IDENTIFIERS)
  string(REGEX MATCHALL "static assertion failed: ${identifier}:" found "${all}")
  list(LENGTH found times)
  if(NOT times EQUAL 1)
    message(FATAL_ERROR "${TARGET}: ${identifier} appears ${times} times, expected once:\n${all}")
  endif()
endforeach()
if(NOT count EQUAL expected)
  message(FATAL_ERROR "${TARGET} gave ${count} errors, expected exactly ${expected} (one per case):\n${all}")
endif()
message(STATUS "${TARGET}: ${count} errors, each identifier once")
