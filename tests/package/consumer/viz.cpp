// Uses TaskMatrix::viz: draws an empty log's timeline, and finds the replay page's script where
// the package says it is (installed: under the prefix it was installed to, not the source tree).
#include <taskmatrix/viz/replay_page.hpp>
#include <taskmatrix/viz/timeline_svg.hpp>

#include <cstdio>
#include <fstream>
#include <string>

int main() {
  taskmatrix::ChainTable chains;
  chains.add({"arm", "rightarm", taskmatrix::Side::right, {0}, false, "", {}});
  const std::string svg = taskmatrix::timeline_svg(taskmatrix::ExecutionLog(4), chains);
  const std::string folder = taskmatrix::viz_directory();
  const std::string expected = TASKMATRIX_CONSUMER_VIZ_UNDER;
  std::ifstream script(folder + "/replay_page.js", std::ios::binary);
  std::string first;
  std::getline(script, first);
  const bool under = folder.compare(0, expected.size(), expected) == 0;
  std::printf("viz consumer: timeline of %zu bytes; replay_page.js in %s (%s %s): %s\n", svg.size(), folder.c_str(),
              under ? "under" : "NOT under", expected.c_str(), first.empty() ? "missing" : "found");
  return svg.find("<svg") != std::string::npos && under && !first.empty() ? 0 : 1;
}
