# The robot commands on robots nobody here wrote and on a broken copy of one of ours:
#   taskmatrix init: writes first chain maps for the H1 and the G1 (Dex3 hands) from their URDFs
#   alone, with mirror signs that `taskmatrix check` then passes and a <hand> for each Dex3 hand
#   that check grasps with (and fails when its closed posture curls no finger), and for the mimic-joint test
#   robot, leaving its followers out of every chain, and for the bolted arm, with no base chain;
#   taskmatrix exclusions: writes the H1's exclusions from its URDF and chain map alone;
#   taskmatrix check: passes on the H1 with those exclusions and its postures, and fails, naming
#   the chains, on humanoid26 with one mirror sign flipped.
#   cmake -DPROGRAM=... -DSOURCE_DIR=... -DSHARED_DIR=... -DWORK_DIR=... -P robot_commands_test.cmake
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run expect_code)
  execute_process(COMMAND ${PROGRAM} ${ARGN} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE code)
  message("$ taskmatrix ${ARGN}\n${out}${err}")
  if(NOT code EQUAL expect_code)
    message(FATAL_ERROR "taskmatrix exited with ${code}, expected ${expect_code}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()
function(expect text)
  string(FIND "${out}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the output lacks: ${text}")
  endif()
endfunction()

# A broken robot of ours: the right/left shoulder roll mirror sign flipped.
file(READ ${SOURCE_DIR}/robots/humanoid26/humanoid26.chains.xml chains)
string(REPLACE "<mirror right=\"r_shoulder_roll\" left=\"l_shoulder_roll\" sign=\"-1\"/>"
               "<mirror right=\"r_shoulder_roll\" left=\"l_shoulder_roll\" sign=\"1\"/>" broken "${chains}")
if(broken STREQUAL chains)
  message(FATAL_ERROR "the mirror line to break is not in humanoid26.chains.xml: update this test")
endif()
file(WRITE ${WORK_DIR}/broken.chains.xml "${broken}")
run(1 check --urdf ${SOURCE_DIR}/robots/humanoid26/humanoid26.urdf --chains ${WORK_DIR}/broken.chains.xml
    --robot-dir ${SOURCE_DIR}/robots/humanoid26 --exclusions ${SOURCE_DIR}/robots/humanoid26/humanoid26.collision.xml)
expect("FAIL  mirror rightarm / leftarm: the mirrored tip is")
expect("ok    posture rest.xml")
# The robot as shipped passes.
run(0 check --robot humanoid26)
expect("all checks passed")

# init on a URDF with mimic joints (tests/data/mimic_arm): the followers are in no chain, said so;
# the map it writes loads and passes check.
set(mimic ${SOURCE_DIR}/tests/data/mimic_arm/mimic_arm.urdf)
run(0 init --urdf ${mimic} -o ${WORK_DIR}/mimic-init/mimic_arm.chains.xml)
expect("note  joint wrist_roll follows elbow (URDF mimic): in no chain, its leader moves it")
expect("note  joint finger_right_joint follows finger_left_joint (URDF mimic)")
run(0 check --urdf ${mimic} --chains ${WORK_DIR}/mimic-init/mimic_arm.chains.xml)
expect("all checks passed")

# init on an arm bolted down (tests/data/bolted_arm: an empty `world` root, fixed to the pedestal):
# no base chain, said so; its one arm (joints naming no side) as rightarm with its hand; the map loads and passes check. The project's map for it passes too,
# with its exclusions and postures.
set(bolted ${SOURCE_DIR}/tests/data/bolted_arm)
run(0 init --urdf ${bolted}/bolted_arm.urdf -o ${WORK_DIR}/bolted-init/bolted_arm.chains.xml)
expect("2 chains (rightarm righthand)")
expect("note  root link world is empty and fixed to the robot (an arm bolted down): no base chain, no mobile base")
expect("note  one arm, its joints' names saying no side: written as rightarm (its hand righthand)")
file(READ ${WORK_DIR}/bolted-init/bolted_arm.chains.xml proposed)
string(FIND "${proposed}" "base=\"true\"" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "init proposed a base chain for an arm bolted down:\n${proposed}")
endif()
run(0 check --urdf ${bolted}/bolted_arm.urdf --chains ${WORK_DIR}/bolted-init/bolted_arm.chains.xml)
expect("all checks passed")
run(0 check --urdf ${bolted}/bolted_arm.urdf --chains ${bolted}/bolted_arm.chains.xml --robot-dir ${bolted}
    --exclusions ${bolted}/bolted_arm.collision.xml)
expect("ok    posture wave-posture.xml")
expect("all checks passed")

# A collision mesh found nowhere (the bolted arm's palm made a mesh no folder holds, its box kept
# as the visual): refused by default, naming the link and the file; --missing-meshes visual takes
# the visual box instead, leave-out drops it, each said on standard error.
file(READ ${bolted}/bolted_arm.urdf arm)
set(box "<collision><origin xyz=\"0 0 0.02\"/><geometry><box size=\"0.08 0.06 0.03\"/></geometry></collision>")
string(REPLACE "<collision>" "<visual>" visual "${box}")
string(REPLACE "</collision>" "</visual>" visual "${visual}")
string(REPLACE "${box}" "${visual}<collision><geometry><mesh filename=\"package://gripper/palm.stl\"/></geometry></collision>"
               meshed "${arm}")
if(meshed STREQUAL arm)
  message(FATAL_ERROR "the palm's collision box is not in bolted_arm.urdf: update this test")
endif()
file(WRITE ${WORK_DIR}/meshless/bolted_arm.urdf "${meshed}")
set(meshless --urdf ${WORK_DIR}/meshless/bolted_arm.urdf --chains ${bolted}/bolted_arm.chains.xml --robot-dir ${bolted})
run(1 check ${meshless})
string(FIND "${err}" "link 'palm': collision mesh 'package://gripper/palm.stl' was not found" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the refusal does not name the link and the mesh: ${err}")
endif()
run(0 check ${meshless} --missing-meshes visual)
string(FIND "${err}" "its collision is taken from its 1 visual shape(s) instead" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the visual stand-in is not said: ${err}")
endif()
run(0 check ${meshless} --missing-meshes leave-out)
string(FIND "${err}" "left out of collision checks" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the mesh left out is not said: ${err}")
endif()

set(h1 ${SHARED_DIR}/robots/unitree_h1/h1.urdf)
if(NOT EXISTS ${h1})
  message("SKIPPED: ${h1} is not there (the shared robots live beside the project, never in it)")
  return()
endif()
run(0 exclusions --urdf ${h1} --chains ${SOURCE_DIR}/tests/data/unitree_h1.chains.xml -o ${WORK_DIR}/h1.collision.xml
    --samples 3000)
expect("h1.collision.xml: ")
file(READ ${WORK_DIR}/h1.collision.xml written)
string(FIND "${written}" "reason=\"adjacent\"" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the H1's exclusions hold no adjacent pair:\n${written}")
endif()
run(0 check --urdf ${h1} --chains ${SOURCE_DIR}/tests/data/unitree_h1.chains.xml --robot-dir ${SOURCE_DIR}/tests/data/unitree_h1
    --exclusions ${WORK_DIR}/h1.collision.xml)
expect("ok    mirror")
expect("ok    posture rest.xml")
expect("all checks passed")

# init from the URDFs alone: chains, abstract chains, mirror signs from the axes; check passes them.
run(0 init --urdf ${h1} -o ${WORK_DIR}/h1-init/h1.chains.xml)
expect("5 chains (leftleg rightleg torso leftarm rightarm)")
run(0 check --urdf ${h1} --chains ${WORK_DIR}/h1-init/h1.chains.xml)
expect("ok    mirror leftarm / rightarm")
expect("all checks passed")
set(g1 ${SHARED_DIR}/robots/unitree_g1/g1_29dof_with_hand_rev_1_0.urdf)
run(0 init --urdf ${g1} -o ${WORK_DIR}/g1-init/g1.chains.xml)
expect("7 chains (leftleg rightleg torso leftarm lefthand rightarm righthand)")
file(STRINGS ${WORK_DIR}/g1-init/g1.chains.xml mirrors REGEX "<mirror ")
list(LENGTH mirrors pairs)
if(NOT pairs EQUAL 20)
  message(FATAL_ERROR "the G1's generated map has ${pairs} mirror pairs, not 20 (6 leg, 7 arm, 7 hand joints)")
endif()
# Its Dex3 hands get a <hand> each, the palm the link their joints hang under, which check grasps with.
file(READ ${WORK_DIR}/g1-init/g1.chains.xml proposed)
foreach(side right left)
  string(FIND "${proposed}" "<hand chain=\"${side}hand\" palm-link=\"${side}_hand_palm_link\"" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "init proposed no <hand> for the G1's ${side} hand:\n${proposed}")
  endif()
endforeach()
run(0 check --urdf ${g1} --chains ${WORK_DIR}/g1-init/g1.chains.xml)
expect("ok    mirror lefthand / righthand")
expect("ok    hand righthand (3 fingers): holds")
expect("ok    hand lefthand (3 fingers): holds")
expect("all checks passed")
# A <hand> whose closed posture only turns the thumb (the fingers never curl) holds nothing: check says so.
string(REGEX REPLACE "(<hand chain=\"righthand\"[^/]*closed=\")[^\"]*\"" "\\10.9 0 0 0 0 0 0\"" flat "${proposed}")
if(flat STREQUAL proposed)
  message(FATAL_ERROR "the right hand's closed posture to break is not in the generated map")
endif()
file(WRITE ${WORK_DIR}/g1-init/g1-flat.chains.xml "${flat}")
run(1 check --urdf ${g1} --chains ${WORK_DIR}/g1-init/g1-flat.chains.xml)
expect("FAIL  hand righthand (3 fingers): holds none force-closure: holds none of the 3-8 cm cylinders and balls")
expect("ok    hand lefthand (3 fingers): holds")
