# Programs that regenerate checked-in robot files (not needed at run time).
if(TARGET TaskMatrix::fcl AND TARGET TaskMatrix::io)
  add_executable(generate_collision_exclusions generate_collision_exclusions.cpp)
  target_link_libraries(generate_collision_exclusions PRIVATE taskmatrix_warnings TaskMatrix::fcl TaskMatrix::io
                        TaskMatrix::robots)
endif()
