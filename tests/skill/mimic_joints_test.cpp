// URDF mimic joints (issue 14): a follower is set from its leader everywhere, in the kinematics
// (both policies), the Jacobians, planning and the commands the robot is sent. On the project's
// test robot tests/data/mimic_arm, whose wrist follows the elbow on the arm's path to its tip (one
// follower of a follower) and whose right finger mirrors the left.
#include "../load_error.hpp"
#include "../temp_dir.hpp"

#include <catch2/catch.hpp>

#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/grasp.hpp>
#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/runtime_robot.hpp>
#include <taskmatrix/sim/dynamic_simulator.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/simbody/kinematics.hpp>
#include <taskmatrix/skill/kinematics.hpp>
#include <taskmatrix/task/reach.hpp>

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

using namespace taskmatrix;

namespace mimic_test {
using Robot = RuntimeRobot;

std::string folder() { return std::string(TASKMATRIX_TEST_DATA_DIR) + "/mimic_arm"; }

const RobotModel<Robot>& arm() {
  static const RobotModel<Robot> model = io::load_robot_model<Robot>(folder() + "/mimic_arm.chains.xml");
  return model;
}

// The same robot with its mimic rules removed: every joint its own (the reference the coupled
// model must agree with once the followers are set by hand).
RobotModel<Robot> uncoupled() {
  RobotModel<Robot> model = arm();
  for (auto& joint : model.description.joints) {
    joint.mimic_joint = joint.mimic_index = -1;
    joint.mimic_multiplier = 1;
    joint.mimic_offset = 0;
  }
  model.collect_mimics();
  return model;
}

// `q` with its followers set from their leaders by each mimic rule, unclamped.
JointVector<Robot> coupled(const RobotModel<Robot>& m, JointVector<Robot> q) {
  for (const auto& mimic : m.mimics) q(mimic.follower) = mimic.multiplier * q(mimic.leader) + mimic.offset;
  return q;
}

JointVector<Robot> random_inside(const RobotModel<Robot>& m, std::mt19937& rng) {
  JointVector<Robot> q = m.constant(0);
  for (int i = 0; i < m.dof(); ++i) q(i) = std::uniform_real_distribution<double>(m.lower(i), m.upper(i))(rng);
  return q;
}

// The file `urdf` with `from` replaced by `to`, written to a scratch folder with the chain map.
std::string edited_urdf(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(folder() + "/mimic_arm.urdf");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  s.replace(at, from.size(), to);
  const std::string path = test::tmp_dir() + "/" + name + ".urdf";
  std::ofstream(path) << s;
  return path;
}
}  // namespace mimic_test

using namespace mimic_test;

TEST_CASE("a URDF's mimic joints load as followers of their first leader, said in the load report", "[mimic]") {
  const auto& m = arm();
  REQUIRE(m.dof() == 7);  // followers keep their places in the joint vector
  REQUIRE(m.mimics.size() == 3);
  auto rule = [&](const char* follower) {
    for (const auto& mimic : m.mimics)
      if (mimic.follower == m.joint_index(follower)) return mimic;
    FAIL("no rule for " << follower);
    return MimicJoint{};
  };
  CHECK(rule("wrist_pitch").leader == m.joint_index("elbow"));
  CHECK(rule("wrist_pitch").multiplier == Approx(0.5));
  CHECK(rule("wrist_pitch").offset == Approx(0.1));
  // wrist_roll mimics wrist_pitch: composed to the elbow, 2 * (0.5 elbow + 0.1).
  CHECK(rule("wrist_roll").leader == m.joint_index("elbow"));
  CHECK(rule("wrist_roll").multiplier == Approx(1.0));
  CHECK(rule("wrist_roll").offset == Approx(0.2));
  CHECK(rule("finger_right_joint").leader == m.joint_index("finger_left_joint"));
  CHECK(rule("finger_right_joint").multiplier == Approx(-1.0));
  CHECK(m.is_follower(m.joint_index("wrist_roll")));
  CHECK_FALSE(m.is_follower(m.joint_index("elbow")));
  std::string report;
  for (const auto& line : m.description.warnings) report += line + "\n";
  CHECK_THAT(report, Catch::Contains("joint 'wrist_roll' follows 'elbow'"));
  CHECK_THAT(report, Catch::Contains("joint 'finger_right_joint' follows 'finger_left_joint'"));
  // Each leader's range keeps its followers inside their own limits (wrist_roll = elbow + 0.2 with
  // the elbow in [-0.2, 2] is in [0, 2.2], inside [-2.5, 2.5]): no follower is said to stop early.
  CHECK_THAT(report, !Catch::Contains("beyond its own limits"));
}

TEST_CASE("mimic joints that cannot be followed are refused at their line, and a chain cannot drive a follower",
          "[mimic]") {
  using test::load_error;
  const std::string chains = folder() + "/mimic_arm.chains.xml";
  auto refused = [&](const std::string& urdf) {
    return load_error([&] { io::load_robot_model<Robot>(urdf, chains); });
  };
  {
    const auto error = refused(edited_urdf("unknown_leader", "<mimic joint=\"elbow\"", "<mimic joint=\"knee\""));
    CHECK(error.element() == "mimic");
    CHECK(error.line() == 51);  // the follower's <joint>
    CHECK_THAT(error.what(), Catch::Contains("'wrist_pitch' mimics 'knee', which is not a joint of the robot"));
  }
  {
    const auto error = refused(edited_urdf("mimic_cycle", "<mimic joint=\"elbow\"", "<mimic joint=\"wrist_roll\""));
    CHECK(error.element() == "mimic");
    CHECK_THAT(error.what(), Catch::Contains("in a cycle of mimic joints"));
  }
  {
    const auto error = refused(edited_urdf("mimic_zero", "multiplier=\"0.5\"", "multiplier=\"0\""));
    CHECK_THAT(error.what(), Catch::Contains("non-zero multiplier"));
  }
  {
    const auto error = refused(edited_urdf("mimic_self", "<mimic joint=\"elbow\"", "<mimic joint=\"wrist_pitch\""));
    CHECK_THAT(error.what(), Catch::Contains("'wrist_pitch' mimics itself"));
  }
  // A chain map that lists a follower: refused at its <chain>, naming the leader.
  std::ifstream in(chains);
  std::stringstream text;
  text << in.rdbuf();
  std::string map = text.str();
  const std::string from = "joints=\"shoulder_pan shoulder_lift elbow\"";
  map.replace(map.find(from), from.size(), "joints=\"shoulder_pan shoulder_lift elbow wrist_pitch\"");
  const std::string bad_map = test::tmp_dir() + "/mimic_in_chain.chains.xml";
  std::ofstream(bad_map) << map;
  const auto error = load_error([&] { io::load_robot_model<Robot>(folder() + "/mimic_arm.urdf", bad_map); });
  CHECK(error.element() == "chain");
  CHECK_THAT(error.what(), Catch::Contains("joint 'wrist_pitch' mimics 'elbow'"));
  CHECK_THAT(error.what(), Catch::Contains("leave it out"));
}

TEST_CASE("forward kinematics reads a mimic joint from its leader, whatever the vector holds, in both policies",
          "[mimic]") {
  const auto& m = arm();
  const RobotModel<Robot> reference = uncoupled();
  KinematicsData<Robot> data(m), reference_data(reference);
  simbody::SimbodyKinematics<Robot>::Data simbody_data(m);
  std::mt19937 rng(7);
  const BasePose base{0.3, -0.2, 0.4};
  for (int trial = 0; trial < 20; ++trial) {
    JointVector<Robot> q = random_inside(m, rng);
    const JointVector<Robot> expected_q = coupled(m, q);                   // the followers as their rules set them
    for (const auto& mimic : m.mimics) q(mimic.follower) = 1.234 * trial;  // the vector's own value: ignored
    forward_kinematics(reference, reference_data, expected_q, base);
    forward_kinematics(m, data, q, base);
    simbody::SimbodyKinematics<Robot>::forward(m, simbody_data, q, base);
    for (std::size_t l = 0; l < m.description.links.size(); ++l) {
      INFO("link " << m.description.links[l].name << ", trial " << trial);
      const auto& want = reference_data.link_pose[l];
      CHECK(data.link_pose[l].isApprox(want, 1e-12));
      CHECK(link_pose(m, data, static_cast<int>(l), q, base).isApprox(want, 1e-12));  // compiled, one path
      CHECK(link_pose(m, static_cast<int>(l), q, base).isApprox(want, 1e-12));        // from the description
      CHECK((simbody_data.link_pose[l].matrix() - want.matrix()).cwiseAbs().maxCoeff() < 1e-9);
    }
  }
}

TEST_CASE("Jacobians put a mimic joint's motion in its leader's column, as finite differences say", "[mimic]") {
  const auto& m = arm();
  KinematicsData<Robot> data(m);
  simbody::SimbodyKinematics<Robot>::Data simbody_data(m);
  const int palm = *m.description.find_link("palm");
  const Eigen::Vector3d point(0.05, 0.01, -0.02);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const JointVector<Robot> q = random_inside(m, rng);
    LinkJacobian<Robot> along_path(6, m.dof()), whole(6, m.dof()), by_simbody(6, m.dof());
    chain_pose_and_jacobian(m, data, palm, point, q, BasePose{}, along_path);
    forward_kinematics(m, data, q, BasePose{});
    link_jacobian(m, data, palm, point, whole);
    simbody::SimbodyKinematics<Robot>::forward(m, simbody_data, q, BasePose{});
    simbody::SimbodyKinematics<Robot>::jacobian(m, simbody_data, palm, point, by_simbody);
    const double h = 1e-6;
    for (int i = 0; i < m.dof(); ++i) {
      INFO("joint " << m.joint_names[static_cast<std::size_t>(i)] << ", trial " << trial);
      JointVector<Robot> plus = q, minus = q;
      plus(i) += h;
      minus(i) -= h;
      const auto a = link_pose(m, palm, plus, BasePose{}), b = link_pose(m, palm, minus, BasePose{});
      Eigen::Matrix<double, 6, 1> column;
      column.head<3>() = (a * point - b * point) / (2 * h);
      const Eigen::AngleAxisd turn(a.linear() * b.linear().transpose());
      column.tail<3>() = turn.axis() * turn.angle() / (2 * h);
      if (m.is_follower(i)) CHECK(column.norm() < 1e-8);  // its own value moves nothing
      CHECK((along_path.col(i) - column).norm() < 1e-6);
      CHECK((whole.col(i) - column).norm() < 1e-6);
      CHECK((by_simbody.col(i) - column).norm() < 1e-6);
    }
    // The elbow's column is not its own joint's alone: the two wrist joints it drives add to it.
    CHECK(along_path.col(m.joint_index("elbow")).tail<3>().norm() > 1.1);
  }
}

TEST_CASE("reach plans the arm with its wrist following the elbow, and the manager tells the robot the coupled wrist",
          "[mimic][task]") {
  const auto& m = arm();
  const auto allowed = collision::compute_allowed_pairs(m, 2000, 3);
  RobotState<Robot> start(m);
  io::read_posture(m, folder() + "/postures/rest.xml").apply_to(start.position);
  KinematicSimulator<Robot> sim(m, 0.002, start);
  // A target the palm reaches at a posture where the wrist is well bent by the elbow.
  JointVector<Robot> goal = start.position;
  goal(m.joint_index("shoulder_pan")) = 0.5;
  goal(m.joint_index("shoulder_lift")) = 0.4;
  goal(m.joint_index("elbow")) = 1.2;
  const int palm = *m.description.find_link("palm");
  const Eigen::Vector3d point = link_pose(m, palm, goal, BasePose{}).translation();
  WorldState world;
  ManagerOptions options;
  options.period = 0.002;
  ExecutionManager<Robot> manager(m, sim.state(), world, options);
  Parameters target;
  target.set("target", ParameterValue(point));
  const auto admitted = manager.request(
      std::make_shared<ReachTask<Robot>>(std::make_shared<planning::PlanningSkill<Robot>>(m, allowed)), target);
  REQUIRE(admitted.status == TaskStatus::running);
  RobotCommand<Robot> command = sim.hold();
  int told = 0, coupled = 0;
  for (int k = 0; k < 15000 && manager.status(admitted.id) == TaskStatus::running; ++k) {
    manager.service();
    // A task writes only its chains; the follower slots get garbage here, which the manager must mend.
    for (const auto& mimic : m.mimics) command.position(mimic.follower) = 9.0;
    manager.tick(sim.time(), command);
    for (const auto& mimic : m.mimics) {
      ++told;
      const double rule = std::clamp(mimic.multiplier * command.position(mimic.leader) + mimic.offset,
                                     m.lower(mimic.follower), m.upper(mimic.follower));
      coupled +=
          command.position(mimic.follower) == Approx(rule).margin(1e-12) &&
          command.velocity(mimic.follower) == Approx(mimic.multiplier * command.velocity(mimic.leader)).margin(1e-12);
    }
    sim.step(command);
  }
  INFO(manager.reason(admitted.id));
  REQUIRE(manager.status(admitted.id) == TaskStatus::completed);
  CHECK(told > 300);
  CHECK(coupled == told);  // every period, every follower as its rule says
  const auto& q = sim.state().position;
  CHECK((link_pose(m, palm, q, sim.state().base).translation() - point).norm() <= 0.01);
  CHECK(q(m.joint_index("wrist_roll")) > 0.3);  // the wrist did move with the elbow
}

TEST_CASE("in both simulators a mimic joint is a linkage: it moves with its leader whatever it is told",
          "[mimic][sim]") {
  const auto& m = arm();
  RobotState<Robot> start(m);
  io::read_posture(m, folder() + "/postures/rest.xml").apply_to(start.position);
  start.position(m.joint_index("wrist_pitch")) = -1.0;  // told nonsense: coupled from the start
  auto check_coupled = [&](const RobotState<Robot>& state, double tolerance) {
    for (const auto& mimic : m.mimics) {
      INFO(m.joint_names[static_cast<std::size_t>(mimic.follower)]);
      CHECK(state.position(mimic.follower) ==
            Approx(mimic.multiplier * state.position(mimic.leader) + mimic.offset).margin(tolerance));
      CHECK(state.velocity(mimic.follower) ==
            Approx(mimic.multiplier * state.velocity(mimic.leader)).margin(tolerance));
    }
  };
  KinematicSimulator<Robot> kinematic(m, 0.002, start);
  DynamicSimulator<Robot> dynamic(m, 0.002, start);
  check_coupled(kinematic.state(), 1e-12);
  check_coupled(dynamic.state(), 1e-6);
  RobotCommand<Robot> command = kinematic.hold();
  command.position(m.joint_index("elbow")) = 1.0;
  command.position(m.joint_index("finger_left_joint")) = 0.035;
  command.position(m.joint_index("wrist_pitch")) = 0.0;  // ignored: the elbow sets it
  command.position(m.joint_index("finger_right_joint")) = 0.0;
  for (int k = 0; k < 750; ++k) {  // 1.5 s
    kinematic.step(command);
    dynamic.step(command);
    if (k % 50 == 0) {
      check_coupled(kinematic.state(), 1e-12);
      check_coupled(dynamic.state(), 1e-5);
    }
  }
  for (const auto* state : {&kinematic.state(), &dynamic.state()}) {
    CHECK(state->position(m.joint_index("elbow")) == Approx(1.0).margin(0.02));
    CHECK(state->position(m.joint_index("wrist_pitch")) == Approx(0.6).margin(0.02));
    CHECK(state->position(m.joint_index("finger_right_joint")) == Approx(-0.035).margin(0.002));
  }
}

TEST_CASE("a gripper whose second finger mimics the first closes both fingers on the object, one either side",
          "[mimic][grasp]") {
  // The bolted arm's gripper (tests/data/bolted_arm): finger_mimic_joint = -finger_joint, both on
  // the palm; their inner faces at +(q + 2 mm) and -(q + 2 mm) across the palm's y axis.
  const RobotModel<Robot> m =
      io::load_robot_model<Robot>(std::string(TASKMATRIX_TEST_DATA_DIR) + "/bolted_arm/bolted_arm.chains.xml");
  const ChainId hand = m.chains.at("gripper");
  collision::GraspPlanner<Robot> grasps(m, hand);
  const double radius = 0.014;
  const WorldObject cup{
      "cup", Eigen::Isometry3d(Eigen::Translation3d(0.4, -0.2, 0.3)), Shape::cylinder(radius, 0.12), {}};
  const auto grasp = grasps.configure(cup, Eigen::Isometry3d::Identity());
  INFO(grasp.reason);
  REQUIRE(grasp.success);
  // Centred between the two fingers: each 0.5 mm from the cup, so each finger opened radius + 0.5 mm - 2 mm.
  CHECK(grasp.gripper_position == Approx(radius + 5e-4 - 0.002).margin(1e-4));
  CHECK(grasp.finger_distance == Approx(5e-4).margin(1e-4));
  CHECK(grasp.jaw_distance == Approx(5e-4).margin(1e-4));
  // The contacts: on both sides of the cup across the closing axis, none on the palm.
  const Eigen::Vector3d across = grasp.palm_pose.linear() * Eigen::Vector3d::UnitY();
  int left = 0, right = 0;
  for (const auto& contact : grasp.contacts) {
    const double side = (contact.point - cup.pose.translation()).dot(across);
    left += side > 0.5 * radius;
    right += side < -0.5 * radius;
  }
  CHECK(left > 0);
  CHECK(right > 0);
  CHECK(grasp.quality.force_closure);
  // Too wide for both fingers fully open (2 x 0.04 m): refused, saying so.
  const WorldObject jar{"jar", cup.pose, Shape::cylinder(0.045, 0.12), {}};
  CHECK_THAT(grasps.configure(jar, Eigen::Isometry3d::Identity()).reason, Catch::Contains("does not fit"));
}
