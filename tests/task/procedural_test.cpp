// The procedural seed tasks in the kinematic simulator on both robots: reach (with and without
// walking), grasp and release (the object is held, carried, and stays put after release), reach
// for an object and carry it to a place (pick and place, with and without walking), and facing a
// person who walks around the robot.
#include "../test_robots.hpp"

#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/collision/grasp_skill.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/task/facing.hpp>
#include <taskmatrix/task/grasp_release.hpp>
#include <taskmatrix/task/reach.hpp>
#include <taskmatrix/task/run_task.hpp>

#include <catch2/catch.hpp>

#include <algorithm>

using namespace taskmatrix;

namespace {
template <class R>
RobotState<R> at_rest() {
  RobotState<R> state(test::model<R>());
  state.position = test::posture_vector<R>("rest.xml");
  return state;
}

// Where the right arm's tip is with the arm raised forward: a point it can reach.
template <class R>
Eigen::Vector3d reachable_point() {
  const auto& m = test::model<R>();
  JointVector<R> q = test::posture_vector<R>("rest.xml");
  const auto& arm = m.chains[m.chains.at("rightarm")].joints;
  q(arm[0]) = -0.8;  // shoulder pitch forward
  q(arm[3]) = -0.7;  // elbow
  return link_pose(m, *m.description.find_link(m.chains[m.chains.at("rightarm")].tip_link), q, BasePose{})
      .translation();
}

Parameters target(const Eigen::Vector3d& p) {
  Parameters parameters;
  parameters.set("target", ParameterValue(p));
  return parameters;
}

// A cup the hand can close on, standing on a table at the right arm's side: level with the shoulder
// (in x), 25 cm outboard of it, its centre at 60% of the shoulder's height. Both robots can take it
// from above there: the humanoid's 5-joint arm only with the forearm hanging from an elbow held
// out to the side (its wrist only turns about the forearm), so its base steps a little first (and
// sideways along the table to put the cup down upright).
// `ahead` moves table and cup forward. objects[0] is the table, objects[1] the cup.
template <class R>
WorldState table_with_cup(double ahead) {
  const auto& m = test::model<R>();
  const int first = m.chains[m.chains.at("rightarm")].joints.front();
  const int shoulder =
      m.description.joints[static_cast<std::size_t>(m.joint_of_index[static_cast<std::size_t>(first)])].child_link;
  const Eigen::Vector3d s = link_pose(m, shoulder, test::posture_vector<R>("rest.xml"), BasePose{}).translation();
  const Eigen::Vector3d cup(s.x() + ahead, s.y() - 0.25, 0.6 * s.z());
  const double length = 0.12, top = cup.z() - length / 2;
  WorldState world;
  // 1 m along x, 40 cm deep, its near edge 6 cm in from the cup.
  world.objects.push_back({"table",
                           Eigen::Isometry3d(Eigen::Translation3d(cup.x(), cup.y() + 0.06 - 0.2, top / 2)),
                           Shape::box(1.0, 0.4, top),
                           {}});
  world.objects.push_back({"cup", Eigen::Isometry3d(Eigen::Translation3d(cup)), Shape::cylinder(0.014, length), {}});
  return world;
}

Parameters reach_for(const char* name, ParameterValue value) {
  Parameters parameters;
  parameters.set(name, std::move(value));
  return parameters;
}
}  // namespace

TEMPLATE_TEST_CASE("reach brings the hand to a point, walking first when it is out of reach", "[task][reach]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  ReachTask<TestType> reach(
      std::make_shared<planning::PlanningSkill<TestType>>(m, taskmatrix::installed_robot(m.name)));
  const int tip = *m.description.find_link(m.chains[m.chains.at("rightarm")].tip_link);
  WorldState world;
  double worst_velocity = 0;
  auto watch = [&](const RobotState<TestType>& s) {
    for (int i = 0; i < m.dof(); ++i)
      worst_velocity = std::max(worst_velocity, std::abs(s.velocity(i)) / m.max_velocity(i));
  };

  SECTION("within reach: the arm alone moves") {
    KinematicSimulator<TestType> sim(m, 0.002, at_rest<TestType>());
    const Eigen::Vector3d point = reachable_point<TestType>();
    const auto result = run_task(reach, sim, world, target(point), 30.0, ChainSet{}, watch);
    INFO(result.reason);
    REQUIRE(result.completed());
    CHECK(result.sent(MessageKind::planning_started));
    CHECK((link_pose(m, tip, sim.state().position, sim.state().base).translation() - point).norm() <= 0.01);
    CHECK(std::hypot(sim.state().base.x, sim.state().base.y) < 1e-9);
    CHECK(worst_velocity <= 1.0 + 1e-9);
  }
  SECTION("a point two metres ahead: it walks, then reaches") {
    KinematicSimulator<TestType> sim(m, 0.005, at_rest<TestType>());
    const Eigen::Vector3d point = reachable_point<TestType>() + Eigen::Vector3d(2.0, 0.5, 0.0);
    const auto result = run_task(reach, sim, world, target(point), 60.0, ChainSet{}, watch);
    INFO(result.reason);
    REQUIRE(result.completed());
    CHECK((link_pose(m, tip, sim.state().position, sim.state().base).translation() - point).norm() <= 0.01);
    CHECK(std::hypot(sim.state().base.x, sim.state().base.y) > 1.0);
    CHECK(worst_velocity <= 1.0 + 1e-9);
  }
  SECTION("a point far overhead cannot be reached, and it says so") {
    KinematicSimulator<TestType> sim(m, 0.005, at_rest<TestType>());
    const auto result = run_task(reach, sim, world, target(Eigen::Vector3d(0.5, -0.2, 4.0)), 60.0);
    CHECK(result.state == RunState::failed);
    CHECK_THAT(result.reason, Catch::Contains("out of reach"));
  }
}

TEMPLATE_TEST_CASE("grasp holds the object, the hand carries it, release leaves it where it is",
                   "[task][grasp][release]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  auto skill = std::make_shared<collision::GraspSkill<TestType>>(m, taskmatrix::installed_robot(m.name));
  GraspTask<TestType> grasp(skill);
  ReleaseTask<TestType> release(test::posture<TestType>("ungrasp-posture.xml"));
  const ChainId hand = m.chains.at("righthand");
  KinematicSimulator<TestType> sim(m, 0.002, at_rest<TestType>());
  // A cylinder in the open hand, placed where the grasp skill wants it for the palm as it is.
  const int palm = palm_link(m, hand);
  const Eigen::Isometry3d palm_now = link_pose(m, palm, sim.state().position, sim.state().base);
  collision::GraspPlanner<TestType> planner(m, hand);
  const Eigen::Vector3d fingers = palm_now.linear() * planner.finger_direction();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), -fingers).toRotationMatrix();
  pose.translation() = palm_now.translation() + 0.12 * fingers;
  WorldState world;
  world.objects.push_back({"cup", pose, Shape::cylinder(0.012, 0.08), {}});
  const auto plan = skill->configure(hand, world.objects[0], palm_now);
  REQUIRE(plan.success);
  world.objects[0].pose.translation() += palm_now.translation() - plan.palm_pose.translation();

  Parameters cup;
  cup.set("object", std::string("cup"));
  const auto grasped = run_task(grasp, sim, world, cup, 10.0);
  INFO(grasped.reason);
  REQUIRE(grasped.completed());
  REQUIRE(world.objects[0].held_by == hand);
  const double gap = skill->clearance(hand, sim.state().position, sim.state().base, world.objects[0]);
  CHECK(gap >= 0);
  CHECK(gap <= 1e-3);

  // Carried: move the arm and the cup moves with the palm.
  KinematicsData<TestType> data(m);
  auto command = sim.hold();
  command.position(m.chains[m.chains.at("rightarm")].joints[0]) = -0.5;
  for (int i = 0; i < 1500; ++i) sim.step(command);
  forward_kinematics(m, data, sim.state().position, sim.state().base);
  carry_held_objects(m, data, world);
  const Eigen::Isometry3d carried = world.objects[0].pose;
  CHECK((carried.translation() - pose.translation()).norm() > 0.05);
  CHECK(((data.link_pose[static_cast<std::size_t>(palm)].inverse() * carried).translation() -
         world.objects[0].grip.translation())
            .norm() < 1e-9);

  // Released: the hand opens and the cup stays put while the arm moves on.
  const auto released = run_task(release, sim, world, Parameters{}, 10.0);
  INFO(released.reason);
  REQUIRE(released.completed());
  CHECK_FALSE(world.objects[0].held_by);
  command = sim.hold();
  command.position(m.chains[m.chains.at("rightarm")].joints[0]) = 0.0;
  for (int i = 0; i < 1500; ++i) sim.step(command);
  forward_kinematics(m, data, sim.state().position, sim.state().base);
  carry_held_objects(m, data, world);
  CHECK((world.objects[0].pose.translation() - carried.translation()).norm() < 1e-12);

  // A hand that is not at the object is refused before it closes.
  world.objects.push_back(
      {"far", Eigen::Isometry3d(Eigen::Translation3d(1.0, 1.0, 0.5)), Shape::cylinder(0.012, 0.08), {}});
  Parameters far;
  far.set("object", std::string("far"));
  const auto refused = run_task(grasp, sim, world, far, 10.0);
  CHECK(refused.state == RunState::failed);
  CHECK_THAT(refused.reason, Catch::Contains("reach it first"));
}

TEMPLATE_TEST_CASE("reach brings the hand to an object's grasp pose, and carries a held object to a place",
                   "[task][reach][grasp][release]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  auto planner = std::make_shared<planning::PlanningSkill<TestType>>(m, taskmatrix::installed_robot(m.name));
  auto grasping = std::make_shared<collision::GraspSkill<TestType>>(m, taskmatrix::installed_robot(m.name));
  ReachTask<TestType> reach(planner, "reach", grasping);
  GraspTask<TestType> grasp(grasping);
  ReleaseTask<TestType> release(test::posture<TestType>("ungrasp-posture.xml"));
  const ChainId hand = m.chains.at("righthand");
  const int palm = palm_link(m, hand);
  KinematicSimulator<TestType> sim(m, 0.005, at_rest<TestType>());

  // After every step: carry what is held, and check the whole robot against itself, the table and
  // the cup (the hand holding it excepted) with the full collision model. (The held cup itself may
  // touch the table: it stands on it until it is lifted off.)
  collision::CollisionModel<TestType> collision(
      m, collision::read_collision_exclusions(m, taskmatrix::installed_robot(m.name)));
  KinematicsData<TestType> data(m);
  WorldState world;
  int contacts = 0;
  std::string first_contact;
  auto observe = [&](const RobotState<TestType>& s) {
    forward_kinematics(m, data, s.position, s.base);
    carry_held_objects(m, data, world);
    collision.set_world(world);
    collision.update(data);
    std::vector<collision::WorldContact> touching;
    collision.world_collision(&touching);
    touching.erase(std::remove_if(touching.begin(), touching.end(),
                                  [](const collision::WorldContact& c) { return !c.held.empty(); }),
                   touching.end());
    std::vector<std::pair<int, int>> self;
    collision.self_collision(&self);
    if ((!touching.empty() || !self.empty()) && contacts++ == 0)
      first_contact = collision.describe(touching) + collision.describe(self) + " at t = " + std::to_string(sim.time());
  };
  auto pick_and_place = [&](double ahead, double time_limit) {
    world = table_with_cup<TestType>(ahead);
    const Eigen::Vector3d place =
        world.objects[1].pose.translation() + Eigen::Vector3d(0.25, 0.0, 0.01);  // along the table, just above it

    const auto reached =
        run_task(reach, sim, world, reach_for("object", std::string("cup")), time_limit, ChainSet{}, observe);
    INFO("reach the cup: " << reached.reason);
    REQUIRE(reached.completed());
    CHECK(reached.sent(MessageKind::planning_started));
    // The palm is where the grasp skill wants it for the cup (what the grasp task checks first).
    const Eigen::Isometry3d palm_now = link_pose(m, palm, sim.state().position, sim.state().base);
    CHECK((grasping->configure(hand, world.objects[1], palm_now).palm_pose.translation() - palm_now.translation())
              .norm() < 1e-3);

    const auto grasped =
        run_task(grasp, sim, world, reach_for("object", std::string("cup")), 10.0, ChainSet{}, observe);
    INFO("grasp: " << grasped.reason);
    REQUIRE(grasped.completed());
    REQUIRE(world.objects[1].held_by == hand);
    // The planner carries it with the hand: held a millimetre lower, it would be in the table.
    std::string why;
    WorldState lower = world;
    lower.objects[1].grip.translation() -= palm_now.linear().transpose() * Eigen::Vector3d(0, 0, 0.001);
    CHECK_FALSE(planner->valid(sim.state().position, sim.state().base, lower, &why));
    CHECK_THAT(why, Catch::Contains("'cup' (held by") && Catch::Contains("vs 'table'"));

    const auto carried = run_task(reach, sim, world, reach_for("place", place), time_limit, ChainSet{}, observe);
    INFO("carry it to the place: " << carried.reason);
    REQUIRE(carried.completed());
    CHECK((world.objects[1].pose.translation() - place).norm() < 0.02);
    CHECK(std::abs(world.objects[1].pose.linear()(2, 2)) > std::cos(0.05));      // still upright
    CHECK(planner->valid(sim.state().position, sim.state().base, world, &why));  // just above the table

    const auto released = run_task(release, sim, world, Parameters{}, 10.0, ChainSet{}, observe);
    INFO("release: " << released.reason);
    REQUIRE(released.completed());
    CHECK_FALSE(world.objects[1].held_by);
    CHECK((world.objects[1].pose.translation() - place).norm() < 0.02);
    INFO("first contact: " << first_contact);
    CHECK(contacts == 0);
  };

  SECTION("within reach") {
    pick_and_place(0.0, 30.0);
    CHECK(std::hypot(sim.state().base.x, sim.state().base.y) < 0.3);  // a step at most
  }
  SECTION("1.5 m further away: it walks, then reaches and grasps") {
    pick_and_place(1.5, 60.0);
    CHECK(sim.state().base.x > 1.0);
  }
  SECTION("what it refuses, and why") {
    world = table_with_cup<TestType>(0.0);
    Parameters both = reach_for("object", std::string("cup"));
    both.set("target", ParameterValue(Eigen::Vector3d(0.3, -0.2, 1.0)));
    CHECK_THAT(run_task(reach, sim, world, both, 1.0).reason,
               Catch::Contains("exactly one of `target`") && Catch::Contains("`place`"));
    CHECK_THAT(run_task(reach, sim, world, Parameters{}, 1.0).reason, Catch::Contains("exactly one of"));
    ReachTask<TestType> blind(planner);
    CHECK_THAT(run_task(blind, sim, world, reach_for("object", std::string("cup")), 1.0).reason,
               Catch::Contains("needs a grasping skill"));
    CHECK_THAT(run_task(reach, sim, world, reach_for("object", std::string("mug")), 1.0).reason,
               Catch::Contains("no object called 'mug'"));
    CHECK_THAT(run_task(reach, sim, world, reach_for("place", Eigen::Vector3d(0.3, -0.5, 0.9)), 1.0).reason,
               Catch::Contains("holds nothing to place"));
  }
}

TEMPLATE_TEST_CASE("facing turns to a person and keeps facing them as they walk around", "[task][facing]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  FacingTask<TestType> facing;
  KinematicSimulator<TestType> sim(m, 0.005, at_rest<TestType>());
  WorldState world;
  world.people.push_back({"alice", Eigen::Vector3d(0, 2, 1.7)});  // to the robot's left
  const double speed = 0.3 * m.base.max_angular_velocity;         // rad/s around the robot
  double worst_after_settling = 0;
  auto walk = [&](const RobotState<TestType>& s) {
    const double t = sim.time();
    world.people[0].position =
        Eigen::Vector3d(2 * std::cos(M_PI / 2 + speed * t), 2 * std::sin(M_PI / 2 + speed * t), 1.7);
    if (t > 4.0)
      worst_after_settling =
          std::max(worst_after_settling, std::abs(facing_error(s.base, world.people[0].position.head<2>())));
  };
  Parameters parameters;
  parameters.set("person", std::string("alice"));
  parameters.set("duration", 10.0);
  const auto result = run_task(facing, sim, world, parameters, 20.0, ChainSet{}, walk);
  INFO(result.reason << "; worst error after settling " << worst_after_settling);
  REQUIRE(result.completed());
  CHECK(result.sent(MessageKind::goal_achieved));
  CHECK(worst_after_settling < 0.05 + 0.02);  // within tolerance, with the lag of a moving target
  Parameters nobody;
  nobody.set("person", std::string("bob"));
  nobody.set("search", 0.0);
  CHECK_THAT(run_task(facing, sim, world, nobody, 1.0).reason, Catch::Contains("no person called 'bob'"));
  nobody.set("search", 2.0);
  CHECK_THAT(run_task(facing, sim, world, nobody, 5.0).reason,
             Catch::Contains("no person called 'bob' seen in 2.0 s of turning to look for them"));
}

TEMPLATE_TEST_CASE(
    "facing searches for a person it cannot see yet: it turns until they come into view, then faces them",
    "[task][facing]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  FacingTask<TestType> facing;
  KinematicSimulator<TestType> sim(m, 0.005, at_rest<TestType>());
  // Bob stands behind the robot, to its right. Perception (here: a camera seeing 30 degrees either
  // side of the heading, up to 5 m) puts him in the world once he is in view, and takes him out
  // when he is not.
  const Eigen::Vector3d bob(-2.0, -1.0, 1.7);
  WorldState world;
  double seen_at = -1;
  int turned_back = 0;
  auto camera = [&](const RobotState<TestType>& s) {
    const bool in_view = std::abs(facing_error(s.base, bob.head<2>())) <= M_PI / 6 && bob.head<2>().norm() <= 5;
    if (in_view && world.people.empty()) {
      world.people.push_back({"bob", bob});
      if (seen_at < 0) seen_at = sim.time();
    } else if (!in_view && !world.people.empty()) {
      world.people.clear();
      ++turned_back;
    }
  };
  Parameters parameters;
  parameters.set("person", std::string("bob"));
  parameters.set("duration", 20.0);
  const auto result = run_task(facing, sim, world, parameters, 30.0, ChainSet{}, camera);
  INFO(result.reason);
  REQUIRE(result.completed());
  CHECK(result.sent(MessageKind::goal_achieved));
  REQUIRE(seen_at > 0);     // he was not in view at the start: it turned to find him
  CHECK(turned_back == 0);  // once found, never lost again
  CHECK(std::abs(facing_error(sim.state().base, bob.head<2>())) <= 0.05 + 1e-9);
  // Turning left at half its top speed, the person behind it to the right comes into view after
  // about (the bearing's angle from the start heading, less the camera's half width) / that speed.
  const double bearing = std::remainder(std::atan2(bob.y(), bob.x()) - at_rest<TestType>().base.yaw, 2 * M_PI);
  const double left = bearing - M_PI / 6 > 0 ? bearing - M_PI / 6 : bearing - M_PI / 6 + 2 * M_PI;
  CHECK(seen_at == Approx(left / (0.5 * m.base.max_angular_velocity)).margin(0.25));
}
