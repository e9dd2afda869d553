// A library whose static constructor writes a marker file (the path in the environment variable
// TASKMATRIX_PLUGIN_MARKER): loading it runs its code. Without WITH_ENTRY it has no entry point
// and must be refused before it is loaded, so the marker never appears; with WITH_ENTRY it is a
// plugin (the check that the marker does appear when a library is loaded).
#include <taskmatrix/task/plugin.hpp>

#include <cstdio>
#include <cstdlib>

namespace {
struct WritesMarker {
  WritesMarker() {
    if (const char* path = std::getenv("TASKMATRIX_PLUGIN_MARKER"))
      if (std::FILE* file = std::fopen(path, "w")) {
        std::fputs("constructor ran\n", file);
        std::fclose(file);
      }
  }
};
const WritesMarker writes_marker;
}  // namespace

#ifdef WITH_ENTRY
namespace {
const char* const none[] = {"nothing"};
taskmatrix::Task<taskmatrix::RuntimeRobot>* no_task(const char*) { return nullptr; }
taskmatrix::Condition<taskmatrix::RuntimeRobot>* no_condition(const char*) { return nullptr; }
}  // namespace
TASKMATRIX_PLUGIN("marker", none, no_task, none, no_condition)
#else
extern "C" __attribute__((visibility("default"))) int marker_library_function() { return 7; }
#endif
