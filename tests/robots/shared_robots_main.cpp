// The main of test_shared_robots: the Unitree H1's and G1's cases (unitree_h1_test.cpp,
// unitree_g1_test.cpp) in one executable, so that the templates they share for RuntimeRobot and the
// dependencies' headers are compiled once.
//
//     test_shared_robots h1 [Catch options]   the H1's cases only (ctest: unitree_h1)
//     test_shared_robots g1 [Catch options]   the G1's cases only (ctest: unitree_g1)
//     test_shared_robots [Catch options]      both
//
// A robot whose files are not in the shared folder is skipped, saying where they should be; when
// every robot asked for is absent the program exits 77, which ctest reports as skipped. A test spec
// of the caller's own replaces the robots' file tags.
#define CATCH_CONFIG_RUNNER
#include "shared_robots.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace {
struct SharedRobot {
  const char* name;       // the first argument that selects it
  const char* file_tag;   // Catch's tag for its test file (-#)
  const char* label;      // for the message
  std::string urdf;       // what must be there
  const char* put_there;  // what to put in the shared folder
};
}  // namespace

int main(int argc, char** argv) {
  const std::vector<SharedRobot> robots = {
      {"h1", "[#unitree_h1_test]", "Unitree H1", shared_robots::h1_urdf(), "../shared/robots/unitree_h1/h1.urdf"},
      {"g1", "[#unitree_g1_test]", "Unitree G1", shared_robots::g1_urdf(), "../shared/robots/unitree_g1/"},
  };
  int first = 1;
  std::vector<const SharedRobot*> asked;
  if (argc > 1) {
    for (const auto& robot : robots) {
      if (std::strcmp(argv[1], robot.name) == 0) asked.push_back(&robot);
    }
    if (!asked.empty()) first = 2;
  }
  if (asked.empty()) {
    for (const auto& robot : robots) asked.push_back(&robot);
  }
  std::string spec;  // Catch's test spec: the present robots' files, joined by "," (or)
  for (const SharedRobot* robot : asked) {
    if (!std::ifstream(robot->urdf)) {
      std::printf(
          "SKIPPED: the %s model is not at %s (it lives in the shared folder beside the project, never in "
          "it); put %s there to run its tests\n",
          robot->label, robot->urdf.c_str(), robot->put_there);
      continue;
    }
    spec += (spec.empty() ? "" : ",") + std::string(robot->file_tag);
  }
  if (spec.empty()) return 77;
  std::vector<char*> args = {argv[0]};
  for (int i = first; i < argc; ++i) args.push_back(argv[i]);
  Catch::Session session;
  if (const int bad = session.applyCommandLine(static_cast<int>(args.size()), args.data())) return bad;
  session.configData().filenamesAsTags = true;                                                     // -#
  if (session.configData().testsOrTags.empty()) session.configData().testsOrTags.push_back(spec);  // else: the caller's
  return session.run();
}
