# Benchmarks: each compares ours against a peer in the same binary, with the same flags.
find_package(benchmark REQUIRED)

function(taskmatrix_benchmark name)
  cmake_parse_arguments(ARG "" "" "LINK" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
  target_link_libraries(${name} PRIVATE benchmark::benchmark taskmatrix_warnings TaskMatrix::io TaskMatrix::robots ${ARG_LINK})
  # A short run under ctest keeps every benchmark building and running; the figures come from
  # running the binaries themselves (see docs/benchmarks.md).
  if(TASKMATRIX_BUILD_TESTS)
    add_test(NAME benchmark_${name} COMMAND ${name} --benchmark_min_time=0.01)
    set_tests_properties(benchmark_${name} PROPERTIES LABELS benchmark)
  endif()
endfunction()

taskmatrix_benchmark(bench_chain_claim core/chain_claim_benchmark.cpp)

find_package(orocos_kdl REQUIRED)
taskmatrix_benchmark(bench_kinematics skill/kinematics_benchmark.cpp LINK ${orocos_kdl_LIBRARIES} TaskMatrix::simbody)
target_include_directories(bench_kinematics SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
taskmatrix_benchmark(bench_self_collision collision/self_collision_benchmark.cpp LINK TaskMatrix::collision)
taskmatrix_benchmark(bench_planning planning/planning_benchmark.cpp LINK TaskMatrix::planning TaskMatrix::collision)

# Message dispatch in a macro task against Boost.MSM and Boost.Statechart (header-only), and the
# execution manager's tick.
find_package(Boost 1.66 REQUIRED)
taskmatrix_benchmark(bench_mdm_dispatch mdm/dispatch.cpp LINK TaskMatrix::exec Boost::headers)
# Quiets the notes of deprecated headers Boost.MSM still includes (boost/bind.hpp and others).
target_compile_definitions(bench_mdm_dispatch PRIVATE BOOST_BIND_GLOBAL_PLACEHOLDERS BOOST_ALLOW_DEPRECATED_HEADERS)
taskmatrix_benchmark(bench_manager_tick exec/manager_tick.cpp LINK TaskMatrix::exec)
taskmatrix_benchmark(bench_matrix_query matrix/query_benchmark.cpp LINK TaskMatrix::exec)

# Loading matrix files against a raw pugixml parse, and online additions during a 1 kHz control
# loop (scripts/benchmark_report.py runs every benchmark and writes docs/benchmarks.md).
find_package(Threads REQUIRED)
taskmatrix_benchmark(bench_matrix_load io/matrix_load_benchmark.cpp LINK TaskMatrix::exec TaskMatrix::planning TaskMatrix::collision ${CMAKE_DL_LIBS})
taskmatrix_benchmark(bench_online_addition matrix/online_addition_benchmark.cpp LINK TaskMatrix::exec Threads::Threads ${CMAKE_DL_LIBS})

# The ControlLoop at 1 kHz for 60 s under SCHED_FIFO and without (issue 15); ctest's short run
# lasts 2 s a row.
taskmatrix_benchmark(bench_control_loop exec/control_loop_benchmark.cpp LINK TaskMatrix::exec TaskMatrix::planning
                     TaskMatrix::collision Threads::Threads)
if(TASKMATRIX_BUILD_TESTS)
  set_tests_properties(benchmark_bench_control_loop PROPERTIES ENVIRONMENT TASKMATRIX_CONTROL_LOOP_SECONDS=2)
endif()

# What Python costs: a period driven from Python and a Python task against the same in C++ (the
# module imported into an interpreter this binary embeds; docs/python.md).
if(TARGET taskmatrix_python)
  # Imported targets are the folder's own: found again here, the interpreter python/ found.
  find_package(Python3 QUIET COMPONENTS Interpreter Development.Embed)
  find_package(pybind11 QUIET CONFIG)
endif()
if(TARGET taskmatrix_python AND TARGET pybind11::embed AND TARGET Python3::Python)
  taskmatrix_benchmark(bench_python python/python_overhead.cpp LINK TaskMatrix::exec pybind11::embed)
  target_compile_definitions(bench_python PRIVATE TASKMATRIX_PYTHON_DIR="${CMAKE_BINARY_DIR}/python")
  add_dependencies(bench_python taskmatrix_python)
endif()

# A failed correctness check fails the run (taskmatrix_bench/common.hpp): this one must exit 1.
add_executable(bench_check_fails_the_run common/check_fails_the_run.cpp)
target_include_directories(bench_check_fails_the_run PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(bench_check_fails_the_run PRIVATE benchmark::benchmark taskmatrix_warnings TaskMatrix::io)
if(TASKMATRIX_BUILD_TESTS)
  add_test(NAME benchmark_failed_check_fails_the_run
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:bench_check_fails_the_run>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/common/expect_exit_1.cmake)
  set_tests_properties(benchmark_failed_check_fails_the_run PROPERTIES LABELS benchmark)
endif()
