// The locomotion skill: the base walks around an obstacle to a goal pose at bounded speed, checked
// with FCL against the robot's geometry at every step; approach poses; unreachable goals refused.
#include "../test_robots.hpp"

#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/skill/locomotion.hpp>

#include <catch2/catch.hpp>

using namespace taskmatrix;

TEMPLATE_TEST_CASE("the base walks around a crate to its goal without touching it", "[locomotion][collision]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const JointVector<TestType> q = test::posture_vector<TestType>("rest.xml");
  WorldState world;
  world.objects.push_back(
      {"crate", Eigen::Isometry3d(Eigen::Translation3d(1.5, 0.1, 0.4)), Shape::box(0.6, 0.8, 0.8), {}});
  world.objects.push_back(
      {"lamp", Eigen::Isometry3d(Eigen::Translation3d(1.5, 0.0, 2.6)), Shape::sphere(0.1), {}});  // overhead
  const double radius = footprint_radius(m, q);
  const auto obstacles = floor_obstacles(world, 2.2);
  REQUIRE(obstacles.size() == 1);
  const BasePose start{0, 0, 0}, goal{3.0, 0.0, M_PI / 2};
  const BasePath path = plan_base_path(start, goal, obstacles, radius);
  INFO(path.reason);
  REQUIRE(path.success);
  CHECK(path.waypoints.size() >= 3);  // it had to go around
  CHECK(path.length() > 3.0);

  collision::CollisionModel<TestType> collision(
      m, collision::read_collision_exclusions(m, taskmatrix::installed_robot(m.name)));
  collision.set_world(world);
  RobotState<TestType> initial(m);
  initial.position = q;
  KinematicSimulator<TestType> sim(m, 0.01, initial);
  BaseController controller(path, m.base.max_linear_velocity, m.base.max_angular_velocity);
  auto command = sim.hold();
  double closest = std::numeric_limits<double>::infinity();
  while (!controller.done() && sim.time() < 60) {
    command.base_velocity = controller.command(sim.state().base);
    sim.step(command);
    const auto& base = sim.state().base_velocity;
    REQUIRE(std::hypot(base.forward, base.left) <= m.base.max_linear_velocity + 1e-12);
    REQUIRE(std::abs(base.turn) <= m.base.max_angular_velocity + 1e-12);
    collision.update(sim.state().position, sim.state().base);
    REQUIRE_FALSE(collision.world_collision());
    for (const auto& chain : m.chains.chains())
      if (!chain.base) closest = std::min(closest, collision.chain_distance(m.chains.at(chain.name)));
  }
  INFO("arrived after " << sim.time() << " s; closest approach to the crate " << closest << " m");
  REQUIRE(controller.done());
  CHECK(std::hypot(sim.state().base.x - goal.x, sim.state().base.y - goal.y) < 0.02);
  CHECK(std::abs(std::remainder(sim.state().base.yaw - goal.yaw, 2 * M_PI)) < 0.02);
  CHECK(closest > 0.0);
}

TEST_CASE("approach poses stand at the given distance, facing the point", "[locomotion]") {
  const BasePose here{0, 0, 0};
  const Eigen::Vector2d cup(2.0, 1.0);
  const BasePose stand = approach_pose(here, cup, 0.5);
  CHECK((Eigen::Vector2d(stand.x, stand.y) - cup).norm() == Approx(0.5));
  CHECK(facing_error(stand, cup) == Approx(0).margin(1e-12));
  CHECK(facing_error(BasePose{0, 0, 0}, Eigen::Vector2d(0, 1)) == Approx(M_PI / 2));
}

TEMPLATE_TEST_CASE("goals inside or walled in by obstacles are refused with a reason", "[locomotion]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const double radius = footprint_radius(m, test::posture_vector<TestType>("rest.xml"));
  WorldState world;
  world.objects.push_back(
      {"table", Eigen::Isometry3d(Eigen::Translation3d(2.0, 0.0, 0.4)), Shape::box(1.0, 1.0, 0.8), {}});
  auto inside = plan_base_path(BasePose{}, BasePose{2.0, 0.0, 0}, floor_obstacles(world, 2.0), radius);
  CHECK_FALSE(inside.success);
  CHECK_THAT(inside.reason, Catch::Contains("too close to 'table'"));
  // A ring of walls around the goal.
  world.objects.clear();
  for (int k = 0; k < 4; ++k) {
    const double a = k * M_PI / 2;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translate(Eigen::Vector3d(5 + 1.5 * std::cos(a), 1.5 * std::sin(a), 0.5));
    pose.rotate(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
    world.objects.push_back({"wall" + std::to_string(k), pose, Shape::box(0.2, 3.4, 1.0), {}});
  }
  const auto walled = plan_base_path(BasePose{}, BasePose{5.0, 0.0, 0}, floor_obstacles(world, 2.0), radius);
  CHECK_FALSE(walled.success);
  CHECK_THAT(walled.reason, Catch::Contains("no way around"));
}
