// Joint-trajectory plots: a panel for each joint's position and velocity, limits drawn, and
// samples past a limit marked; for a motion file, a too-fast version of it and a recorded run.
#include "../test_robots.hpp"

#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/motion/retiming.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/viz/trajectory_plot.hpp>

#include <catch2/catch.hpp>
#include <pugixml.hpp>

using namespace taskmatrix;

namespace {
struct Parsed {
  int panels = 0, limits = 0, series = 0, violations = 0;
};
Parsed parse(const std::string& svg) {
  pugi::xml_document doc;
  REQUIRE(doc.load_string(svg.c_str()));
  Parsed p;
  for (const auto& node : doc.select_nodes("//g[@class='panel']")) {
    (void)node;
    ++p.panels;
  }
  p.limits = static_cast<int>(doc.select_nodes("//line[@class='limit']").size());
  p.series = static_cast<int>(doc.select_nodes("//polyline[@class='series']").size());
  p.violations = static_cast<int>(doc.select_nodes("//circle[@class='violation']").size());
  return p;
}
}  // namespace

TEMPLATE_TEST_CASE("trajectory plots show position and velocity against the limits", "[viz][plot]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const auto wave =
      io::read_trajectory_set(m, io::robots_directory() + "/" + std::string(TestType::name) + "/motions/wave.xml");
  std::size_t joints = 0;
  for (const auto& t : wave.trajectories()) joints += t.joints().size();
  const JointVector<TestType> context = m.constant(0).cwiseMax(m.lower).cwiseMin(m.upper);

  const auto retimed = retime_to_limits(m, wave, context).motion;
  const Parsed fine = parse(plot_motion_svg(m, retimed));
  CHECK(fine.panels == static_cast<int>(2 * joints));
  CHECK(fine.series == static_cast<int>(2 * joints));
  CHECK(fine.limits >= static_cast<int>(2 * joints));  // velocity limits at least; position limits where finite
  CHECK(fine.violations == 0);

  // The same motion ten times too fast: the velocity panels show where it breaks the limits.
  const Parsed fast = parse(plot_motion_svg(m, retimed.with_duration(retimed.duration() / 10)));
  CHECK(fast.violations > 0);

  // A recorded run in the kinematic simulator stays inside.
  KinematicSimulator<TestType> sim(m, 0.01);
  JointRecording<TestType> recording;
  JointVector<TestType> q = m.constant(0), qd = m.constant(0), qdd = m.constant(0);
  auto command = sim.hold();
  for (double t = 0; t <= retimed.duration(); t += 0.01) {
    retimed.evaluate(t, q, qd, qdd);
    command.position = q;
    sim.step(command);
    recording.add(sim.time(), sim.state().position, sim.state().velocity);
  }
  std::vector<int> plotted;
  for (const auto& t : retimed.trajectories()) plotted.insert(plotted.end(), t.joints().begin(), t.joints().end());
  const Parsed recorded = parse(plot_recording_svg(m, recording, plotted));
  CHECK(recorded.panels == static_cast<int>(2 * plotted.size()));
  CHECK(recorded.violations == 0);
  CHECK_THROWS_WITH(plot_joints_svg<TestType>(m, {}, 1.0, nullptr), Catch::Contains("no joints"));
}
