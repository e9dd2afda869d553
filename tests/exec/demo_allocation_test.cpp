// Every built-in task steps without allocating (issue 15): the two demos' macro tasks, from the
// installed demos.matrix.xml, run with the counting allocator armed around tick() only —
// pick-and-place far from the table (reach walking to the cup, grasp, reach carrying it to the
// place, release) and facing-and-waving (facing, the postural get-ready-to-wave, the canned wave),
// on the kinematic simulator. Planning, IK searches and the grasp's contact check run in service()
// and are not counted; every phase of every run after its start is.
#include "../test_robots.hpp"
#include "counting_allocator.hpp"

#include <taskmatrix/scenario/scenario.hpp>
#include <taskmatrix/scenario/table_world.hpp>

#include <catch2/catch.hpp>

#include <set>
#include <string>

using namespace taskmatrix;
using R = test::Humanoid26;

namespace {

const scenario::Library<R>& library() {
  static const scenario::Library<R> lib(test::model<R>(), installed_robot("humanoid26"));
  return lib;
}

// Runs machine `name` with `parameters` until it ends (at most `limit` simulated s), counting
// allocations in tick() only. Returns the machine's status; `states` gets the states that ran.
TaskStatus run_counted(const std::string& name, const Parameters& parameters, WorldState& world, double limit,
                       std::set<std::string>& states, long& allocations) {
  const auto& m = test::model<R>();
  const auto machine = library().machine(name, installed_robots_directory() + "/demos.matrix.xml");
  KinematicSimulator<R> sim(m, 0.005, library().rest_state());
  ExecutionManager<R> manager(m, sim, world);
  robot_kinematics_data<R> kinematics(m);
  auto command = sim.hold();
  const auto admission = manager.request(machine, parameters);
  REQUIRE(admission);
  test::reset_allocations();
  while (sim.time() < limit && !ended(manager.status(admission.id))) {
    if (!world.people.empty()) world.people[0].position.x() = 2.0 + 0.3 * std::sin(0.5 * sim.time());
    manager.service();
    test::count_allocations(true);
    manager.tick(sim.time(), command);
    test::count_allocations(false);
    sim.step(command);
    robot_kinematics<R>::forward(m, kinematics, sim.state().position, sim.state().base);
    carry_held_objects(m, kinematics, world);
  }
  allocations = test::allocations();
  manager.service();
  manager.log().for_each([&](const LogEntry& e) {
    if (e.event == LogEvent::ended && e.status == TaskStatus::completed) states.insert(e.name.str());
  });
  return manager.status(admission.id);
}

}  // namespace

TEST_CASE("pick-and-place, walking to the cup, allocates nothing in any tick", "[exec][realtime]") {
  // The counter counts in this executable: a sanity check that the test can fail.
  test::reset_allocations();
  test::count_allocations(true);
  ::operator delete(::operator new(16));
  test::count_allocations(false);
  REQUIRE(test::allocations() == 1);
  WorldState world = scenario::table_world(test::model<R>(), library().posture("rest.xml"), 1.5);
  Parameters parameters;
  parameters.set("object", std::string("cup"));
  parameters.set("place", scenario::place_for(world));
  std::set<std::string> states;
  long allocations = -1;
  const auto status = run_counted("pick-and-place", parameters, world, 120.0, states, allocations);
  CHECK(status == TaskStatus::completed);
  for (const char* state : {"pick-and-place/reach-object", "pick-and-place/grasp", "pick-and-place/reach-place",
                            "pick-and-place/release"}) {
    INFO(state);
    CHECK(states.count(state) == 1);
  }
  CHECK(allocations == 0);
}

TEST_CASE("facing-and-waving allocates nothing in any tick", "[exec][realtime]") {
  WorldState world;
  world.people.push_back({"alice", Eigen::Vector3d(2.0, 2.5, 1.7)});
  Parameters parameters;
  parameters.set("person", std::string("alice"));
  std::set<std::string> states;
  long allocations = -1;
  const auto status = run_counted("facing-and-waving", parameters, world, 60.0, states, allocations);
  CHECK(status == TaskStatus::completed);
  std::string ran;
  for (const auto& s : states) ran += s + " ";
  INFO("completed: " << ran);
  CHECK(states.size() >= 2);  // get-ready and wave at least (facing is terminated, not completed)
  CHECK(allocations == 0);
}

TEMPLATE_TEST_CASE("the greeting (paper Fig. 3) bows with the robot's own bow, then waves, allocating nothing",
                   "[demo][greeting]", TASKMATRIX_TEST_ROBOTS) {
  using T = TestType;
  const auto& m = test::model<T>();
  const scenario::Library<T> lib(m, installed_robot(m.name));
  // Its chains are its states' on this robot: the bow's (head and legs, or head and both arms) and an arm.
  const auto machine = lib.machine("greeting", installed_robots_directory() + "/demos.matrix.xml");
  KinematicSimulator<T> sim(m, 0.005, lib.rest_state());
  WorldState world;
  ExecutionManager<T> manager(m, sim, world);
  auto command = sim.hold();
  Parameters parameters;
  parameters.set("waves", 2.0);
  const auto admission = manager.request(machine, parameters);
  INFO(admission.reason);
  REQUIRE(admission);
  test::reset_allocations();
  while (sim.time() < 30 && !ended(manager.status(admission.id))) {
    manager.service();
    test::count_allocations(true);
    manager.tick(sim.time(), command);
    test::count_allocations(false);
    sim.step(command);
  }
  INFO(manager.reason(admission.id));
  CHECK(manager.status(admission.id) == TaskStatus::completed);
  CHECK(test::allocations() == 0);
  std::vector<std::string> order;
  manager.log().for_each([&](const LogEntry& e) {
    if (e.event == LogEvent::admitted && e.parent == admission.id) order.emplace_back(e.name.c_str());
  });
  CHECK(order == std::vector<std::string>{"greeting/bow", "greeting/get-ready-to-wave", "greeting/wave"});
}
