// The Unitree H1, a real robot nobody here wrote, loaded at run time from ../shared (never copied
// into the project) with the project's chain map. Run by test_shared_robots (shared_robots_main.cpp),
// which skips them, saying why, when the shared folder is absent.
#include "shared_robots.hpp"

#include <catch2/catch.hpp>

#include <taskmatrix/collision/grasp_skill.hpp>
#include <taskmatrix/condition/chain_free.hpp>
#include <taskmatrix/condition/postural.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/runtime_robot.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/simbody/dynamic_model.hpp>
#include <taskmatrix/skill/kinematics.hpp>
#include <taskmatrix/task/canned.hpp>
#include <taskmatrix/task/grasp_release.hpp>
#include <taskmatrix/task/reach.hpp>
#include <taskmatrix/task/run_task.hpp>

#include <cstdio>
#include <fstream>
#include <random>

using namespace taskmatrix;
using shared_robots::random_configuration;

namespace {
using shared_robots::h1_urdf;
std::string h1_chains() { return std::string(TASKMATRIX_TEST_DATA_DIR) + "/unitree_h1.chains.xml"; }

const RobotModel<RuntimeRobot>& h1() {
  static const RobotModel<RuntimeRobot> model = io::load_robot_model<RuntimeRobot>(h1_urdf(), h1_chains());
  return model;
}
}  // namespace

TEST_CASE("H1 loads as a run-time robot with 19 joints in file order", "[h1]") {
  const auto& m = h1();
  CHECK(m.name == "h1_description");
  CHECK(m.dof() == 19);
  CHECK(m.lower.size() == 19);
  CHECK(m.joint_names.front() == "left_hip_yaw_joint");
  CHECK(m.joint_names.back() == "right_elbow_joint");
  CHECK(m.base.root_link == "pelvis");
  CHECK(m.description.total_mass() == Approx(59.338).epsilon(1e-9));  // the sum of its <mass> elements
}

TEST_CASE("H1's missing parts are absent chains, not errors", "[h1]") {
  const auto& m = h1();
  CHECK(m.chains.absent_standard_chains() == std::vector<std::string>{"lefthand", "righthand", "head", "singlehand"});
  CHECK_THROWS_WITH(m.chains.parse("singlehand"), Catch::Contains("'singlehand' is absent on this robot"));
  CHECK_THROWS_WITH(m.chains.parse("head"), Catch::Contains("'head' is absent on this robot"));
  // What its structure allows still resolves.
  const auto r = m.chains.resolve("singlearm base", ChainSet::of(m.chains.at("rightarm")));
  REQUIRE(r);
  CHECK(r.granted == (ChainSet::of(m.chains.at("leftarm")) | ChainSet::of(m.chains.at("base"))));
}

TEST_CASE("H1 forward kinematics agrees with its Simbody model to 1e-9", "[h1][simbody]") {
  const auto& m = h1();
  simbody::DynamicModel<RuntimeRobot> dynamics(m);
  CHECK(dynamics.total_mass() == Approx(m.description.total_mass()).epsilon(1e-12));
  KinematicsData<RuntimeRobot> data(m);
  std::mt19937 rng(19);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto q = random_configuration(m, rng);
    const BasePose base{0.3 * trial / 200.0, -0.2, 0.01 * trial};
    forward_kinematics(m, data, q, base);
    dynamics.set_positions(q, base);
    for (int l = 0; l < static_cast<int>(m.description.links.size()); ++l) {
      const Eigen::Isometry3d s = dynamics.link_pose(l);
      const auto& e = data.link_pose[static_cast<std::size_t>(l)];
      worst = std::max(
          {worst, (s.translation() - e.translation()).norm(), (s.linear() - e.linear()).cwiseAbs().maxCoeff()});
    }
  }
  INFO("worst disagreement " << worst);
  CHECK(worst < 1e-9);
}

TEST_CASE("H1's mirror map, written by the project, reflects its arms and legs", "[h1][mirror]") {
  const auto& m = h1();
  KinematicsData<RuntimeRobot> data(m);
  std::mt19937 rng(5);
  int mirrored = 0;
  for (const char* side : {"rightarm", "rightleg"}) {
    const ChainId right = m.chains.at(side);
    const ChainId left = *m.mirror.mirror_chain(m.chains, right);
    const int right_tip = *m.description.find_link(m.chains[right].tip_link);
    const int left_tip = *m.description.find_link(m.chains[left].tip_link);
    for (int trial = 0; trial < 50; ++trial) {
      auto q = random_configuration(m, rng);
      q(m.joint_index("torso_joint")) = 0;  // the mirror plane turns with the torso
      // Only mirror what stays within the left joint's limits.
      bool inside = true;
      for (int joint : m.chains[right].joints) {
        const double image = m.mirror.sign(joint) * q(joint);
        const int partner = m.mirror.partner(joint);
        inside = inside && image >= m.lower(partner) && image <= m.upper(partner);
      }
      if (!inside) continue;
      m.mirror.apply(m.chains[right].joints, q, q);
      ++mirrored;
      forward_kinematics(m, data, q, BasePose{});
      const Eigen::Vector3d r = data.link_pose[static_cast<std::size_t>(right_tip)].translation();
      const Eigen::Vector3d l = data.link_pose[static_cast<std::size_t>(left_tip)].translation();
      CHECK(l.x() == Approx(r.x()).margin(1e-9));
      CHECK(l.y() == Approx(-r.y()).margin(1e-9));
      CHECK(l.z() == Approx(r.z()).margin(1e-9));
    }
  }
  CHECK(mirrored >= 20);
}

TEST_CASE("on H1, reach and wave run, and grasp is refused before it starts: no hand", "[h1][task]") {
  const auto& m = h1();
  // H1 has no exclusions file in the project: sample a set for it here.
  const auto allowed = collision::compute_allowed_pairs(m, 3000, 1);
  const std::string data = std::string(TASKMATRIX_TEST_DATA_DIR) + "/unitree_h1";
  WorldState world;

  // Wave, from its wave-ready posture.
  const auto ready = io::read_posture(m, data + "/postures/wave-posture.xml");
  CannedTask<RuntimeRobot> wave(
      "wave",
      std::make_shared<const TrajectorySet<RuntimeRobot>>(io::read_trajectory_set(m, data + "/motions/wave.xml")), true,
      "rightarm");
  wave.require(postural_condition<RuntimeRobot>("ready-to-wave", ready));
  RobotState<RuntimeRobot> start(m);
  ready.apply_to(start.position);
  KinematicSimulator<RuntimeRobot> sim(m, 0.002, start);
  Parameters timing;
  timing.set("duration", 2.0);
  timing.set("period", 1.0);
  const auto waved = run_task(wave, sim, world, timing, 30.0);
  INFO(waved.reason);
  CHECK(waved.completed());

  // Reach a point the left arm can reach (the right one is still up).
  ReachTask<RuntimeRobot> reach(std::make_shared<planning::PlanningSkill<RuntimeRobot>>(m, allowed));
  JointVector<RuntimeRobot> q = sim.state().position;
  const auto& left = m.chains[m.chains.at("leftarm")].joints;
  q(left[0]) = -0.7;
  q(left[3]) = 0.8;
  const int tip = *m.description.find_link(m.chains[m.chains.at("leftarm")].tip_link);
  const Eigen::Vector3d point = link_pose(m, tip, q, BasePose{}).translation();
  Parameters target;
  target.set("target", ParameterValue(point));
  const auto reached = run_task(reach, sim, world, target, 30.0, ChainSet::of(m.chains.at("rightarm")));
  INFO(reached.reason);
  CHECK(reached.completed());
  CHECK((link_pose(m, tip, sim.state().position, sim.state().base).translation() - point).norm() <= 0.01);

  // Grasp needs a hand: refused before anything moves.
  GraspTask<RuntimeRobot> grasp(std::make_shared<collision::GraspSkill<RuntimeRobot>>(m, allowed));
  world.objects.push_back({"cup", Eigen::Isometry3d::Identity(), Shape::cylinder(0.02, 0.1), {}});
  Parameters cup;
  cup.set("object", std::string("cup"));
  const auto refused = run_task(grasp, sim, world, cup, 5.0);
  CHECK_FALSE(refused.admitted);
  CHECK_THAT(refused.reason, Catch::Contains("'singlehand' is absent on this robot"));
}
