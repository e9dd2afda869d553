# The compile-time benchmark's translation units (docs/benchmarks.md, "Compile time"): never
# built by `all`; scripts/compile_time.py reads their compile commands from
# compile_commands.json and times them against the dependencies' headers alone.
add_library(compile_core OBJECT EXCLUDE_FROM_ALL core.cpp)
target_link_libraries(compile_core PRIVATE TaskMatrix::taskmatrix TaskMatrix::robots)
add_library(compile_io OBJECT EXCLUDE_FROM_ALL io.cpp)
target_link_libraries(compile_io PRIVATE TaskMatrix::io TaskMatrix::robots)
add_library(compile_full OBJECT EXCLUDE_FROM_ALL full.cpp)
target_link_libraries(compile_full PRIVATE TaskMatrix::exec TaskMatrix::io TaskMatrix::collision TaskMatrix::planning
                      TaskMatrix::simbody TaskMatrix::robots)
# The opt-in compiled instances that the sets declare with -DTASKMATRIX_COMPILE_WITH_INSTANCES=1.
add_library(compile_instances OBJECT EXCLUDE_FROM_ALL instances.cpp)
target_link_libraries(compile_instances PRIVATE TaskMatrix::exec TaskMatrix::io TaskMatrix::collision
                      TaskMatrix::planning TaskMatrix::simbody TaskMatrix::robots)
