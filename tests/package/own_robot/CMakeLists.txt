# A user's own robot, from the installed package only: its traits (own_robot.cpp) and its files
# (a folder given at run time). Nothing here is read from the TaskMatrix source tree.
cmake_minimum_required(VERSION 3.16)
project(taskmatrix_own_robot LANGUAGES CXX)
find_package(TaskMatrix 0.1 REQUIRED COMPONENTS scenario)
add_executable(own_robot own_robot.cpp)
target_link_libraries(own_robot PRIVATE TaskMatrix::scenario)
