// The grasp configuration skill: for boxes, cylinders and spheres, on both robots, the palm pose and
// opening bring finger and jaw into contact without penetration; reached through IK and checked
// with the full collision model.
#include "../test_robots.hpp"

#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/collision/grasp.hpp>
#include <taskmatrix/skill/inverse_kinematics.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace taskmatrix;

TEMPLATE_TEST_CASE("grasps of a box, a cylinder and a sphere touch without penetrating, and are reachable",
                   "[grasp][collision][ik]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const ChainId hand = m.chains.at("righthand");
  const ChainId arm = m.chains.at("rightarm");
  collision::GraspPlanner<TestType> grasps(m, hand);
  InverseKinematics<TestType> ik(m, ChainSet::of(arm));
  collision::CollisionModel<TestType> collision(
      m, collision::read_collision_exclusions(m, taskmatrix::installed_robot(m.name)));
  KinematicsData<TestType> data(m);
  const int hand_joint = m.chains[hand].joints.front();
  const int finger = *m.description.find_link(m.chains[hand].tip_link);
  std::mt19937 rng(5);
  const auto rest = test::posture<TestType>("rest.xml");
  int reached = 0, tried = 0;
  for (const Shape& shape : {Shape::box(0.025, 0.05, 0.1), Shape::cylinder(0.014, 0.12), Shape::sphere(0.016)}) {
    int trials = 0;
    for (int trial = 0; trials < 4 && trial < 40; ++trial) {
      // A palm pose the arm can take, and the object held the way the skill holds it, there.
      JointVector<TestType> q = m.constant(0);
      rest.apply_to(q);
      const auto random = test::random_configuration(m, rng);
      for (int joint : m.chains[arm].joints) q(joint) = 0.5 * random(joint) + 0.5 * q(joint);
      forward_kinematics(m, data, q, BasePose{});
      const Eigen::Isometry3d palm_now = data.link_pose[static_cast<std::size_t>(grasps.palm_link())];
      // Object axis along the fingers, placed so that the grasp puts the palm exactly where it is
      // now: a pose the arm can take.
      const Eigen::Vector3d fingers = palm_now.linear() * grasps.finger_direction();
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), -fingers).toRotationMatrix();
      pose.translation() = palm_now.translation() + 0.12 * fingers;
      const auto provisional = grasps.configure(WorldObject{"thing", pose, shape, {}}, palm_now);
      REQUIRE(provisional.success);
      pose.translation() += palm_now.translation() - provisional.palm_pose.translation();
      const WorldObject object{"thing", pose, shape, {}};

      // Objects that would sit inside the robot's body are no grasp problem: draw another.
      {
        WorldState scene;
        scene.objects.push_back(object);
        collision.set_world(scene);
        collision.update(q, BasePose{});
        std::vector<collision::WorldContact> contacts;
        collision.world_collision(&contacts);
        const auto hand_links = collision.chain_links(hand);
        const bool inside_body = std::any_of(contacts.begin(), contacts.end(), [&](const collision::WorldContact& c) {
          return std::find(hand_links.begin(), hand_links.end(), c.link) == hand_links.end() &&
                 c.link != grasps.palm_link();
        });
        if (inside_body) continue;
      }
      ++trials;
      const auto grasp = grasps.configure(object, palm_now);
      INFO(grasp.reason);
      REQUIRE(grasp.success);
      CHECK(grasp.finger_distance == Approx(5e-4).margin(2e-5));
      CHECK(grasp.jaw_distance == Approx(5e-4).margin(2e-5));
      CHECK(grasp.gripper_position >= m.lower(hand_joint));
      CHECK(grasp.gripper_position <= m.upper(hand_joint));
      // Turned as little as possible: round objects keep the palm's orientation.
      if (shape.kind != Shape::Kind::box)
        CHECK((grasp.palm_pose.linear() - palm_now.linear()).cwiseAbs().maxCoeff() < 1e-9);

      // Reach it: IK for the palm pose, then close to the grasp opening.
      IkGoal goal;
      goal.kind = IkGoalKind::pose;
      goal.link = grasps.palm_link();
      goal.position = grasp.palm_pose.translation();
      goal.orientation = grasp.palm_pose.linear();
      IkOptions options;
      options.position_tolerance = 1e-6;
      options.angle_tolerance = 1e-6;
      options.time_budget = 0.05;  // restarts allowed
      JointVector<TestType> seed = q;
      rest.apply_to(seed);  // from rest, not from the answer
      const auto solution = ik.solve(goal, seed, BasePose{}, options);
      ++tried;
      if (!solution.converged) continue;  // a 5-joint arm cannot turn every way: counted below
      ++reached;
      JointVector<TestType> grasping = solution.position;
      grasping(hand_joint) = grasp.gripper_position;
      WorldState world;
      world.objects.push_back(object);
      collision.set_world(world);
      collision.update(grasping, BasePose{});
      std::vector<collision::WorldContact> contacts;
      const bool penetrating = collision.world_collision(&contacts);
      INFO("contacts: " << collision.describe(contacts) << "; trial " << trial);
      CHECK_FALSE(penetrating);  // no penetration anywhere on the robot
      const double gap = collision.distance(finger, "thing");
      CHECK(gap >= 0);
      CHECK(gap < 2e-3);  // and in contact
    }
  }
  INFO("reached " << reached << " of " << tried);
  CHECK(reached >= tried * 3 / 4);
}

TEST_CASE("objects too wide or too thin for the hand are refused with a reason", "[grasp][collision]") {
  using test::Humanoid26;
  const auto& m = test::model<Humanoid26>();
  collision::GraspPlanner<Humanoid26> grasps(m, m.chains.at("righthand"));
  const WorldObject wide{"crate", Eigen::Isometry3d::Identity(), Shape::box(0.2, 0.3, 0.2), {}};
  const auto too_wide = grasps.configure(wide, Eigen::Isometry3d::Identity());
  CHECK_FALSE(too_wide.success);
  CHECK_THAT(too_wide.reason, Catch::Contains("does not fit"));
  // This hand closes to a zero gap, so even a straw is pinched.
  const WorldObject thin{"straw", Eigen::Isometry3d::Identity(), Shape::cylinder(0.001, 0.1), {}};
  const auto straw = grasps.configure(thin, Eigen::Isometry3d::Identity());
  CHECK(straw.success);
  CHECK(straw.gripper_position == Approx(0.002 + 2 * 5e-4).margin(1e-4));
  CHECK_THROWS_AS(collision::GraspPlanner<Humanoid26>(m, m.chains.at("rightarm")), ModelError);
}
