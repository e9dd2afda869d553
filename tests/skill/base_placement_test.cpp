// Base placement and IK with the planar base, on both robots: a pose out of the arm's reach gets a
// stand from where the arm takes it (free of collision, clear of the floor obstacles, a path
// leading there), a pose a short step away gets a step, and the options move the result as they
// say; stand_pose faces the point with it in front of the shoulder; step_to_stand puts the base on
// the stand exactly, within its speed limits; and what it says when there is no place to stand.
#include "../test_robots.hpp"

#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/skill/base_placement.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace taskmatrix;

namespace {
// The right arm raised forward from the rest posture (the arm can hold its tip there).
template <class R>
JointVector<R> raised_arm() {
  const auto& m = test::model<R>();
  JointVector<R> q = test::posture_vector<R>("rest.xml");
  const auto& arm = m.chains[m.chains.at("rightarm")].joints;
  q(arm[0]) = -0.8;  // shoulder pitch forward
  q(arm[3]) = -0.7;  // elbow
  return q;
}

template <class R>
int right_tip() {
  const auto& m = test::model<R>();
  return *m.description.find_link(m.chains[m.chains.at("rightarm")].tip_link);
}

// The pose the right arm's tip has with the arm raised and the base at `base`: a pose goal that
// is exactly reachable from there.
template <class R>
IkGoal tip_pose_from(const BasePose& base) {
  const Eigen::Isometry3d pose = link_pose(test::model<R>(), right_tip<R>(), raised_arm<R>(), base);
  IkGoal goal;
  goal.kind = IkGoalKind::pose;
  goal.link = right_tip<R>();
  goal.position = pose.translation();
  goal.orientation = pose.linear();
  return goal;
}

// How far the goal link is from the goal at `q`, `base`: metres and radians.
template <class R>
std::pair<double, double> off_goal(const IkGoal& goal, const JointVector<R>& q, const BasePose& base) {
  const Eigen::Isometry3d pose = link_pose(test::model<R>(), goal.link, q, base);
  return {(pose.translation() - goal.position).norm(),
          Eigen::AngleAxisd(goal.orientation * pose.linear().transpose()).angle()};
}

template <class R>
StandRequest<R> request_for(const IkGoal& goal) {
  StandRequest<R> request;
  request.goal = goal;
  request.ik.position_tolerance = 1e-4;
  request.ik.angle_tolerance = 1e-3;
  request.position = raised_arm<R>();
  request.base = BasePose{};
  request.around = goal.position;
  request.goal_name = "grasp pose";
  return request;
}

// The shoulder (where the right arm's first joint sits) in the base frame, the arm straight.
template <class R>
Eigen::Vector3d shoulder() {
  const auto& m = test::model<R>();
  const ChainId arm = m.chains.at("rightarm");
  const int first = m.chains[arm].joints.front();
  const int link =
      m.description.joints[static_cast<std::size_t>(m.joint_of_index[static_cast<std::size_t>(first)])].child_link;
  JointVector<R> straight = test::posture_vector<R>("rest.xml");
  for (int joint : m.chains[arm].joints) straight(joint) = std::clamp(0.0, m.lower(joint), m.upper(joint));
  return link_pose(m, link, straight, BasePose{}).translation();
}

// `p` in the frame of the base at `base` (horizontal).
Eigen::Vector2d in_base_frame(const BasePose& base, const Eigen::Vector3d& p) {
  return Eigen::Rotation2Dd(-base.yaw) * (p.head<2>() - Eigen::Vector2d(base.x, base.y));
}

// A motion-planning skill whose validity check says the same about every configuration.
template <class R>
class FixedValidity final : public MotionPlanningSkill<R> {
public:
  explicit FixedValidity(bool valid) : valid_(valid) {}
  PlannedPath<R> plan(ChainSet, const JointVector<R>&, const JointVector<R>&, const BasePose&,
                      const WorldState&) override {
    PlannedPath<R> path;
    path.reason = "not planned in this test";
    return path;
  }
  bool valid(const JointVector<R>&, const BasePose&, const WorldState&, std::string* why) override {
    ++checks;
    if (!valid_ && why) *why = "'rightarm' vs 'wall'";
    return valid_;
  }
  int checks = 0;  ///< how often valid() was asked

private:
  bool valid_;
};
}  // namespace

TEMPLATE_TEST_CASE("IK with the base takes a pose the arm alone cannot, the joints within limits",
                   "[base_placement][ik]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const ChainId arm = m.chains.at("rightarm");
  InverseKinematics<TestType> ik(m, ChainSet::of(arm));
  IkOptions options;
  options.max_iterations = 500;
  options.position_tolerance = 1e-4;
  options.angle_tolerance = 1e-3;
  const JointVector<TestType> q = raised_arm<TestType>();

  SECTION("a pose 0.6 m ahead and turned: the base moves there") {
    const IkGoal goal = tip_pose_from<TestType>(BasePose{0.6, 0.2, 0.5});
    options.time_budget = 0.2;
    REQUIRE_FALSE(ik.solve(goal, q, BasePose{}, options).converged);  // not with the arm alone
    const auto solved = ik.solve_with_base(goal, q, BasePose{}, options);
    REQUIRE(solved.converged);
    const auto [metres, radians] = off_goal<TestType>(goal, solved.position, solved.base);
    CHECK(metres <= 1e-4);
    CHECK(radians <= 1e-3);
    CHECK(solved.position_error == Approx(metres).margin(1e-9));
    INFO("base at " << solved.base.x << ", " << solved.base.y << ", " << solved.base.yaw);
    CHECK(std::hypot(solved.base.x, solved.base.y) > 0.1);  // the base moved
    CHECK(std::abs(solved.base.yaw) <= M_PI);
    for (int joint : m.chains[arm].joints) {
      CHECK(solved.position(joint) >= m.lower(joint));
      CHECK(solved.position(joint) <= m.upper(joint));
    }
    for (int joint = 0; joint < m.dof(); ++joint)  // only the arm moves
      if (std::find(m.chains[arm].joints.begin(), m.chains[arm].joints.end(), joint) == m.chains[arm].joints.end())
        CHECK(solved.position(joint) == q(joint));
  }
  SECTION("a pose already taken: nothing moves") {
    const IkGoal goal = tip_pose_from<TestType>(BasePose{0.3, -0.1, 0.2});
    const auto solved = ik.solve_with_base(goal, q, BasePose{0.3, -0.1, 0.2}, options);
    CHECK(solved.converged);
    CHECK(solved.iterations == 0);
    CHECK(solved.base.x == 0.3);
    CHECK(solved.base.y == -0.1);
    CHECK(solved.position == q);
  }
  SECTION("only pose goals") {
    IkGoal goal = tip_pose_from<TestType>(BasePose{0.6, 0.2, 0.5});
    goal.kind = IkGoalKind::position;
    CHECK_THROWS_WITH(ik.solve_with_base(goal, q, BasePose{}, options), Catch::Contains("only pose goals"));
  }
}

TEMPLATE_TEST_CASE(
    "a pose out of reach gets a stand to walk to, from where the arm takes it, free of collision and clear of the "
    "table",
    "[base_placement][collision]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const ChainId arm = m.chains.at("rightarm");
  planning::PlanningSkill<TestType> planner(m, taskmatrix::installed_robot(m.name));
  BasePlacement<TestType> placement(m, arm);
  const IkGoal goal = tip_pose_from<TestType>(BasePose{2.0, 0.5, 0.4});
  // A table beyond the goal, its near edge 15 cm past it, its top 15 cm below it.
  const Eigen::Vector2d away = (goal.position.head<2>() - Eigen::Vector2d(2.0, 0.5)).normalized();
  const Eigen::Vector2d centre = goal.position.head<2>() + (0.15 + 0.3) * away;
  const double top = goal.position.z() - 0.15;
  Eigen::Isometry3d table = Eigen::Isometry3d::Identity();
  table.translate(Eigen::Vector3d(centre.x(), centre.y(), top / 2));
  table.rotate(Eigen::AngleAxisd(std::atan2(away.y(), away.x()), Eigen::Vector3d::UnitZ()));
  WorldState world;
  world.objects.push_back({"table", table, Shape::box(0.6, 1.2, top), {}});
  const StandRequest<TestType> request = request_for<TestType>(goal);
  const auto obstacles = floor_obstacles(world, 2.5);
  const double radius = footprint_radius(m, request.position);

  InverseKinematics<TestType> ik(m, ChainSet::of(arm));
  IkOptions options = request.ik;
  options.time_budget = 0.3;
  REQUIRE_FALSE(ik.solve(goal, request.position, request.base, options).converged);  // out of the arm's reach from here
  options.time_budget = 2.0;

  const Stand<TestType> stand = placement.find_stand(request, world, planner, obstacles, radius);
  INFO(stand.reason);
  REQUIRE(stand.success);
  CHECK(stand.walk);
  // The arm there takes the pose...
  const auto [metres, radians] = off_goal<TestType>(goal, stand.position, stand.base);
  CHECK(metres <= request.ik.position_tolerance);
  CHECK(radians <= request.ik.angle_tolerance);
  // ...and so does IK over the arm alone from the arm as it is, the base on the stand.
  const auto reached = ik.solve(goal, request.position, stand.base, options);
  CHECK(reached.converged);
  CHECK(off_goal<TestType>(goal, reached.position, stand.base).first <= request.ik.position_tolerance);
  // Free of collision there, the footprint clear of the table, and a way to walk there.
  std::string why;
  CHECK(planner.valid(stand.position, stand.base, world, &why));
  INFO(why);
  for (const auto& obstacle : obstacles)
    CHECK(obstacle.distance(Eigen::Vector2d(stand.base.x, stand.base.y)) >=
          radius + placement.options().path.clearance + placement.options().stand_margin);
  CHECK(plan_base_path(request.base, stand.base, obstacles, radius).success);
  for (int joint = 0; joint < m.dof(); ++joint)  // only the arm moves
    if (std::find(m.chains[arm].joints.begin(), m.chains[arm].joints.end(), joint) == m.chains[arm].joints.end())
      CHECK(stand.position(joint) == request.position(joint));
}

TEMPLATE_TEST_CASE("a pose a short step away gets a step within the step limits, and a smaller limit makes it walk",
                   "[base_placement][collision]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const ChainId arm = m.chains.at("rightarm");
  planning::PlanningSkill<TestType> planner(m, taskmatrix::installed_robot(m.name));
  const IkGoal goal = tip_pose_from<TestType>(BasePose{0.12, -0.06, 0.15});
  const StandRequest<TestType> request = request_for<TestType>(goal);
  const WorldState world{};
  const double radius = footprint_radius(m, request.position);

  SECTION("a step") {
    BasePlacement<TestType> placement(m, arm);
    const Stand<TestType> stand = placement.find_stand(request, world, planner, {}, radius);
    INFO(stand.reason);
    REQUIRE(stand.success);
    CHECK_FALSE(stand.walk);
    CHECK(std::hypot(stand.base.x, stand.base.y) <= placement.options().max_step_distance);
    CHECK(std::abs(stand.base.yaw) <= placement.options().max_step_turn);
    const auto [metres, radians] = off_goal<TestType>(goal, stand.position, stand.base);
    CHECK(metres <= request.ik.position_tolerance);
    CHECK(radians <= request.ik.angle_tolerance);
    std::string why;
    CHECK(planner.valid(stand.position, stand.base, world, &why));
    for (double s : {0.25, 0.5, 0.75})  // along the way, the arm as it is
      CHECK(planner.valid(request.position, BasePose{s * stand.base.x, s * stand.base.y, s * stand.base.yaw}, world,
                          &why));
    INFO(why);
  }
  SECTION("steps of at most 5 cm: a walk") {
    BasePlacementOptions options;
    options.max_step_distance = 0.05;
    BasePlacement<TestType> placement(m, arm, options);
    const Stand<TestType> stand = placement.find_stand(request, world, planner, {}, radius);
    INFO(stand.reason);
    REQUIRE(stand.success);
    CHECK(stand.walk);
    CHECK(off_goal<TestType>(goal, stand.position, stand.base).first <= request.ik.position_tolerance);
  }
  SECTION("a guess that takes it is the step taken") {
    StandRequest<TestType> guessed = request;
    guessed.guess = BasePose{0.12, -0.06, 0.15};
    BasePlacementOptions options;
    options.step_random_arms = 0;
    options.ik_iterations = 0;  // no solving: only a pose already taken converges
    BasePlacement<TestType> placement(m, arm, options);
    const Stand<TestType> stand = placement.find_stand(guessed, world, planner, {}, radius);
    INFO(stand.reason);
    REQUIRE(stand.success);
    CHECK_FALSE(stand.walk);
    CHECK(stand.base.x == 0.12);
    CHECK(stand.base.y == -0.06);
    CHECK(stand.position == request.position);
  }
}

TEMPLATE_TEST_CASE("no place to stand: it says why", "[base_placement]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const ChainId arm = m.chains.at("rightarm");
  const IkGoal goal = tip_pose_from<TestType>(BasePose{2.0, 0.5, 0.4});
  const StandRequest<TestType> request = request_for<TestType>(goal);
  const double radius = footprint_radius(m, request.position);
  WorldState world;

  SECTION("in collision wherever the arm takes the pose") {
    FixedValidity<TestType> planner(false);
    BasePlacement<TestType> placement(m, arm);
    const Stand<TestType> stand = placement.find_stand(request, world, planner, {}, radius);
    CHECK_FALSE(stand.success);
    CHECK_THAT(stand.reason,
               Catch::Contains("the hand reaches the grasp pose only in collision: 'rightarm' vs 'wall'"));
    CHECK(planner.checks > 0);
  }
  SECTION("a floor obstacle all around the goal") {
    FixedValidity<TestType> planner(true);
    world.objects.push_back({"platform",
                             Eigen::Isometry3d(Eigen::Translation3d(goal.position.x(), goal.position.y(), 0.05)),
                             Shape::box(4.0, 4.0, 0.1),
                             {}});
    BasePlacement<TestType> placement(m, arm);
    const Stand<TestType> stand = placement.find_stand(request, world, planner, floor_obstacles(world, 2.5), radius);
    CHECK_FALSE(stand.success);
    CHECK_THAT(stand.reason, Catch::Contains("every place found is too close to 'platform'"));
    CHECK(planner.checks == 0);  // refused before any collision check
  }
  SECTION("no sides to come from, and too far for a step") {
    FixedValidity<TestType> planner(true);
    BasePlacementOptions options;
    options.approach_degrees.clear();
    BasePlacement<TestType> placement(m, arm, options);
    const Stand<TestType> stand = placement.find_stand(request, world, planner, {}, radius);
    CHECK_FALSE(stand.success);
    CHECK(stand.reason == "no arm-and-base configuration found");
  }
  SECTION("from the default sides it finds one") {
    FixedValidity<TestType> planner(true);
    BasePlacement<TestType> placement(m, arm);
    const Stand<TestType> stand = placement.find_stand(request, world, planner, {}, radius);
    INFO(stand.reason);
    CHECK(stand.success);
    CHECK(stand.walk);
  }
}

TEMPLATE_TEST_CASE("stand_pose faces the target, with it in front of the shoulder, where the arm reaches it",
                   "[base_placement]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const ChainId arm = m.chains.at("rightarm");
  const JointVector<TestType> rest = test::posture_vector<TestType>("rest.xml");
  const BasePose here{0.5, -0.3, 1.0};
  const Eigen::Vector3d s = shoulder<TestType>();
  BasePlacement<TestType> placement(m, arm);
  const double length = placement.arm_length(rest);
  REQUIRE(length > 0.2);
  const double outboard = s.y() + std::copysign(0.1 * length, s.y());

  SECTION("at shoulder height: 70% of the arm ahead, and the arm reaches it from there") {
    const Eigen::Vector3d target(2.5, 1.0, s.z());
    const BasePose stand = placement.stand_pose(rest, here, target);
    CHECK(stand.yaw == Approx(std::atan2(target.y() - here.y, target.x() - here.x)));
    const Eigen::Vector2d seen = in_base_frame(stand, target);
    CHECK(seen.x() == Approx(s.x() + 0.7 * length));
    CHECK(seen.y() == Approx(outboard));
    InverseKinematics<TestType> ik(m, ChainSet::of(arm));
    IkGoal goal;
    goal.link = right_tip<TestType>();
    goal.position = target;
    IkOptions options;
    options.position_tolerance = 2e-3;
    options.time_budget = 2.0;
    const auto reached = ik.solve(goal, rest, stand, options);
    CHECK(reached.converged);
    CHECK((link_pose(m, goal.link, reached.position, stand).translation() - target).norm() <= 2e-3);
  }
  SECTION("high up: nearer, so that it is within 95% of the arm of the shoulder") {
    const Eigen::Vector3d target(2.5, 1.0, s.z() + 0.9 * length);
    const BasePose stand = placement.stand_pose(rest, here, target);
    const Eigen::Vector2d seen = in_base_frame(stand, target);
    CHECK(seen.x() - s.x() == Approx(std::sqrt(0.95 * 0.95 - 0.9 * 0.9) * length));
    CHECK(std::hypot(seen.x() - s.x(), target.z() - s.z()) == Approx(0.95 * length));
    // Far overhead: still in front, by min_forward.
    const Eigen::Vector3d overhead(2.5, 1.0, s.z() + 3 * length);
    CHECK(in_base_frame(placement.stand_pose(rest, here, overhead), overhead).x() - s.x() == Approx(0.1));
  }
  SECTION("the fractions are options") {
    BasePlacementOptions options;
    options.reach_fraction = 0.5;
    options.outboard_fraction = 0.0;
    BasePlacement<TestType> closer(m, arm, options);
    const Eigen::Vector3d target(-1.0, 2.0, s.z());
    const BasePose stand = closer.stand_pose(rest, here, target);
    CHECK(stand.yaw == Approx(std::atan2(target.y() - here.y, target.x() - here.x)));
    const Eigen::Vector2d seen = in_base_frame(stand, target);
    CHECK(seen.x() == Approx(s.x() + 0.5 * length));
    CHECK(seen.y() == Approx(s.y()));
  }
}

TEMPLATE_TEST_CASE("step_to_stand puts the base on the stand exactly, within half its speed limits", "[base_placement]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const ChainId arm = m.chains.at("rightarm");
  RobotState<TestType> initial(m);
  initial.position = test::posture_vector<TestType>("rest.xml");
  const BasePose stand{0.2, -0.1, 0.4};

  SECTION("there, and then no more twist") {
    BasePlacement<TestType> placement(m, arm);
    KinematicSimulator<TestType> sim(m, 0.005, initial);
    auto command = sim.hold();
    int steps = 0;
    while (const auto twist = placement.step_to_stand(sim.state().base, stand, sim.time(), 0.005)) {
      CHECK(std::hypot(twist->forward, twist->left) <= 0.5 * m.base.max_linear_velocity + 1e-12);
      CHECK(std::abs(twist->turn) <= 0.5 * m.base.max_angular_velocity + 1e-12);
      command.base_velocity = *twist;
      sim.step(command);
      REQUIRE(++steps < 10000);
    }
    INFO("took " << sim.time() << " s");
    CHECK(sim.time() < placement.options().step_timeout);
    CHECK(std::hypot(sim.state().base.x - stand.x, sim.state().base.y - stand.y) < 1e-7);
    CHECK(std::abs(sim.state().base.yaw - stand.yaw) < 1e-7);
  }
  SECTION("it gives up after the timeout") {
    BasePlacementOptions options;
    options.step_timeout = 0.1;
    BasePlacement<TestType> placement(m, arm, options);
    CHECK(placement.step_to_stand(BasePose{}, stand, 0.05, 0.005).has_value());
    CHECK_FALSE(placement.step_to_stand(BasePose{}, stand, 0.11, 0.005).has_value());
  }
  SECTION("gain and the last bit in one control period") {
    BasePlacementOptions options;
    options.step_gain = 1.0;
    BasePlacement<TestType> placement(m, arm, options);
    const BasePose near{0.0, 0.0, 0.0};
    const auto two_cm = placement.step_to_stand(near, BasePose{0.02, 0.0, 0.0}, 0, 0.005);
    REQUIRE(two_cm.has_value());
    CHECK(two_cm->forward == Approx(0.02));
    const auto last = placement.step_to_stand(near, BasePose{0.0, 0.0005, 0.0}, 0, 0.01);
    REQUIRE(last.has_value());
    CHECK(last->left == Approx(0.0005 / 0.01));
    const auto assumed = placement.step_to_stand(near, BasePose{0.0, 0.0005, 0.0}, 0, 0);  // no period: control_period
    REQUIRE(assumed.has_value());
    CHECK(assumed->left == Approx(0.0005 / placement.options().control_period));
  }
}
