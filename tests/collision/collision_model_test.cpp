// The FCL collision model on every project robot: postures are free, a folded arm is caught and
// named, world objects collide and measure distance like the analytic formulas, and the checked-in
// exclusion files are what the sampler computes.
// This file replaces the global operator new with malloc to count allocations; GCC then flags
// every inlined delete as mismatched, which it is not.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

#include "../temp_dir.hpp"
#include "../test_robots.hpp"

#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/runtime_robot.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>
#include <vector>

// Counts heap allocations while `counting` is set, to prove the tick-time calls allocate nothing.
namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
// Every form that pairs with these deletes must come from malloc too (Catch2 uses nothrow new).
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

using namespace taskmatrix;

namespace {

/// The rest posture with `file` laid over it: a full configuration.
template <class R>
JointVector<R> posture_configuration(const std::string& file) {
  JointVector<R> q = test::model<R>().constant(0);
  for (const std::string& name : {std::string("rest.xml"), file}) {
    const auto posture = test::posture<R>(name);
    posture.apply_to(q);
  }
  return q;
}

/// The robot's collision model with its checked-in exclusions.
template <class R>
collision::CollisionModel<R> collision_model() {
  const auto& model = test::model<R>();
  return collision::CollisionModel<R>(
      model, collision::read_collision_exclusions(model, taskmatrix::installed_robot(model.name)));
}

/// Distance from point `p` (world) to primitive `shape` placed at `pose`, from the textbook formulas.
double analytic_distance(const Shape& shape, const Eigen::Isometry3d& pose, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = pose.inverse() * p;
  switch (shape.kind) {
    case Shape::Kind::box:
      return (local.cwiseAbs() - shape.size / 2).cwiseMax(0.0).norm();
    case Shape::Kind::sphere:
      return std::max(0.0, local.norm() - shape.radius);
    case Shape::Kind::cylinder: {
      const double radial = std::max(0.0, std::hypot(local.x(), local.y()) - shape.radius);
      const double axial = std::max(0.0, std::abs(local.z()) - shape.length / 2);
      return std::hypot(radial, axial);
    }
    case Shape::Kind::mesh:
      break;
  }
  return -1;
}

/// True when link `link` lies below joint-vector joint `joint` in the tree (is moved by it).
template <class R>
bool moved_by(const RobotModel<R>& model, int link, int joint) {
  const auto& d = model.description;
  const int j = model.joint_of_index[static_cast<std::size_t>(joint)];
  for (int l = link; l > 0;
       l = d.joints[static_cast<std::size_t>(d.links[static_cast<std::size_t>(l)].parent_joint)].parent_link)
    if (d.links[static_cast<std::size_t>(l)].parent_joint == j) return true;
  return false;
}

/// The right arm's shoulder pitched forward, turned in and the elbow folded: forearm and hand
/// end up inside the torso (joint order pitch, roll, yaw, elbow on both robots).
template <class R>
JointVector<R> folded_right_arm(const RobotModel<R>& model) {
  JointVector<R> q = posture_configuration<R>("rest.xml");
  const auto& arm = model.chains[model.chains.at("rightarm")].joints;
  q(arm[0]) = -1.57;
  q(arm[1]) = 0;
  q(arm[2]) = 1.57;
  q(arm[3]) = -2.5;
  return q;
}

}  // namespace

TEMPLATE_TEST_CASE("every posture is free of self-collision and of the empty world", "[collision]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& model = test::model<TestType>();
  auto collision = collision_model<TestType>();
  collision.set_world(WorldState{});
  int postures = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(io::robots_directory() + "/" + model.name + "/postures")) {
    const std::string file = entry.path().filename().string();
    collision.update(posture_configuration<TestType>(file));
    std::vector<std::pair<int, int>> pairs;
    const bool hit = collision.self_collision(&pairs);
    INFO(model.name << " " << file << ": " << collision.describe(pairs));
    CHECK_FALSE(hit);
    CHECK(pairs.empty());
    CHECK_FALSE(collision.self_collision());
    CHECK_FALSE(collision.world_collision());
    ++postures;
  }
  CHECK(postures >= 6);
}

TEMPLATE_TEST_CASE("a forearm folded into the torso is reported with the link pair", "[collision]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& model = test::model<TestType>();
  auto collision = collision_model<TestType>();
  collision.update(folded_right_arm(model));
  std::vector<std::pair<int, int>> pairs;
  REQUIRE(collision.self_collision(&pairs));
  CHECK(collision.self_collision());
  const auto& arm = model.chains[model.chains.at("rightarm")].joints;
  const int elbow = arm[3];
  // The torso: the link the arm's first joint hangs from.
  const int torso =
      model.description.joints[static_cast<std::size_t>(model.joint_of_index[static_cast<std::size_t>(arm[0])])]
          .parent_link;
  const bool named = std::any_of(pairs.begin(), pairs.end(), [&](const std::pair<int, int>& p) {
    return (p.first == torso && moved_by(model, p.second, elbow)) ||
           (p.second == torso && moved_by(model, p.first, elbow));
  });
  INFO(collision.describe(pairs));
  CHECK(named);
  CHECK(collision.collisions().find(collision.link_name(torso)) != std::string::npos);
  // Those pairs can really collide, so the exclusion file must not skip them.
  for (const auto& [a, b] : pairs) CHECK_FALSE(collision.allowed().allowed(a, b));
}

TEMPLATE_TEST_CASE("world objects around and away from the hand", "[collision]", TASKMATRIX_TEST_ROBOTS) {
  const auto& model = test::model<TestType>();
  auto collision = collision_model<TestType>();
  const JointVector<TestType> q = posture_configuration<TestType>("rest.xml");
  collision.update(q);
  const ChainId rightarm = model.chains.at("rightarm");
  const int hand = *model.description.find_link(model.chains[rightarm].tip_link);
  const auto& geometry = model.description.links[static_cast<std::size_t>(hand)].collision.at(0);
  const Eigen::Isometry3d pose = collision.kinematics().link_pose[static_cast<std::size_t>(hand)] * geometry.origin;
  // Away from the body: horizontally from the torso centre through the hand.
  Eigen::Vector3d out = pose.translation() - collision.kinematics().link_pose[0].translation();
  out.z() = 0;
  out.normalize();
  const double hand_radius = collision::detail::half_extents(geometry.shape).norm();

  WorldState world;
  WorldObject around{
      "around", pose, Shape::box(2 * hand_radius + 0.02, 2 * hand_radius + 0.02, 2 * hand_radius + 0.02), {}};
  world.objects.push_back(around);
  collision.set_world(world);
  std::vector<collision::WorldContact> contacts;
  REQUIRE(collision.world_collision(&contacts));
  CHECK(std::any_of(contacts.begin(), contacts.end(),
                    [&](const auto& c) { return c.link == hand && c.object == "around"; }));
  CHECK(collision.distance(hand, "around") == 0.0);

  const double size = 0.05;
  world.objects[0].name = "away";
  world.objects[0].shape = Shape::box(size, size, size);
  world.objects[0].pose.translation() = pose.translation() + out * (hand_radius + std::sqrt(3.0) * size / 2 + 0.2);
  collision.set_world(world);
  CHECK_FALSE(collision.world_collision());
  CHECK(collision.distance(hand, "away") >= 0.2 - 1e-9);

  const double radius = 0.05;
  const Eigen::Vector3d centre = pose.translation() + out * (hand_radius + radius + 0.07);
  world.objects[0] = WorldObject{"ball", Eigen::Isometry3d(Eigen::Translation3d(centre)), Shape::sphere(radius), {}};
  collision.set_world(world);
  CHECK_FALSE(collision.world_collision());
  const double expected = analytic_distance(geometry.shape, pose, centre) - radius;
  REQUIRE(expected > 0.05);
  CHECK(collision.distance(hand, "ball") == Approx(expected).margin(1e-6));
  CHECK(collision.distance(model.chains[rightarm].tip_link, "ball") == Approx(expected).margin(1e-6));
  std::string nearest;
  const double chain = collision.chain_distance(rightarm, &nearest);
  CHECK(chain <= expected + 1e-9);
  CHECK(chain > 0);
  CHECK(nearest == "ball");
  CHECK_THROWS_AS(collision.distance(hand, "nothing"), ModelError);
}

TEMPLATE_TEST_CASE("an object held by the hand is not a collision with that hand", "[collision]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& model = test::model<TestType>();
  auto collision = collision_model<TestType>();
  // Hand in the air, where only the hand can touch what it holds.
  collision.update(posture_configuration<TestType>("wave-posture.xml"));
  const ChainId hand_chain = model.chains.at("righthand");
  const int finger = *model.description.find_link(model.chains[hand_chain].tip_link);
  const auto& geometry = model.description.links[static_cast<std::size_t>(finger)].collision.at(0);
  WorldObject held{
      "cup",
      collision.kinematics().link_pose[static_cast<std::size_t>(finger)] * geometry.origin,
      Shape::box(geometry.shape.size.x() + 0.004, geometry.shape.size.y() + 0.004, geometry.shape.size.z() + 0.004),
      {}};
  WorldState world;
  world.objects.push_back(held);
  collision.set_world(world);
  std::vector<collision::WorldContact> contacts;
  REQUIRE(collision.world_collision(&contacts));
  CHECK(collision.describe(contacts).find(model.chains[hand_chain].tip_link) != std::string::npos);
  world.objects[0].held_by = hand_chain;
  collision.set_world(world);
  INFO(collision.collisions());
  CHECK_FALSE(collision.world_collision());
  // The other hand may not hold it through the right hand's links.
  world.objects[0].held_by = model.chains.at("lefthand");
  collision.set_world(world);
  CHECK(collision.world_collision());
}

TEMPLATE_TEST_CASE("the exclusion file is what the sampler computes", "[collision]", TASKMATRIX_TEST_ROBOTS) {
  const auto& model = test::model<TestType>();
  const auto from_file = collision::read_collision_exclusions(model, taskmatrix::installed_robot(model.name));
  REQUIRE(from_file.samples > 0);
  const auto computed = collision::compute_allowed_pairs(model, from_file.samples, from_file.seed);
  // Hand-written pairs aside (each must say why), the file is exactly what sampling gives.
  auto sampled = from_file;
  for (const auto& pair : from_file.pairs()) {
    if (pair.reason != collision::AllowedReason::user) continue;
    CHECK_FALSE(from_file.note(pair.a, pair.b).empty());
    sampled.allow(pair.a, pair.b, collision::AllowedReason::none);
  }
  CHECK(sampled == computed);
  CHECK(from_file.count(collision::AllowedReason::user) <= 2);
  const auto adjacent = collision::adjacent_link_pairs(model.description);
  for (const auto& pair : adjacent.pairs())
    CHECK(from_file.reason(pair.a, pair.b) == collision::AllowedReason::adjacent);
  // Parent and child of every moving joint are adjacent.
  for (const auto& joint : model.description.joints) CHECK(adjacent.allowed(joint.parent_link, joint.child_link));
  // Sampling never turns an adjacent pair into another reason.
  CHECK(from_file.count(collision::AllowedReason::adjacent) == adjacent.count(collision::AllowedReason::adjacent));
}

TEMPLATE_TEST_CASE("update and self_collision allocate nothing", "[collision]", TASKMATRIX_TEST_ROBOTS) {
  const auto& model = test::model<TestType>();
  auto collision = collision_model<TestType>();
  KinematicsData<TestType> data(model);
  const JointVector<TestType> rest = posture_configuration<TestType>("rest.xml");
  forward_kinematics(model, data, rest, BasePose{});
  allocations = 0;
  counting = true;
  collision.update(data);
  const bool hit = collision.self_collision();
  counting = false;
  CHECK_FALSE(hit);
  CHECK(allocations == 0);
}

TEST_CASE("exclusion files and meshes are checked", "[collision]") {
  using R = test::Humanoid26;
  const auto& model = test::model<R>();
  const std::string dir = taskmatrix::test::tmp_dir();
  const std::string path = dir + "/bad.collision.xml";
  auto write = [&](const std::string& text) { std::ofstream(path) << text; };
  write(
      "<collision-exclusions robot=\"humanoid26\">\n  <pair a=\"torso\" b=\"nope\" "
      "reason=\"never\"/>\n</collision-exclusions>\n");
  try {
    collision::read_collision_exclusions(model, path);
    FAIL("no error");
  } catch (const LoadError& error) {
    CHECK(error.line() == 2);
    CHECK(std::string(error.what()).find("no link 'nope'") != std::string::npos);
  }
  write("<collision-exclusions robot=\"dualarm\"/>");
  CHECK_THROWS_WITH(collision::read_collision_exclusions(model, path), Catch::Contains("not 'humanoid26'"));
  write(
      "<collision-exclusions robot=\"humanoid26\"><pair a=\"torso\" b=\"head\" "
      "reason=\"sometimes\"/></collision-exclusions>");
  CHECK_THROWS_WITH(collision::read_collision_exclusions(model, path),
                    Catch::Contains("adjacent, always, never or user"));
  // Round trip through the writer.
  const auto computed = collision::compute_allowed_pairs(model, 200, 7);
  collision::write_collision_exclusions(model, computed, path);
  const auto back = collision::read_collision_exclusions(model, path);
  CHECK(back == computed);
  CHECK(back.samples == 200);
  CHECK(back.seed == 7);

  RobotModel<R> with_mesh = model;
  auto& shape = with_mesh.description.links[1].collision.at(0).shape;
  shape.kind = Shape::Kind::mesh;
  shape.mesh_file = "no-such-torso.stl";
  CHECK_THROWS_WITH(collision::CollisionModel<R>(with_mesh),
                    Catch::Contains("', link '") && Catch::Contains(": collision mesh 'no-such-torso.stl'"));
}

TEST_CASE("a run-time robot gets the same collision model", "[collision]") {
  using H = test::Humanoid26;
  const auto model = io::load_robot_model<RuntimeRobot>(io::robots_directory() + "/humanoid26/humanoid26.chains.xml");
  collision::CollisionModel<RuntimeRobot> collision(
      model, collision::read_collision_exclusions(model, taskmatrix::installed_robot(model.name)));
  // The compiled robot's configurations, moved over joint by joint by name.
  auto convert = [&](const JointVector<H>& fixed) {
    Eigen::VectorXd q = model.constant(0);
    for (int i = 0; i < fixed.size(); ++i) q(model.joint_index(H::joint_names[static_cast<std::size_t>(i)])) = fixed(i);
    return q;
  };
  collision.update(convert(folded_right_arm(test::model<H>())));
  std::vector<std::pair<int, int>> pairs;
  CHECK(collision.self_collision(&pairs));
  CHECK(collision.describe(pairs).find("torso") != std::string::npos);
  collision.update(convert(posture_configuration<H>("rest.xml")));
  CHECK_FALSE(collision.self_collision());
}
