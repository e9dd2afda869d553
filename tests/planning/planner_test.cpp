// The OMPL motion planner on every project robot: around an obstacle that blocks the straight
// line to the wave-ready posture, clean failures for blocked and unreachable goals, planner choice.
#include "../test_robots.hpp"

#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/planning/planner.hpp>
#include <taskmatrix/runtime_robot.hpp>

#include <catch2/catch.hpp>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

using namespace taskmatrix;

namespace {

template <class R>
planning::MotionPlanner<R> make_planner() {
  const auto& model = test::model<R>();
  return planning::MotionPlanner<R>(
      model, collision::read_collision_exclusions(model, taskmatrix::installed_robot(model.name)));
}

/// World position of the centre of `link`'s first primitive at `q`.
template <class R>
Eigen::Vector3d link_centre(const JointVector<R>& q, int link) {
  const auto& model = test::model<R>();
  KinematicsData<R> data(model);
  forward_kinematics(model, data, q, BasePose{});
  return data.link_pose[static_cast<std::size_t>(link)] *
         model.description.links[static_cast<std::size_t>(link)].collision.at(0).origin.translation();
}

/// A straight two-way-point "plan", to check the joint-space line densely.
template <class R>
planning::PlanResult<R> straight_line(const JointVector<R>& a, const JointVector<R>& b) {
  planning::PlanResult<R> line;
  line.waypoints = {a, b};
  return line;
}

/// The wave scene: a box on the hand's path half-way along the straight line from rest to
/// wave-ready, as large as start and goal allow. Returns false when no size works.
template <class R>
bool wave_scene(planning::MotionPlanner<R>& planner, const JointVector<R>& start, const JointVector<R>& goal,
                WorldState& world) {
  const auto& model = test::model<R>();
  const int hand = *model.description.find_link(model.chains[model.chains.at("rightarm")].tip_link);
  const Eigen::Vector3d centre = link_centre<R>((start + goal) / 2, hand);
  for (double size : {0.15, 0.12, 0.09, 0.06}) {
    world.objects = {
        WorldObject{"block", Eigen::Isometry3d(Eigen::Translation3d(centre)), Shape::box(size, size, size), {}}};
    planner.set_world(world);
    if (planner.valid(start) && planner.valid(goal) &&
        !planner.path_is_collision_free(straight_line<R>(start, goal), 0.002))
      return true;
  }
  return false;
}

template <class R>
bool same_path(const planning::PlanResult<R>& a, const planning::PlanResult<R>& b) {
  if (!a.success || !b.success || a.waypoints.size() != b.waypoints.size()) return false;
  for (std::size_t i = 0; i < a.waypoints.size(); ++i)
    if (a.waypoints[i] != b.waypoints[i]) return false;
  return true;
}

}  // namespace

TEMPLATE_TEST_CASE("the planner reaches wave-ready around a box that blocks the straight line", "[planning]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& model = test::model<TestType>();
  auto planner = make_planner<TestType>();
  const auto wave = test::posture<TestType>("wave-posture.xml");
  const JointVector<TestType> start = test::posture_vector<TestType>("rest.xml");
  JointVector<TestType> goal = start;
  wave.apply_to(goal);
  WorldState world;
  REQUIRE(wave_scene(planner, start, goal, world));
  std::string why;
  CHECK_FALSE(planner.path_is_collision_free(straight_line<TestType>(start, goal), 0.002, &why));
  CHECK(why.find("'block'") != std::string::npos);

  planning::PlannerOptions options;
  options.time_budget = 2.0;
  options.seed = 7;
  const auto result = planner.plan(start, wave, options);
  INFO(result.reason);
  REQUIRE(result.success);
  CHECK(result.reason.empty());
  CHECK(result.planner == "RRTConnect");
  CHECK(result.planning_time <= options.time_budget + 0.5);
  REQUIRE(result.waypoints.size() >= 3);  // the straight line collides, so at least one corner
  CHECK((result.waypoints.front() - start).cwiseAbs().maxCoeff() <= 1e-6);
  CHECK((result.waypoints.back() - goal).cwiseAbs().maxCoeff() <= 1e-6);
  why.clear();
  CHECK(planner.path_is_collision_free(result, 0.002, &why));
  INFO(why);
  std::vector<char> planned(static_cast<std::size_t>(model.dof()), 0);
  for (int joint : wave.joints) planned[static_cast<std::size_t>(joint)] = 1;
  for (const auto& q : result.waypoints)
    for (int i = 0; i < model.dof(); ++i)
      if (!planned[static_cast<std::size_t>(i)]) REQUIRE(q(i) == start(i));

  // As a timed trajectory: the same collision-free path, within the limits, densely in time.
  const auto trajectory = planning::planned_trajectory(model, wave.chains, result);
  JointVector<TestType> q = start, qd = model.constant(0), qdd = model.constant(0);
  for (int k = 0; k <= 2000; ++k) {
    trajectory.evaluate(trajectory.duration() * k / 2000.0, q, qd, qdd);
    REQUIRE(planner.valid(q));
    for (int joint : trajectory.joints()) {
      REQUIRE(std::abs(qd(joint)) <= model.max_velocity(joint) * (1 + 1e-9));
      REQUIRE(std::abs(qdd(joint)) <= model.max_acceleration(joint) * (1 + 1e-6));
    }
  }
  for (int joint : wave.joints) CHECK(q(joint) == Approx(goal(joint)));

  // Same seed, same path.
  const auto again = planner.plan(start, wave, options);
  REQUIRE(again.success);
  REQUIRE(again.waypoints.size() == result.waypoints.size());
  for (std::size_t i = 0; i < result.waypoints.size(); ++i) CHECK(again.waypoints[i] == result.waypoints[i]);
}

TEMPLATE_TEST_CASE("other OMPL planners by name reach the same goal", "[planning]", TASKMATRIX_TEST_ROBOTS) {
  auto planner = make_planner<TestType>();
  const auto wave = test::posture<TestType>("wave-posture.xml");
  const JointVector<TestType> start = test::posture_vector<TestType>("rest.xml");
  JointVector<TestType> goal = start;
  wave.apply_to(goal);
  WorldState world;
  REQUIRE(wave_scene(planner, start, goal, world));
  for (const char* name : {"RRT", "PRM", "KPIECE1", "BITstar"}) {
    planning::PlannerOptions options;
    options.planner = name;
    options.time_budget = 1.0;
    const auto result = planner.plan(start, wave, options);
    INFO(name << ": " << result.reason);
    CHECK(result.planner == name);
    CHECK(result.planning_time <= options.time_budget + 0.5);
    if (result.success) {
      CHECK((result.waypoints.back() - goal).cwiseAbs().maxCoeff() <= 1e-6);
      CHECK(planner.path_is_collision_free(result, 0.002));
    } else {
      CHECK(result.reason.find(std::string("no path found within 1 s by ") + name) == 0);
    }
  }
}

TEMPLATE_TEST_CASE("blocked and unreachable goals fail with a reason within the budget", "[planning]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& model = test::model<TestType>();
  auto planner = make_planner<TestType>();
  const auto wave = test::posture<TestType>("wave-posture.xml");
  const JointVector<TestType> start = test::posture_vector<TestType>("rest.xml");
  JointVector<TestType> goal = start;
  wave.apply_to(goal);
  const ChainId rightarm = model.chains.at("rightarm");
  const std::string hand_name = model.chains[rightarm].tip_link;
  const int hand = *model.description.find_link(hand_name);

  SECTION("goal inside an obstacle") {
    WorldState world;
    world.objects = {WorldObject{"crate",
                                 Eigen::Isometry3d(Eigen::Translation3d(link_centre<TestType>(goal, hand))),
                                 Shape::box(0.2, 0.2, 0.2),
                                 {}}};
    planner.set_world(world);
    const auto result = planner.plan(start, wave);
    CHECK_FALSE(result.success);
    CHECK(result.waypoints.empty());
    CHECK(result.reason.rfind("goal in collision: ", 0) == 0);
    CHECK(result.reason.find(hand_name + " vs 'crate'") != std::string::npos);
    CHECK(result.planning_time < 0.5);
  }
  SECTION("start inside an obstacle") {
    WorldState world;
    world.objects = {WorldObject{"crate",
                                 Eigen::Isometry3d(Eigen::Translation3d(link_centre<TestType>(start, hand))),
                                 Shape::box(0.12, 0.12, 0.12),
                                 {}}};
    planner.set_world(world);
    const auto result = planner.plan(start, wave);
    CHECK_FALSE(result.success);
    CHECK(result.reason.rfind("start in collision: ", 0) == 0);
  }
  SECTION("goal outside the limits") {
    const int elbow = model.chains[rightarm].joints[3];
    JointVector<TestType> beyond = goal;
    beyond(elbow) = model.upper(elbow) + 0.1;
    const auto result = planner.plan(ChainSet::of(rightarm), start, beyond);
    CHECK_FALSE(result.success);
    CHECK(result.reason == "goal outside joint limits: " + model.joint_names[static_cast<std::size_t>(elbow)]);
  }
  SECTION("goal cut off: a plate between the open and closed finger") {
    // The hand chain is one prismatic joint, so a plate across the finger's travel splits its
    // free space in two: no planner can get through, however long it tries.
    const ChainId hand_chain = model.chains.at("righthand");
    const int joint = model.chains[hand_chain].joints.at(0);
    const int finger = *model.description.find_link(model.chains[hand_chain].tip_link);
    JointVector<TestType> open = goal, closed = goal;  // arm up in the air
    open(joint) = model.lower(joint);
    closed(joint) = model.upper(joint);
    KinematicsData<TestType> a(model), b(model);
    forward_kinematics(model, a, open, BasePose{});
    forward_kinematics(model, b, closed, BasePose{});
    const auto& geometry = model.description.links[static_cast<std::size_t>(finger)].collision.at(0);
    const Eigen::Isometry3d pa = a.link_pose[static_cast<std::size_t>(finger)] * geometry.origin;
    const Eigen::Isometry3d pb = b.link_pose[static_cast<std::size_t>(finger)] * geometry.origin;
    Eigen::Isometry3d plate = pa;
    plate.translation() = (pa.translation() + pb.translation()) / 2;
    const Eigen::Vector3d travel = pa.linear().transpose() * (pb.translation() - pa.translation());
    REQUIRE(std::abs(travel.y()) > 0.02);  // the finger moves along its own y axis
    WorldState world;
    world.objects = {
        WorldObject{"plate", plate, Shape::box(geometry.shape.size.x(), 0.004, 0.8 * geometry.shape.size.z()), {}}};
    planner.set_world(world);
    REQUIRE(planner.valid(open));
    REQUIRE(planner.valid(closed));
    planning::PlannerOptions options;
    options.time_budget = 0.5;
    const auto result = planner.plan(ChainSet::of(hand_chain), open, closed, options);
    CHECK_FALSE(result.success);
    CHECK(result.waypoints.empty());
    CHECK(result.reason == "no path found within 0.5 s by RRTConnect");
    CHECK(result.planning_time >= 0.5 - 0.05);
    CHECK(result.planning_time <= 0.5 + 0.3);
  }
}

TEST_CASE("planner names, chains and options are checked", "[planning]") {
  using R = test::Humanoid26;
  const auto& model = test::model<R>();
  auto planner = make_planner<R>();
  const auto wave = test::posture<R>("wave-posture.xml");
  const JointVector<R> start = test::posture_vector<R>("rest.xml");
  planning::PlannerOptions options;
  options.planner = "Dijkstra";
  CHECK_THROWS_WITH(planner.plan(start, wave, options), Catch::Contains("unknown planner 'Dijkstra'") &&
                                                            Catch::Contains("RRTConnect") && Catch::Contains("PRM") &&
                                                            Catch::Contains("KPIECE1") && Catch::Contains("BITstar"));
  CHECK(planning::known_planners().front() == "RRTConnect");
  CHECK_THROWS_WITH(planner.plan(ChainSet::of(model.chains.at("leftarm")), start, wave),
                    Catch::Contains("not in the chains to plan"));
  options = {};
  options.time_budget = 0;
  CHECK_THROWS_AS(planner.plan(start, wave, options), ModelError);
}

TEST_CASE("a run-time robot plans like the compiled one", "[planning]") {
  const auto model = io::load_robot_model<RuntimeRobot>(io::robots_directory() + "/humanoid26/humanoid26.chains.xml");
  planning::MotionPlanner<RuntimeRobot> planner(
      model, collision::read_collision_exclusions(model, taskmatrix::installed_robot(model.name)));
  const auto wave = io::read_posture(model, io::robots_directory() + "/humanoid26/postures/wave-posture.xml");
  const auto rest_posture = io::read_posture(model, io::robots_directory() + "/humanoid26/postures/rest.xml");
  Eigen::VectorXd start = model.constant(0);
  rest_posture.apply_to(start);
  planning::PlannerOptions options;
  options.time_budget = 1.0;
  const auto result = planner.plan(start, wave, options);
  INFO(result.reason);
  REQUIRE(result.success);
  CHECK(planner.path_is_collision_free(result, 0.002));
  for (int joint : wave.joints) CHECK(result.waypoints.back()(joint) == Approx(wave.position(joint)).margin(1e-9));
}

TEST_CASE("each plan's random numbers are its own: the same path beside other plans, OMPL's seed untouched",
          "[planning][threads]") {
  using R = test::Humanoid26;
  const auto wave = test::posture<R>("wave-posture.xml");
  const JointVector<R> start = test::posture_vector<R>("rest.xml");
  JointVector<R> goal = start;
  wave.apply_to(goal);
  auto mine = make_planner<R>();
  auto theirs = make_planner<R>();
  WorldState world;
  REQUIRE(wave_scene(mine, start, goal, world));
  theirs.set_world(world);

  planning::PlannerOptions options;
  options.seed = 7;
  planning::PlannerOptions other = options;
  other.planner = "RRT";
  other.seed = 9;

  // The program's own seeding of OMPL is left alone: after a plan, the generators it makes still
  // follow the seed it set, not the plan's.
  const auto program_seed_after_plan = [&](std::uint_fast32_t program_seed, planning::PlanResult<R>& plan) {
    const auto level = ompl::msg::getLogLevel();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // OMPL warns about re-seeding after the first number
    ompl::RNG::setSeed(program_seed);
    ompl::msg::setLogLevel(level);
    plan = mine.plan(start, wave, options);
    return ompl::RNG().getLocalSeed();
  };
  planning::PlanResult<R> alone, again;
  CHECK(program_seed_after_plan(4242, alone) != program_seed_after_plan(4243, again));
  REQUIRE(alone.success);
  CHECK(same_path(alone, again));
  const auto other_alone = theirs.plan(start, wave, other);
  REQUIRE(other_alone.success);
  options.seed = 8;
  CHECK_FALSE(same_path(alone, mine.plan(start, wave, options)));  // the seed does choose the path
  options.seed = 7;

  // Beside another plan on another thread, and another OMPL user making generators all the while
  // (each draws its seed from OMPL's process-wide seed generator), the plans come out the same.
  constexpr int rounds = 3;
  std::atomic<bool> done{false};
  std::vector<char> theirs_same(rounds, 0);
  std::thread noise([&] {
    double sum = 0;
    while (!done.load()) {
      ompl::RNG generator;
      sum += generator.uniform01();
    }
    volatile double sink = sum;  // Catch's checks are for the test's own thread
    (void)sink;
  });
  std::thread beside([&] {
    for (int k = 0; k < rounds; ++k)
      theirs_same[static_cast<std::size_t>(k)] = same_path(other_alone, theirs.plan(start, wave, other));
  });
  int mine_same = 0;
  for (int k = 0; k < rounds; ++k) mine_same += same_path(alone, mine.plan(start, wave, options)) ? 1 : 0;
  beside.join();
  done = true;
  noise.join();
  CHECK(mine_same == rounds);
  for (char same : theirs_same) CHECK(same);

  // KPIECE1 keeps a generator out of reach: it is made from OMPL's seed generator, reset to the
  // plan's seed under a lock every plan makes its OMPL objects under. Beside another plan, it
  // still comes out the same.
  options.planner = "KPIECE1";
  const auto kpiece = mine.plan(start, wave, options);
  REQUIRE(kpiece.success);
  std::fill(theirs_same.begin(), theirs_same.end(), 0);
  std::thread beside_kpiece([&] {
    for (int k = 0; k < rounds; ++k)
      theirs_same[static_cast<std::size_t>(k)] = same_path(other_alone, theirs.plan(start, wave, other));
  });
  mine_same = 0;
  for (int k = 0; k < rounds; ++k) mine_same += same_path(kpiece, mine.plan(start, wave, options)) ? 1 : 0;
  beside_kpiece.join();
  CHECK(mine_same == rounds);
  for (char same : theirs_same) CHECK(same);
}
