# A tiny outside project that uses TaskMatrix the two ways a user would: find_package against an
# installed copy (default), or add_subdirectory of a source tree (-DTASKMATRIX_SOURCE_DIR=...).
cmake_minimum_required(VERSION 3.16)
project(taskmatrix_consumer LANGUAGES CXX)

if(TASKMATRIX_SOURCE_DIR)
  add_subdirectory(${TASKMATRIX_SOURCE_DIR} taskmatrix)
else()
  find_package(TaskMatrix 0.1 REQUIRED COMPONENTS io simbody collision planning viz plugin)
endif()

# Core only: the scheduler-side user pays for Eigen and nothing else.
add_executable(core_only core_only.cpp)
target_link_libraries(core_only PRIVATE TaskMatrix::taskmatrix)

# A robot from files, checked against Simbody.
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE TaskMatrix::io TaskMatrix::simbody TaskMatrix::robots)

# The FCL and OMPL adapters, by their names.
add_executable(collision_planning collision_planning.cpp)
target_link_libraries(collision_planning PRIVATE TaskMatrix::collision TaskMatrix::planning TaskMatrix::io TaskMatrix::robots)

# Plugin libraries, inspected with libelf before they are loaded: TaskMatrix::plugin alone.
add_executable(plugin plugin.cpp)
target_link_libraries(plugin PRIVATE TaskMatrix::plugin)

# The pictures: the timeline, and the replay page's script found where the package put it.
add_executable(viz viz.cpp)
target_link_libraries(viz PRIVATE TaskMatrix::viz)
if(TASKMATRIX_SOURCE_DIR)
  target_compile_definitions(viz PRIVATE TASKMATRIX_CONSUMER_VIZ_UNDER="${TASKMATRIX_SOURCE_DIR}/include/taskmatrix/viz")
else()
  target_compile_definitions(viz PRIVATE TASKMATRIX_CONSUMER_VIZ_UNDER="${CMAKE_PREFIX_PATH}")
endif()
