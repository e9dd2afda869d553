# python_install: `cmake --install` the build into a fresh prefix, then import taskmatrix from there
# alone (no variable pointing at the sources): the module, its stubs and the robots folder must all
# come from the prefix, and a built-in robot must load.
#   cmake -DBUILD_DIR=... -DPREFIX=... -DPYTHON=... -DPACKAGE_DIR=lib/python3.11/dist-packages -P install_test.cmake
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}"
                RESULT_VARIABLE installed OUTPUT_QUIET ERROR_VARIABLE install_errors)
if(NOT installed EQUAL 0)
  message(FATAL_ERROR "cmake --install failed:\n${install_errors}")
endif()
set(site "${PREFIX}/${PACKAGE_DIR}")
foreach(file __init__.py _paths.py _taskmatrix.pyi py.typed)
  if(NOT EXISTS "${site}/taskmatrix/${file}")
    message(FATAL_ERROR "the install has no ${site}/taskmatrix/${file}")
  endif()
endforeach()
set(check [=[
import os, sys
import taskmatrix as tm
prefix = os.path.realpath(sys.argv[1])
def under(path):
    return os.path.realpath(path).startswith(prefix + os.sep)
assert under(tm._taskmatrix.__file__), tm._taskmatrix.__file__
assert under(tm.robots_directory()), tm.robots_directory()
assert under(os.environ["TASKMATRIX_VIZ_DIR"]), os.environ["TASKMATRIX_VIZ_DIR"]
robot = tm.humanoid26()
matrix = tm.Matrix(robot)
matrix.load(os.path.join(tm.robots_directory(), "demos.matrix.xml"))
assert "facing-and-waving" in matrix
print("installed taskmatrix:", tm._taskmatrix.__file__, robot, matrix)
]=])
execute_process(COMMAND "${CMAKE_COMMAND}" -E env --unset=TASKMATRIX_ROBOTS_DIR --unset=TASKMATRIX_VIZ_DIR
                        --unset=TASKMATRIX_THREE_MODULE "PYTHONPATH=${site}" "${PYTHON}" -c "${check}" "${PREFIX}"
                WORKING_DIRECTORY "${PREFIX}" RESULT_VARIABLE imported OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT imported EQUAL 0)
  message(FATAL_ERROR "importing taskmatrix from ${site} failed")
endif()
