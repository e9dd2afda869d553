// Force-closure grasps (collision/grasp_quality.hpp): the Ferrari–Canny epsilon of contact sets whose
// answer is known (two antipodal points on a sphere are not force-closure; three with friction
// round its equator are; without friction they are not; more friction, a larger epsilon), then the
// contacts the grasp planner finds for each robot's parallel gripper: pads flat on a box and along
// a cylinder hold it in force closure, the pinch of a sphere does not, and a grasp skill told to
// require force closure refuses the sphere, saying why.
#include "../test_robots.hpp"

#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/collision/grasp_quality.hpp>
#include <taskmatrix/collision/grasp_skill.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace taskmatrix;
using collision::GraspContact;

namespace {

// Contacts at `angles` (rad) round the equator of a sphere of radius `r` at the origin, pushing in.
std::vector<GraspContact> round_the_equator(const std::vector<double>& angles, double r, double friction) {
  std::vector<GraspContact> out;
  for (double a : angles) {
    const Eigen::Vector3d at(r * std::cos(a), r * std::sin(a), 0);
    out.push_back({at, -at.normalized(), friction});
  }
  return out;
}

}  // namespace

TEST_CASE("force closure: two antipodal point contacts on a sphere are not force-closure", "[grasp][force_closure]") {
  const auto pinch = round_the_equator({0, M_PI}, 0.03, 0.5);
  const auto quality = collision::grasp_quality(pinch, Eigen::Vector3d::Zero(), 0.03);
  CHECK_FALSE(quality.force_closure);
  CHECK(quality.epsilon == 0);
  CHECK(quality.rank == 5);  // nothing resists a twist about the line through the two contacts
  CHECK_THAT(quality.reason, Catch::Contains("span 5 of 6"));
}

TEST_CASE("force closure: three contacts with friction round a sphere are, and more friction holds better",
          "[grasp][force_closure]") {
  const std::vector<double> thirds{0, 2 * M_PI / 3, 4 * M_PI / 3};
  const auto low = collision::grasp_quality(round_the_equator(thirds, 0.03, 0.3), Eigen::Vector3d::Zero(), 0.03);
  const auto high = collision::grasp_quality(round_the_equator(thirds, 0.03, 0.8), Eigen::Vector3d::Zero(), 0.03);
  INFO(low.reason);
  CHECK(low.force_closure);
  CHECK(low.rank == 6);
  CHECK(low.epsilon > 0);
  CHECK(high.epsilon > low.epsilon);
  // Without friction, three contacts on one sphere can push only towards its centre.
  const auto slippery = collision::grasp_quality(round_the_equator(thirds, 0.03, 0.0), Eigen::Vector3d::Zero(), 0.03);
  CHECK_FALSE(slippery.force_closure);
  // Three contacts all on one side of the sphere: the far side can pull it out of the grasp.
  const auto one_side =
      collision::grasp_quality(round_the_equator({-0.6, 0.0, 0.6}, 0.03, 0.5), Eigen::Vector3d::Zero(), 0.03);
  CHECK_FALSE(one_side.force_closure);
  CHECK_FALSE(one_side.reason.empty());
}

TEST_CASE("force closure: signed distances to boxes, cylinders and spheres", "[grasp][force_closure]") {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(1, 0, 0);
  Eigen::Vector3d nearest, outward;
  CHECK(collision::surface_distance(Shape::box(0.2, 0.2, 0.2), pose, Eigen::Vector3d(1.3, 0, 0), nearest, outward) ==
        Approx(0.2));
  CHECK(outward.isApprox(Eigen::Vector3d::UnitX()));
  CHECK(collision::surface_distance(Shape::box(0.2, 0.2, 0.2), pose, Eigen::Vector3d(1.05, 0, 0), nearest, outward) ==
        Approx(-0.05));
  CHECK(collision::surface_distance(Shape::cylinder(0.1, 0.4), pose, Eigen::Vector3d(1, 0.3, 0.1), nearest, outward) ==
        Approx(0.2));
  CHECK(outward.isApprox(Eigen::Vector3d::UnitY()));
  CHECK(collision::surface_distance(Shape::cylinder(0.1, 0.4), pose, Eigen::Vector3d(1, 0, 0.5), nearest, outward) ==
        Approx(0.3));
  CHECK(collision::surface_distance(Shape::sphere(0.1), pose, Eigen::Vector3d(1, 0, 0.25), nearest, outward) ==
        Approx(0.15));
  CHECK(nearest.isApprox(Eigen::Vector3d(1, 0, 0.1)));
}

TEMPLATE_TEST_CASE("force closure: the gripper's pads hold a box and a cylinder, but only pinch a sphere",
                   "[grasp][force_closure]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const ChainId hand = m.chains.at("righthand");
  collision::GraspPlanner<TestType> planner(m, hand);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.4, -0.2, 0.9);
  const Eigen::Isometry3d palm_now = Eigen::Isometry3d::Identity();
  auto grasp = [&](const Shape& shape) { return planner.configure(WorldObject{"thing", pose, shape, {}}, palm_now); };

  const auto box = grasp(Shape::box(0.025, 0.05, 0.1));
  REQUIRE(box.success);
  INFO(box.quality.reason);
  CHECK(box.contacts.size() >= 4);
  CHECK(box.quality.force_closure);
  const auto cup = grasp(Shape::cylinder(0.015, 0.12));
  INFO(cup.reason << cup.quality.reason);
  REQUIRE(cup.success);
  CHECK(cup.contacts.size() >= 4);  // a line of contacts down each pad
  CHECK(cup.quality.force_closure);
  CHECK(cup.quality.epsilon > 0);
  const auto ball = grasp(Shape::sphere(0.016));
  REQUIRE(ball.success);
  CHECK(ball.contacts.size() == 2);  // one point on each pad: a pinch
  CHECK_FALSE(ball.quality.force_closure);
  // Each contact is on the object's surface, its normal pointing into it.
  for (const auto& contact : cup.contacts) {
    Eigen::Vector3d nearest, outward;
    CHECK(std::abs(collision::surface_distance(Shape::cylinder(0.015, 0.12), pose, contact.point, nearest, outward)) <
          1e-9);
    CHECK(contact.normal.dot(outward) == Approx(-1));
  }

  // A grasp skill that requires force closure takes the cup and refuses the ball, saying why.
  collision::GraspSkill<TestType> skill(m, installed_robot(m.name));
  skill.require_force_closure();
  const auto held = skill.configure(hand, WorldObject{"cup", pose, Shape::cylinder(0.015, 0.12), {}}, palm_now);
  CHECK(held.success);
  CHECK(held.force_closure);
  CHECK(held.quality > 0);
  const auto refused = skill.configure(hand, WorldObject{"ball", pose, Shape::sphere(0.016), {}}, palm_now);
  CHECK_FALSE(refused.success);
  CHECK_THAT(refused.reason,
             Catch::Contains("'ball' is not force-closure (2 contacts)") && Catch::Contains("span 5 of 6"));
}
