# A user's own robot from the installed package, as README and docs/adding-a-robot.md tell it:
# install TaskMatrix into a fresh prefix; write the user's robot folder (mybot: humanoid26's
# description under a name of its own, outside the source and the install); write its collision
# exclusions and check its chain map and postures with the installed `taskmatrix` program; build
# the outside project tests/package/own_robot against the install; run the paper's two demos on it
# from the installed demos.matrix.xml, with compile-time traits and as a RuntimeRobot.
# Inputs: SOURCE_DIR, BUILD_DIR, WORK_DIR.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "$ ${ARGN}\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# The user's robot folder: every file renamed, nothing of the original name left in them.
set(robot ${WORK_DIR}/mybot)
set(from ${SOURCE_DIR}/robots/humanoid26)
file(MAKE_DIRECTORY ${robot}/postures ${robot}/motions)
foreach(pair "humanoid26.urdf mybot.urdf" "humanoid26.chains.xml mybot.chains.xml")
  separate_arguments(pair)
  list(GET pair 0 in)
  list(GET pair 1 outname)
  file(READ ${from}/${in} text)
  string(REPLACE "humanoid26" "mybot" text "${text}")
  file(WRITE ${robot}/${outname} "${text}")
endforeach()
file(GLOB postures RELATIVE ${from}/postures ${from}/postures/*.xml)
foreach(f ${postures})
  configure_file(${from}/postures/${f} ${robot}/postures/${f} COPYONLY)
endforeach()
file(GLOB motions RELATIVE ${from}/motions ${from}/motions/*.xml)
foreach(f ${motions})
  configure_file(${from}/motions/${f} ${robot}/motions/${f} COPYONLY)
endforeach()

# The installed tools: exclusions, then the check (mirror signs, postures free of self-collision).
set(tool ${prefix}/bin/taskmatrix)
run(${tool} exclusions --urdf ${robot}/mybot.urdf --chains ${robot}/mybot.chains.xml -o ${robot}/mybot.collision.xml
    --samples 20000)
run(${tool} check --urdf ${robot}/mybot.urdf --chains ${robot}/mybot.chains.xml --exclusions ${robot}/mybot.collision.xml)
string(FIND "${out}" "all checks passed" at)
if(at EQUAL -1)
  message(FATAL_ERROR "taskmatrix check did not pass mybot")
endif()

# The outside project, against the install only.
set(launcher)
find_program(ccache ccache)
if(ccache)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${ccache})
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/package/own_robot -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" ${launcher})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j 2)
# The robots folder the program may know is the install's, never the source tree's.
run(${CMAKE_COMMAND} -E env --unset=TASKMATRIX_ROBOTS_DIR ${WORK_DIR}/build/own_robot ${robot})
string(FIND "${out}" "own_robot: all checks passed" at)
if(at EQUAL -1)
  message(FATAL_ERROR "own_robot did not pass")
endif()
