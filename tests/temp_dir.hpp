#pragma once
// A scratch folder of this test process's own.
//
// ctest runs every test case as its own process, two at a time, so two cases that write
// "text.xml" into one shared folder overwrite each other's file. Each process gets its own
// folder under the build's, named by its process id, made on first use and removed at exit.

#include <unistd.h>

#include <filesystem>
#include <string>

namespace taskmatrix::test {

/// This process's scratch folder (created on first call, removed with its contents at exit).
inline const std::string& tmp_dir() {
  struct Folder {
    std::string path;
    Folder() : path(std::string(TASKMATRIX_TEST_BUILD_DIR) + "/scratch/" + std::to_string(::getpid())) {
      std::filesystem::remove_all(path);  // a folder a crashed process of the same id left
      std::filesystem::create_directories(path);
    }
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return folder.path;
}

}  // namespace taskmatrix::test
