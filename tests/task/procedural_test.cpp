// The procedural seed tasks in the kinematic simulator on both robots: reach (with and without
// walking), grasp and release (the object is held, carried, and stays put after release), and
// facing a person who walks around the robot.
#include "../test_robots.hpp"

#include <taskmatrix/fcl/grasp_skill.hpp>
#include <taskmatrix/ompl/planning_skill.hpp>
#include <taskmatrix/task/facing.hpp>
#include <taskmatrix/task/grasp_release.hpp>
#include <taskmatrix/task/reach.hpp>
#include <taskmatrix/task/run_task.hpp>

#include <catch2/catch.hpp>

using namespace taskmatrix;
namespace tmompl = taskmatrix::ompl;  // OMPL and FCL own the global names: spell the adapters out
namespace tmfcl = taskmatrix::fcl;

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
  return link_pose(m, *m.description.find_link(m.chains[m.chains.at("rightarm")].tip_link), q, BasePose{}).translation();
}

Parameters target(const Eigen::Vector3d& p) {
  Parameters parameters;
  parameters.set("target", ParameterValue(p));
  return parameters;
}
}  // namespace

TEMPLATE_TEST_CASE("reach brings the hand to a point, walking first when it is out of reach", "[task][reach]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  ReachTask<TestType> reach(std::make_shared<tmompl::PlanningSkill<TestType>>(m));
  const int tip = *m.description.find_link(m.chains[m.chains.at("rightarm")].tip_link);
  WorldState world;
  double worst_velocity = 0;
  auto watch = [&](const RobotState<TestType>& s) {
    for (int i = 0; i < m.dof(); ++i) worst_velocity = std::max(worst_velocity, std::abs(s.velocity(i)) / m.max_velocity(i));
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

TEMPLATE_TEST_CASE("grasp holds the object, the hand carries it, release leaves it where it is", "[task][grasp][release]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  auto skill = std::make_shared<tmfcl::GraspSkill<TestType>>(m);
  GraspTask<TestType> grasp(skill);
  ReleaseTask<TestType> release(test::posture<TestType>("ungrasp-posture.xml"));
  const ChainId hand = m.chains.at("righthand");
  KinematicSimulator<TestType> sim(m, 0.002, at_rest<TestType>());
  // A cylinder in the open hand, placed where the grasp skill wants it for the palm as it is.
  const int palm = palm_link(m, hand);
  const Eigen::Isometry3d palm_now = link_pose(m, palm, sim.state().position, sim.state().base);
  tmfcl::GraspPlanner<TestType> planner(m, hand);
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
  CHECK(((data.link_pose[static_cast<std::size_t>(palm)].inverse() * carried).translation() - world.objects[0].grip.translation()).norm() < 1e-9);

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
  world.objects.push_back({"far", Eigen::Isometry3d(Eigen::Translation3d(1.0, 1.0, 0.5)), Shape::cylinder(0.012, 0.08), {}});
  Parameters far;
  far.set("object", std::string("far"));
  const auto refused = run_task(grasp, sim, world, far, 10.0);
  CHECK(refused.state == RunState::failed);
  CHECK_THAT(refused.reason, Catch::Contains("reach it first"));
}

TEMPLATE_TEST_CASE("facing turns to a person and keeps facing them as they walk around", "[task][facing]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  FacingTask<TestType> facing;
  KinematicSimulator<TestType> sim(m, 0.005, at_rest<TestType>());
  WorldState world;
  world.people.push_back({"alice", Eigen::Vector3d(0, 2, 1.7)});  // to the robot's left
  const double speed = 0.3 * m.base.max_angular_velocity;             // rad/s around the robot
  double worst_after_settling = 0;
  auto walk = [&](const RobotState<TestType>& s) {
    const double t = sim.time();
    world.people[0].position = Eigen::Vector3d(2 * std::cos(M_PI / 2 + speed * t), 2 * std::sin(M_PI / 2 + speed * t), 1.7);
    if (t > 4.0) worst_after_settling = std::max(worst_after_settling, std::abs(facing_error(s.base, world.people[0].position.head<2>())));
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
  CHECK_THAT(run_task(facing, sim, world, nobody, 1.0).reason, Catch::Contains("no person called 'bob'"));
}
