// Libraries that must be refused: BAD_VERSION builds a plugin for ABI version 999; otherwise the
// library has no entry point at all.
#include <taskmatrix/task/plugin.hpp>

#ifdef BAD_VERSION
extern "C" __attribute__((visibility("default"))) void taskmatrix_plugin_abi_v999() {}  // what TASKMATRIX_PLUGIN writes
namespace {
const char* const none[] = {"nothing"};
}
extern "C" __attribute__((visibility("default"))) const taskmatrix::PluginDescriptor* taskmatrix_plugin() {
  static const taskmatrix::PluginDescriptor descriptor{999u, __VERSION__, "from-the-future", none, 0, nullptr, none,
                                                       0,    nullptr};
  return &descriptor;
}
#else
extern "C" __attribute__((visibility("default"))) int not_a_plugin() { return 42; }
#endif
