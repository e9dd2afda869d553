// The plugin path end to end: one plugin binary, built against the run-time robot view, gives the
// facing task and a condition to both project robots; bad libraries are refused with reasons.
#include "../test_robots.hpp"

#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/skill/locomotion.hpp>
#include <taskmatrix/task/plugin.hpp>
#include <taskmatrix/task/run_task.hpp>

#include <catch2/catch.hpp>

using namespace taskmatrix;

TEMPLATE_TEST_CASE("a plugin's facing task and condition run on every robot", "[task][plugin]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const auto library = PluginLibrary::open(TASKMATRIX_FACING_PLUGIN);
  CHECK(library->task_names() == std::vector<std::string>{"facing"});
  CHECK(library->condition_names() == std::vector<std::string>{"person-present"});
  PluginTask<TestType> facing(library, "facing", m);
  CHECK(facing.name() == "facing");
  CHECK(facing.chains() == "base");
  CHECK(facing.schema().find("person"));

  KinematicSimulator<TestType> sim(m, 0.005);
  WorldState world;
  const auto present = plugin_condition<TestType>(library, "person-present", m);
  CHECK_THAT(present.explain({m, sim.state(), world}).reason, Catch::Contains("nobody is in the world"));
  world.people.push_back({"alice", Eigen::Vector3d(-1, 1, 1.7)});  // behind and to the left
  CHECK(present.holds({m, sim.state(), world}));

  Parameters parameters;
  parameters.set("person", std::string("alice"));
  parameters.set("duration", 6.0);
  const auto result = run_task(facing, sim, world, parameters, 10.0);
  INFO(result.reason);
  REQUIRE(result.completed());
  CHECK(result.sent(MessageKind::goal_achieved));
  CHECK(std::abs(facing_error(sim.state().base, Eigen::Vector2d(-1, 1))) < 0.05);
  // The plugin's run may command only its chains, like any other: the base moved, nothing else.
  CHECK(sim.state().position.cwiseAbs().maxCoeff() == Approx(RobotState<TestType>(m).position.cwiseAbs().maxCoeff()));
}

TEST_CASE("missing files, missing entry points and other ABI versions are refused with reasons", "[task][plugin]") {
  auto error_of = [](const std::string& path) -> std::string {
    try {
      PluginLibrary::open(path);
    } catch (const LoadError& error) {
      return error.what();
    }
    return "no error";
  };
  CHECK_THAT(error_of("/nonexistent/grasp.so"),
             Catch::Contains("/nonexistent/grasp.so") && Catch::Contains("cannot load the plugin"));
  CHECK_THAT(error_of(TASKMATRIX_NO_ENTRY_PLUGIN), Catch::Contains("no 'taskmatrix_plugin' entry point"));
  CHECK_THAT(error_of(TASKMATRIX_BAD_VERSION_PLUGIN),
             Catch::Contains("ABI version 999") && Catch::Contains("rebuild it"));
  const auto library = PluginLibrary::open(TASKMATRIX_FACING_PLUGIN);
  CHECK_THROWS_WITH(PluginTask<test::Humanoid26>(library, "juggle", test::model<test::Humanoid26>()),
                    Catch::Contains("has no task 'juggle'"));
}
