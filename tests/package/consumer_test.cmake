# Configures, builds and runs tests/package/consumer against TaskMatrix, either installed from
# BUILD_DIR into a fresh prefix (MODE=installed) or through add_subdirectory (MODE=subdirectory).
# Inputs: MODE, SOURCE_DIR, BUILD_DIR, WORK_DIR.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(consumer ${SOURCE_DIR}/tests/package/consumer)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()

set(launcher)
find_program(ccache ccache)
if(ccache)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${ccache})
endif()

# The consumer checks packaging, not speed: -O1 keeps its builds short.
list(APPEND launcher "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG")

if(MODE STREQUAL "installed")
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
  run(${CMAKE_COMMAND} -S ${consumer} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
      -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix ${launcher})
else()
  run(${CMAKE_COMMAND} -S ${consumer} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
      -DTASKMATRIX_SOURCE_DIR=${SOURCE_DIR} ${launcher})
endif()
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j 2)
run(${WORK_DIR}/build/core_only)
run(${WORK_DIR}/build/consumer)
run(${WORK_DIR}/build/collision_planning)
run(${WORK_DIR}/build/viz)
run(${WORK_DIR}/build/plugin ${WORK_DIR}/build)
