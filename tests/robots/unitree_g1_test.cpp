// The Unitree G1 with Dex3 hands, a real robot nobody here wrote, loaded at run time from ../shared
// as published (never copied into the project, never edited) with the project's chain map. Run by
// test_shared_robots (shared_robots_main.cpp), which skips them, saying why, when the shared folder
// is absent.
#include "../temp_dir.hpp"
#include "shared_robots.hpp"

#include <catch2/catch.hpp>

#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/grasp_skill.hpp>
#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/io/builtin_procedures.hpp>
#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/planning/standard_skills.hpp>
#include <taskmatrix/runtime_robot.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/simbody/dynamic_model.hpp>
#include <taskmatrix/simbody/kinematics.hpp>
#include <taskmatrix/skill/kinematics.hpp>
#include <taskmatrix/task/grasp_release.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <sstream>

using namespace taskmatrix;
using shared_robots::random_configuration;

namespace {
using shared_robots::g1_folder;
using shared_robots::g1_urdf;
std::string g1_chains() { return std::string(TASKMATRIX_TEST_DATA_DIR) + "/unitree_g1.chains.xml"; }
std::string g1_data() { return std::string(TASKMATRIX_TEST_DATA_DIR) + "/unitree_g1"; }
std::string g1_exclusions() { return std::string(TASKMATRIX_TEST_DATA_DIR) + "/unitree_g1.exclusions.xml"; }

const RobotModel<RuntimeRobot>& g1() {
  static const RobotModel<RuntimeRobot> model = io::load_robot_model<RuntimeRobot>(g1_urdf(), g1_chains());
  return model;
}

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("G1 loads from its file as published: 43 joints, the root link the base", "[g1]") {
  const auto& m = g1();
  CHECK(m.name == "g1_29dof_with_hand_rev_1_0");
  CHECK(m.dof() == 43);
  CHECK(m.description.joints.size() == 43 + 9);  // and 9 fixed joints
  CHECK(m.joint_names.front() == "left_hip_pitch_joint");
  CHECK(m.joint_names.back() == "right_hand_index_1_joint");
  CHECK(m.description.links.front().name == "pelvis");
  CHECK(m.base.root_link == "pelvis");
  // As published, the file's floating_base_joint is inside a comment ("uncomment when convert to
  // mujoco"): the root link is the base and nothing was assumed.
  CHECK(m.description.base_joint.empty());
  CHECK(m.description.warnings.empty());
  int meshes = 0;
  for (const auto& link : m.description.links)
    for (const auto& geometry : link.collision) meshes += geometry.shape.kind == Shape::Kind::mesh;
  CHECK(meshes == 38);
}

TEST_CASE("G1 with its floating root joint uncommented: the joint is the base, the pelvis its root", "[g1][floating]") {
  // What the file's comment asks for when converting to MuJoCo, written to the build folder (the
  // shared file is never edited); its meshes are found through the caller's folder list.
  std::string text = text_of(g1_urdf());
  const std::string open = "<!-- <link name=\"world\"></link>", close = "</joint> -->";
  const auto from = text.find(open);
  REQUIRE(from != std::string::npos);
  text.replace(text.find(close, from), close.size(), "</joint>");
  text.replace(from, open.size(), "<link name=\"world\"></link>");
  const std::string path = taskmatrix::test::tmp_dir() + "/g1_floating.urdf";
  std::ofstream(path) << text;
  io::UrdfOptions options;
  options.mesh_folders = {g1_folder()};
  const auto m = io::load_robot_model<RuntimeRobot>(path, g1_chains(), options);
  CHECK(m.dof() == 43);
  CHECK(m.description.base_joint == "floating_base_joint");
  CHECK(m.description.links.front().name == "pelvis");
  CHECK(m.description.links.size() == g1().description.links.size());
  REQUIRE(m.description.warnings.size() == 1);
  CHECK_THAT(m.description.warnings.front(), Catch::Contains("floating root joint 'floating_base_joint' is the robot's "
                                                             "base: link 'world' is left out"));
  // Without the folder, its meshes are not found: refused, naming the link, the file and where.
  io::UrdfOptions nowhere;
  nowhere.use_ros_package_path = false;
  try {
    io::read_urdf(path, FileLimits{}, nowhere);
    FAIL("a G1 without its meshes loaded");
  } catch (const LoadError& error) {
    CHECK(error.element() == "mesh");
    CHECK_THAT(error.what(), Catch::Contains("link 'pelvis_contour_link': collision mesh "
                                             "'meshes/pelvis_contour_link.STL' was not found; searched ") &&
                                 Catch::Contains(taskmatrix::test::tmp_dir() + "/meshes/pelvis_contour_link.STL"));
  }
  std::remove(path.c_str());
}

TEST_CASE("every mesh the G1's URDF names resolves to an existing file", "[g1][meshes]") {
  const std::string text = text_of(g1_urdf());
  const std::regex mesh("<mesh\\s+filename=\"([^\"]+)\"");
  std::set<std::string> files;
  int named = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), mesh); it != std::sregex_iterator(); ++it) {
    ++named;
    const io::MeshResolution found = io::resolve_mesh((*it)[1].str(), g1_urdf());
    INFO((*it)[1].str());
    REQUIRE_FALSE(found.path.empty());
    CHECK(std::filesystem::is_regular_file(found.path));
    files.insert(found.path);
  }
  CHECK(named == 87);         // visual and collision, commented-out ones included
  CHECK(files.size() == 49);  // the 49 STL files SOURCE.md lists
  // The loaded description keeps each collision mesh's absolute path beside the name as written.
  for (const auto& link : g1().description.links)
    for (const auto& geometry : link.collision)
      if (geometry.shape.kind == Shape::Kind::mesh) {
        CHECK(geometry.shape.mesh_path ==
              std::filesystem::path(g1_folder() + "/" + geometry.shape.mesh_file).lexically_normal().string());
        CHECK(files.count(geometry.shape.mesh_path) == 1);
      }
}

TEST_CASE("G1 forward kinematics agrees with Simbody's to 1e-9", "[g1][simbody]") {
  const auto& m = g1();
  simbody::DynamicModel<RuntimeRobot> dynamics(m);
  CHECK(dynamics.total_mass() == Approx(m.description.total_mass()).epsilon(1e-12));
  using EigenFk = EigenKinematics<RuntimeRobot>;
  using SimbodyFk = simbody::SimbodyKinematics<RuntimeRobot>;
  EigenFk::Data eigen(m);
  SimbodyFk::Data simbody(m);
  std::mt19937 rng(43);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto q = random_configuration(m, rng);
    const BasePose base{0.3 * trial / 200.0, -0.2, 0.01 * trial};
    EigenFk::forward(m, eigen, q, base);
    SimbodyFk::forward(m, simbody, q, base);
    for (int l = 0; l < static_cast<int>(m.description.links.size()); ++l) {
      const auto& s = SimbodyFk::frame(simbody, l);
      const auto& e = EigenFk::frame(eigen, l);
      worst = std::max(
          {worst, (s.translation() - e.translation()).norm(), (s.linear() - e.linear()).cwiseAbs().maxCoeff()});
    }
  }
  std::printf("G1 FK, Eigen against Simbody over 200 random configurations and %zu links: worst %.3g\n",
              m.description.links.size(), worst);
  CHECK(worst < 1e-9);
}

TEST_CASE("G1's mirror map, written by the project, reflects its arms, legs and hands", "[g1][mirror]") {
  const auto& m = g1();
  KinematicsData<RuntimeRobot> data(m);
  std::mt19937 rng(5);
  int mirrored = 0;
  for (const char* side : {"rightarm", "rightleg", "righthand"}) {
    const ChainId right = m.chains.at(side);
    const ChainId left = *m.mirror.mirror_chain(m.chains, right);
    const int right_tip = *m.description.find_link(m.chains[right].tip_link);
    const int left_tip = *m.description.find_link(m.chains[left].tip_link);
    for (int trial = 0; trial < 50; ++trial) {
      auto q = random_configuration(m, rng);
      for (const char* waist : {"waist_yaw_joint", "waist_roll_joint", "waist_pitch_joint"})
        q(m.joint_index(waist)) = 0;  // the mirror plane turns with the waist
      // The hand's tip is its palm: mirror the arm it hangs on too.
      std::vector<int> joints = m.chains[right].joints;
      if (std::string(side) == "righthand")
        for (int joint : m.chains[m.chains.at("rightarm")].joints) joints.push_back(joint);
      bool inside = true;  // only mirror what stays within the left joints' limits
      for (int joint : joints) {
        const double image = m.mirror.sign(joint) * q(joint);
        const int partner = m.mirror.partner(joint);
        inside = inside && image >= m.lower(partner) && image <= m.upper(partner);
      }
      if (!inside) continue;
      m.mirror.apply(joints, q, q);
      ++mirrored;
      forward_kinematics(m, data, q, BasePose{});
      const Eigen::Vector3d r = data.link_pose[static_cast<std::size_t>(right_tip)].translation();
      const Eigen::Vector3d l = data.link_pose[static_cast<std::size_t>(left_tip)].translation();
      // The published file is symmetric to 1e-5 m: the left shoulder sits 0.10022 m out, the right 0.10021.
      CHECK(l.x() == Approx(r.x()).margin(1e-9));
      CHECK(l.y() == Approx(-r.y()).margin(1.1e-5));
      CHECK(l.z() == Approx(r.z()).margin(1e-9));
    }
  }
  CHECK(mirrored >= 30);
}

TEST_CASE(
    "robots/demos.matrix.xml on the G1: planning with its meshes, grasping with its Dex3 hands, and the wave runs",
    "[g1][matrix]") {
  using R = RuntimeRobot;
  const auto& m = g1();
  io::MatrixContext<R> c(m, g1_data() + "/postures", g1_data() + "/motions");
  c.missing_parts = io::MissingParts::keep;
  planning::use_standard_skills(c, collision::read_collision_exclusions(m, g1_exclusions()));
  io::add_builtin_procedures(c);
  INFO(c.planner_unavailable);
  REQUIRE(c.planner);  // its 38 STL meshes are convex hulls in FCL
  INFO(c.grasping_unavailable);
  REQUIRE(c.grasping);  // the Dex3 hands, from the chain map's <hand> elements

  TaskMatrix<R> matrix(m);
  io::load_matrix(matrix, std::string(TASKMATRIX_PROJECT_ROBOTS_DIR) + "/demos.matrix.xml", c);
  const auto s = matrix.snapshot();
  std::vector<std::string> not_applicable;
  for (const auto* e : s->inapplicable()) {
    not_applicable.push_back(e->task->name());
    std::printf("  not applicable on the G1: %s: %s\n", e->task->name().c_str(), e->why_not.c_str());
  }
  CHECK(not_applicable.empty());
  for (const char* task : {"reach", "arm-to-rest", "get-ready-to-wave", "facing-and-waving", "wave", "grasp", "release",
                           "facing", "pick-and-place"})
    CHECK(s->task(task)->why_not.empty());

  // The rest posture is free of self-collision, meshes and all.
  RobotState<R> rest(m);
  rest.position = m.constant(0);
  io::read_posture(m, g1_data() + "/postures/rest.xml").apply_to(rest.position);
  std::string why;
  CHECK(c.planner->valid(rest.position, BasePose{}, WorldState{}, &why));
  INFO(why);

  // The wave, canned, from the matrix, from the wave-ready posture, through the ExecutionManager
  // in the kinematic simulator.
  RobotState<R> start(m);
  start.position = m.constant(0);
  io::read_posture(m, g1_data() + "/postures/rest.xml").apply_to(start.position);
  io::read_posture(m, g1_data() + "/postures/wave-posture.xml").apply_to(start.position);
  KinematicSimulator<R> sim(m, 0.005, start);
  WorldState world;
  ExecutionManager<R> manager(m, sim, world, ManagerOptions{64, 4096});
  const auto& wave = s->choose("wave", sim.state(), world);
  Parameters p;
  p.set("duration", 2.0);
  p.set("period", 1.0);
  const Admission admission = manager.request(wave.task, p);
  INFO(admission.reason);
  REQUIRE(admission);
  auto command = sim.hold();
  while (sim.time() < 10 && !ended(manager.status(admission.id))) {
    manager.service();
    manager.tick(sim.time(), command);
    sim.step(command);
  }
  manager.service();
  CHECK(manager.status(admission.id) == TaskStatus::completed);
  std::printf("  the wave on the G1: %s after %.2f s\n", status_name(manager.status(admission.id)), sim.time());
}

namespace {
// The G1 at rest, the right palm's pose there, and a cup of radius `radius` placed where the
// Dex3 hand's grasp puts it relative to that palm (so that the hand is already at it).
struct CupAtHand {
  RobotState<RuntimeRobot> robot;
  ChainId hand = 0;
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  WorldObject cup;
  collision::GraspConfiguration grasp;
};

CupAtHand object_at_hand(const collision::HandGraspPlanner<RuntimeRobot>& planner, const Shape& shape,
                         const RobotModel<RuntimeRobot>& m = g1()) {
  CupAtHand out{RobotState<RuntimeRobot>(m), *m.chains.find("righthand"), Eigen::Isometry3d::Identity(), {}, {}};
  out.robot.position = m.constant(0);
  io::read_posture(m, g1_data() + "/postures/rest.xml").apply_to(out.robot.position);
  robot_kinematics_data<RuntimeRobot> data(m);
  robot_kinematics<RuntimeRobot>::forward(m, data, out.robot.position, out.robot.base);
  out.palm = robot_kinematics<RuntimeRobot>::frame(data, planner.palm_link()).template cast<double>();
  out.cup.name = "cup";
  out.cup.shape = shape;
  out.cup.pose.translation() = out.palm.translation() + Eigen::Vector3d(0.15, 0, 0);  // upright, ahead
  const auto first = planner.configure(out.cup, out.palm);
  // The same grasp, the cup moved so that its palm pose is the palm's pose now.
  out.cup.pose = out.palm * first.palm_pose.inverse() * out.cup.pose;
  out.grasp = planner.configure(out.cup, out.palm);
  return out;
}
CupAtHand cup_at_hand(const collision::HandGraspPlanner<RuntimeRobot>& planner, double radius) {
  return object_at_hand(planner, Shape::cylinder(radius, 0.10));
}
}  // namespace

TEST_CASE("the G1's Dex3 hand grasps a cup: each finger closes until it touches, none inside it, force-closure",
          "[g1][grasp]") {
  const auto& m = g1();
  const ChainId right = *m.chains.find("righthand");
  REQUIRE(m.hand_of(right));
  CHECK(m.description.links[static_cast<std::size_t>(m.hand_of(right)->palm_link)].name == "right_hand_palm_link");
  const collision::HandGraspPlanner<RuntimeRobot> planner(m, right);
  CHECK(planner.fingers() == 3);  // thumb, middle, index

  const CupAtHand at = cup_at_hand(planner, 0.03);
  const auto& grasp = at.grasp;
  INFO(grasp.reason);
  REQUIRE(grasp.success);
  // The palm pose is the palm's pose now (the cup was put there), to a micrometre.
  CHECK((grasp.palm_pose.translation() - at.palm.translation()).norm() < 1e-6);
  // Every joint within its limits, on its way from open to closed.
  const HandSpec& spec = *m.hand_of(right);
  const auto& joints = m.chains[right].joints;
  REQUIRE(grasp.hand_positions.size() == joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const double q = grasp.hand_positions[i];
    CHECK(q >= std::min(spec.open[i], spec.closed[i]) - 1e-12);
    CHECK(q <= std::max(spec.open[i], spec.closed[i]) + 1e-12);
  }
  // The contacts lie on the cup's surface and hold it.
  CHECK(grasp.contacts.size() >= 3);
  for (const auto& contact : grasp.contacts) {
    const Eigen::Vector3d local = at.cup.pose.inverse() * contact.point;
    const double side = std::hypot(local.x(), local.y());
    CHECK((std::abs(side - 0.03) < 1e-6 || std::abs(std::abs(local.z()) - 0.05) < 1e-6));
    CHECK(std::abs(local.z()) <= 0.05 + 1e-6);
  }
  CHECK(grasp.quality.force_closure);
  std::printf("  Dex3 grasp of a 6 cm cup: %zu contacts, epsilon %.4f, closure %.2f\n", grasp.contacts.size(),
              grasp.quality.epsilon, grasp.gripper_position);

  // Checked again through the whole robot's collision model (FCL, its meshes as convex hulls):
  // the hand closed to those positions touches the cup with every finger and penetrates it nowhere.
  JointVector<RuntimeRobot> q = at.robot.position;
  for (std::size_t i = 0; i < joints.size(); ++i) q(joints[i]) = grasp.hand_positions[i];
  collision::CollisionModel<RuntimeRobot> model(m, collision::read_collision_exclusions(m, g1_exclusions()));
  WorldState world;
  world.objects.push_back(at.cup);
  model.set_world(world);
  model.update(q, at.robot.base);
  std::vector<collision::WorldContact> contacts;
  model.world_collision(&contacts);
  for (const auto& contact : contacts)
    FAIL_CHECK("inside the cup: " << m.description.links[static_cast<std::size_t>(contact.link)].name);
  CHECK(contacts.empty());
  for (const char* finger : {"thumb", "middle", "index"}) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& link : m.description.links)
      if (link.name.find(std::string("right_hand_") + finger) == 0 && !link.collision.empty())
        nearest = std::min(nearest, model.distance(*m.description.find_link(link.name), "cup"));
    INFO(finger);
    CHECK(nearest >= 0);
    CHECK(nearest <= 1.5e-3);
  }

  // A cup too wide for the hand is refused, saying so.
  WorldObject wide = at.cup;
  wide.shape = Shape::cylinder(0.09, 0.10);
  const auto refused = planner.configure(wide, at.palm);
  INFO(refused.reason);
  CHECK_FALSE(refused.success);
  CHECK_THAT(refused.reason, Catch::Contains("cannot hold object 'cup'") && Catch::Contains("force-closure"));
}

TEST_CASE("the Dex3 hand grasps cylinders, boxes and spheres: no finger passes through another or the palm",
          "[g1][grasp]") {
  const auto& m = g1();
  const ChainId right = *m.chains.find("righthand");
  const auto exclusions = collision::read_collision_exclusions(m, g1_exclusions());
  const collision::HandGraspPlanner<RuntimeRobot> planner(m, right, exclusions);
  collision::CollisionModel<RuntimeRobot> model(m, exclusions);
  const auto& joints = m.chains[right].joints;
  auto in_hand = [&](int link) {
    return m.description.links[static_cast<std::size_t>(link)].name.find("right_hand") == 0;
  };
  struct Case {
    const char* what;
    Shape shape;
    bool holds;  // false: the planner finds no force-closure grasp of it yet (said in the note)
  };
  const Case cases[] = {
      {"a 2 cm rod", Shape::cylinder(0.01, 0.12), false},  {"a 3 cm rod", Shape::cylinder(0.015, 0.12), true},
      {"a 4 cm cup", Shape::cylinder(0.02, 0.10), true},   {"a 6 cm cup", Shape::cylinder(0.03, 0.10), true},
      {"an 8 cm cup", Shape::cylinder(0.04, 0.10), true},  {"a 4 cm cube", Shape::box(0.04, 0.04, 0.04), false},
      {"a 6 cm cube", Shape::box(0.06, 0.06, 0.06), true}, {"a 3x6x10 cm box", Shape::box(0.03, 0.06, 0.10), true},
      {"a 4 cm ball", Shape::sphere(0.02), true},          {"a 6 cm ball", Shape::sphere(0.03), true},
      {"an 8 cm ball", Shape::sphere(0.04), true},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    const CupAtHand at = object_at_hand(planner, c.shape, m);
    INFO(at.grasp.reason);
    if (c.holds) CHECK(at.grasp.success);
    if (!at.grasp.success) {
      std::printf("  Dex3, %s: no grasp (%s)\n", c.what, at.grasp.reason.c_str());
      CHECK_THAT(at.grasp.reason, Catch::Contains("cannot hold object"));
      continue;
    }
    CHECK(at.grasp.quality.force_closure);
    CHECK(at.grasp.contacts.size() >= 3);
    // The hand closed to the grasp: inside neither the object nor itself (the robot's own check).
    JointVector<RuntimeRobot> q = at.robot.position;
    for (std::size_t i = 0; i < joints.size(); ++i) q(joints[i]) = at.grasp.hand_positions[i];
    WorldState world;
    world.objects.push_back(at.cup);
    model.set_world(world);
    model.update(q, at.robot.base);
    std::vector<std::pair<int, int>> colliding;
    model.self_collision(&colliding);
    for (const auto& [a, b] : colliding)
      if (in_hand(a) || in_hand(b))
        FAIL_CHECK("the hand passes through itself: " << m.description.links[static_cast<std::size_t>(a)].name
                                                      << " and "
                                                      << m.description.links[static_cast<std::size_t>(b)].name);
    std::vector<collision::WorldContact> contacts;
    model.world_collision(&contacts);
    CHECK(contacts.empty());
    std::printf("  Dex3, %s: %zu contacts, epsilon %.4f\n", c.what, at.grasp.contacts.size(), at.grasp.quality.epsilon);
  }
}

TEST_CASE("a <hand> whose fingers close into each other: each stops where it meets another part of the hand",
          "[g1][grasp]") {
  RobotModel<RuntimeRobot> m = g1();
  const ChainId right = *m.chains.find("righthand");
  // Closed: every joint at its limit the way the published posture closes it, and the thumb turned
  // across the palm: closing, the thumb sweeps through the fingers.
  HandSpec& spec = m.hands[0].chain == right ? m.hands[0] : m.hands[1];
  REQUIRE(spec.chain == right);
  const auto& joints = m.chains[right].joints;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const auto& joint =
        m.description.joints[static_cast<std::size_t>(m.joint_of_index[static_cast<std::size_t>(joints[i])])];
    if (spec.closed[i] != spec.open[i]) spec.closed[i] = spec.closed[i] > spec.open[i] ? joint.upper : joint.lower;
    if (i == 0) spec.closed[i] = 0.5;  // the thumb turns across the palm as it closes
  }
  collision::CollisionModel<RuntimeRobot> model(m, collision::read_collision_exclusions(m, g1_exclusions()));
  auto hand_self_collisions = [&](const JointVector<RuntimeRobot>& q, const BasePose& base) {
    model.update(q, base);
    std::vector<std::pair<int, int>> colliding;
    model.self_collision(&colliding);
    int n = 0;
    for (const auto& [a, b] : colliding)
      if (m.description.links[static_cast<std::size_t>(b)].name.find("right_hand") == 0) {
        ++n;
        UNSCOPED_INFO(m.description.links[static_cast<std::size_t>(a)].name
                      << " and " << m.description.links[static_cast<std::size_t>(b)].name);
      }
    return n;
  };
  {
    JointVector<RuntimeRobot> closed = m.constant(0);
    for (std::size_t i = 0; i < joints.size(); ++i) closed(joints[i]) = spec.closed[i];
    REQUIRE(hand_self_collisions(closed, BasePose{}) > 0);  // the premise: closed fully, the hand meets itself
  }
  const collision::HandGraspPlanner<RuntimeRobot> planner(m, right,
                                                          collision::read_collision_exclusions(m, g1_exclusions()));
  int held = 0;
  for (const Shape& shape : {Shape::cylinder(0.01, 0.12), Shape::cylinder(0.02, 0.10), Shape::sphere(0.02),
                             Shape::box(0.03, 0.06, 0.10), Shape::box(0.01, 0.08, 0.10), Shape::box(0.015, 0.05, 0.05),
                             Shape::sphere(0.01), Shape::sphere(0.015), Shape::box(0.02, 0.02, 0.1),
                             Shape::cylinder(0.005, 0.1), Shape::box(0.1, 0.01, 0.1), Shape::box(0.1, 0.1, 0.01)}) {
    const CupAtHand at = object_at_hand(planner, shape, m);
    INFO(at.grasp.reason);
    if (!at.grasp.success) continue;
    ++held;
    JointVector<RuntimeRobot> q = at.robot.position;
    for (std::size_t i = 0; i < joints.size(); ++i) q(joints[i]) = at.grasp.hand_positions[i];
    CHECK(hand_self_collisions(q, at.robot.base) == 0);
  }
  CHECK(held >= 3);
}

TEST_CASE("the grasp task on the G1: the Dex3 hand closes on the cup through the ExecutionManager and holds it",
          "[g1][grasp]") {
  using R = RuntimeRobot;
  const auto& m = g1();
  auto skill = std::make_shared<collision::GraspSkill<R>>(m, collision::read_collision_exclusions(m, g1_exclusions()));
  const collision::HandGraspPlanner<R> planner(m, *m.chains.find("righthand"));
  const CupAtHand at = cup_at_hand(planner, 0.03);
  REQUIRE(at.grasp.success);
  KinematicSimulator<R> sim(m, 0.005, at.robot);
  WorldState world;
  world.objects.push_back(at.cup);
  ExecutionManager<R> manager(m, sim, world, ManagerOptions{64, 4096});
  auto grasp = std::make_shared<GraspTask<R>>(skill);
  Parameters p;
  p.set("object", std::string("cup"));
  const Admission admission = manager.request(grasp, p);
  INFO(admission.reason);
  REQUIRE(admission);
  auto command = sim.hold();
  double worst = std::numeric_limits<double>::infinity();
  while (sim.time() < 5 && !ended(manager.status(admission.id))) {
    manager.service();
    manager.tick(sim.time(), command);
    sim.step(command);
    worst = std::min(worst, skill->clearance(at.hand, sim.state().position, sim.state().base, world.objects.front()));
  }
  manager.service();
  INFO(manager.reason(admission.id));
  REQUIRE(manager.status(admission.id) == TaskStatus::completed);
  REQUIRE(world.objects.front().held_by);
  CHECK(*world.objects.front().held_by == at.hand);
  CHECK(worst >= 0);  // never inside the cup, every period
  for (std::size_t i = 0; i < m.chains[at.hand].joints.size(); ++i)
    CHECK(sim.state().position(m.chains[at.hand].joints[i]) == Approx(at.grasp.hand_positions[i]).margin(1e-6));
  std::printf("  the Dex3 grasp through the manager: completed after %.2f s, nearest gap %.2e m\n", sim.time(), worst);
}
