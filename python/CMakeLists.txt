# The taskmatrix Python module (docs/python.md): one compiled extension, _taskmatrix, in the package
# taskmatrix (python/taskmatrix/), built into ${CMAKE_BINARY_DIR}/python (PYTHONPATH=build/python)
# and installed into the interpreter's site-packages under the install prefix.
#
# The interpreter is the one CMake finds, or Python3_EXECUTABLE: scripts/test.sh names Debian's
# /usr/bin/python3, where install-deps.sh puts numpy and pytest (a pyenv or virtualenv python earlier
# on PATH may lack them).
# (Development.Embed for bench_python, which embeds the interpreter to measure the module's costs.)
find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module OPTIONAL_COMPONENTS Development.Embed)
if(NOT Python3_FOUND)
  message(STATUS "TaskMatrix: no Python 3 with its headers: no Python module (install Debian's python3-dev)")
  return()
endif()
find_package(pybind11 2.6 QUIET CONFIG)
if(NOT pybind11_FOUND)
  message(STATUS "TaskMatrix: pybind11 not found: no Python module (install Debian's pybind11-dev)")
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE _tm_numpy OUTPUT_QUIET ERROR_QUIET)
if(NOT _tm_numpy EQUAL 0)
  message(STATUS "TaskMatrix: ${Python3_EXECUTABLE} has no numpy: no Python module (install Debian's python3-numpy, "
                 "or give -DPython3_EXECUTABLE=/usr/bin/python3)")
  return()
endif()
if(NOT TARGET taskmatrix_demo_instances OR NOT TARGET taskmatrix_scenario OR NOT TARGET taskmatrix_viz)
  message(STATUS "TaskMatrix: the Python module needs the scenario and viz layers: no Python module")
  return()
endif()

set(_tm_package ${CMAKE_BINARY_DIR}/python/taskmatrix)
# NO_EXTRAS: no link-time optimisation of the whole library (minutes of linking); hidden symbols.
pybind11_add_module(taskmatrix_python MODULE NO_EXTRAS
  src/module.cpp src/robot.cpp src/matrix.cpp src/tasks.cpp src/session.cpp)
set_target_properties(taskmatrix_python PROPERTIES
  OUTPUT_NAME _taskmatrix
  LIBRARY_OUTPUT_DIRECTORY ${_tm_package}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(taskmatrix_python PRIVATE taskmatrix_warnings taskmatrix_demo_instances TaskMatrix::scenario
                      TaskMatrix::viz)
# The instances library's symbols stay inside the module (only PyInit__taskmatrix is exported).
target_link_options(taskmatrix_python PRIVATE -Wl,--exclude-libs,ALL)
target_compile_definitions(taskmatrix_python PRIVATE TASKMATRIX_THREE_MODULE="${TASKMATRIX_THREE_MODULE}")
if(TARGET threejs)
  add_dependencies(taskmatrix_python threejs)
endif()

# The package's Python files, and where it finds the robots, the replay page's script and three.js:
# in the build tree, the sources' folders; installed, paths relative to the installed package.
configure_file(taskmatrix/__init__.py ${_tm_package}/__init__.py COPYONLY)
configure_file(taskmatrix/py.typed ${_tm_package}/py.typed COPYONLY)
set(_tm_robots_dir "${PROJECT_SOURCE_DIR}/robots")
set(_tm_viz_dir "${PROJECT_SOURCE_DIR}/include/taskmatrix/viz")
set(_tm_three "${TASKMATRIX_THREE_MODULE}")
set(_tm_paths_kind "the build tree")
configure_file(paths.py.in ${_tm_package}/_paths.py @ONLY)

# Installed: <prefix>/<site-packages>/taskmatrix, where <site-packages> is the tail of the interpreter's own
# platlib folder (Debian: lib/python3.11/dist-packages, on sys.path under /usr/local; elsewhere
# lib/pythonX.Y/site-packages).
if(NOT TASKMATRIX_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE _tm_platlib OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_tm_platlib MATCHES "(lib/python[0-9.]+/(site|dist)-packages)$")
    set(_tm_site_rel "${CMAKE_MATCH_1}")
  else()
    set(_tm_site_rel "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
  endif()
  set(TASKMATRIX_PYTHON_INSTALL_DIR "${_tm_site_rel}" CACHE STRING
      "Where the taskmatrix package is installed, relative to the install prefix")
endif()
file(RELATIVE_PATH _tm_robots_rel /prefix/${TASKMATRIX_PYTHON_INSTALL_DIR}/taskmatrix /prefix/${TASKMATRIX_INSTALL_ROBOTSDIR})
file(RELATIVE_PATH _tm_viz_rel /prefix/${TASKMATRIX_PYTHON_INSTALL_DIR}/taskmatrix /prefix/${TASKMATRIX_INSTALL_VIZDIR})
set(_tm_robots_dir "${_tm_robots_rel}")
set(_tm_viz_dir "${_tm_viz_rel}")
set(_tm_three "")
set(_tm_paths_kind "an install")
configure_file(paths.py.in ${CMAKE_CURRENT_BINARY_DIR}/installed_paths.py @ONLY)

# Type stubs for editors: written from the built module's signatures and docstrings.
add_custom_command(TARGET taskmatrix_python POST_BUILD
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/stubgen.py ${CMAKE_BINARY_DIR}/python ${_tm_package}/_taskmatrix.pyi
  COMMENT "taskmatrix: type stubs (_taskmatrix.pyi)"
  VERBATIM)

install(TARGETS taskmatrix_python LIBRARY DESTINATION ${TASKMATRIX_PYTHON_INSTALL_DIR}/taskmatrix)
install(FILES taskmatrix/__init__.py taskmatrix/py.typed ${_tm_package}/_taskmatrix.pyi
        DESTINATION ${TASKMATRIX_PYTHON_INSTALL_DIR}/taskmatrix)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/installed_paths.py DESTINATION ${TASKMATRIX_PYTHON_INSTALL_DIR}/taskmatrix
        RENAME _paths.py)

if(TASKMATRIX_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _tm_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_tm_pytest EQUAL 0)
    set(_tm_env PYTHONPATH=${CMAKE_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
        TASKMATRIX_SHARED_ROBOTS_DIR=${TASKMATRIX_SHARED_ROBOTS_DIR} TASKMATRIX_SOURCE_DIR=${PROJECT_SOURCE_DIR}
        TASKMATRIX_TEST_OUTPUT=${CMAKE_CURRENT_BINARY_DIR}/test-output)
    add_test(NAME python_tests
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${_tm_env}" TIMEOUT 600)
    add_test(NAME python_example_g1
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/g1_session.py
                     ${CMAKE_CURRENT_BINARY_DIR}/example-output)
    set_tests_properties(python_example_g1 PROPERTIES ENVIRONMENT "${_tm_env}" TIMEOUT 600
                         SKIP_REGULAR_EXPRESSION "SKIPPED:")
    # From an install prefix: cmake --install into a fresh folder, then import it from there alone.
    add_test(NAME python_install
             COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-test
                     -DPYTHON=${Python3_EXECUTABLE} -DPACKAGE_DIR=${TASKMATRIX_PYTHON_INSTALL_DIR}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.cmake)
    set_tests_properties(python_install PROPERTIES TIMEOUT 300)
  else()
    message(STATUS "TaskMatrix: ${Python3_EXECUTABLE} has no pytest: the Python tests are not run (install python3-pytest)")
  endif()
endif()
