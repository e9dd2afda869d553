add_executable(posture_replay posture_replay.cpp)
target_link_libraries(posture_replay PRIVATE taskmatrix_warnings TaskMatrix::io TaskMatrix::robots)
