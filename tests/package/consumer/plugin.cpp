// Uses TaskMatrix::plugin alone (libelf and libdl through the package): a file that is not a
// plugin library is inspected and refused before it is loaded.
#include <taskmatrix/task/plugin.hpp>

#include <cstdio>
#include <fstream>
#include <string>

int main(int argc, char** argv) {
  const std::string path = std::string(argc > 1 ? argv[1] : ".") + "/not-a-plugin.so";
  std::ofstream(path) << "not an ELF file\n";
  try {
    taskmatrix::PluginLibrary::open(path);
  } catch (const taskmatrix::LoadError& error) {
    const std::string message = error.what();
    if (message.find("not an ELF file") == std::string::npos) {
      std::fprintf(stderr, "plugin: unexpected refusal: %s\n", message.c_str());
      return 1;
    }
    std::printf("plugin: refused before loading: %s\n", message.c_str());
    return 0;
  }
  std::fprintf(stderr, "plugin: a text file was accepted as a plugin\n");
  return 1;
}
