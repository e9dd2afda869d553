#pragma once
/// \file table_world.hpp
/// The pick-and-place world of the scenario layer (docs/scenarios.md): a table beside the robot's
/// right arm with a cup on it and a vase behind the cup, placed from the robot's own shoulder, so
/// it suits any robot with a `rightarm` chain. Used by the demos, the tests that run them and the
/// `taskmatrix` program's `table` command. Core headers only (no FCL, no planner: the skills
/// table_world_in_reach() asks are the robot-independent interfaces).

#include <taskmatrix/core/posture.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/skill/base_placement.hpp>
#include <taskmatrix/skill/grasping.hpp>
#include <taskmatrix/skill/kinematics.hpp>
#include <taskmatrix/skill/locomotion.hpp>
#include <taskmatrix/skill/motion_planning.hpp>

#include <Eigen/Geometry>

namespace taskmatrix::scenario {

namespace detail {
/// Where arm `arm`'s shoulder is (the origin of its first joint's child link) with the joints at
/// `q`, the base at the origin.
template <class R>
Eigen::Vector3d shoulder_of(const RobotModel<R>& m, ChainId arm, const JointVector<R>& q) {
  const int first = m.chains[arm].joints.front();
  const int link =
      m.description.joints[static_cast<std::size_t>(m.joint_of_index[static_cast<std::size_t>(first)])].child_link;
  return pose_of_link(m, link, q, BasePose{}).translation();
}
}  // namespace detail

/// The pick-and-place world: a table along the robot's right side, `ahead` metres further
/// forward, a cup standing on it level with the right shoulder and 25 cm outboard of it (where
/// the humanoid's five-joint arm can take it from above), and a vase on the table just behind the
/// cup, which the arm must keep clear of. `cup_radius`: 14 mm fits the hand; 8 cm does not.
/// objects: table, cup, vase. The shoulder is where it is at joint positions `q`, the base at the
/// origin. `raise`: the table, the cup and the vase that much higher (m; table_world_in_reach()
/// below chooses it from the robot's reach).
template <class R>
WorldState table_world(const RobotModel<R>& m, const JointVector<R>& q, double ahead, double cup_radius = 0.014,
                       double raise = 0) {
  const Eigen::Vector3d s = detail::shoulder_of(m, m.chains.at("rightarm"), q);
  const Eigen::Vector3d cup(s.x() + ahead, s.y() - 0.25, 0.6 * s.z() + raise);
  const double length = 0.12, top = cup.z() - length / 2;
  WorldState world;
  world.objects.push_back({"table",
                           Eigen::Isometry3d(Eigen::Translation3d(cup.x(), cup.y() + 0.06 - 0.2, top / 2)),
                           Shape::box(1.0, 0.4, top),
                           {}});
  world.objects.push_back(
      {"cup", Eigen::Isometry3d(Eigen::Translation3d(cup)), Shape::cylinder(cup_radius, length), {}});
  world.objects.push_back({"vase",
                           Eigen::Isometry3d(Eigen::Translation3d(cup.x() - 0.16, cup.y() - 0.08, top + 0.125)),
                           Shape::cylinder(0.04, 0.25),
                           {}});
  return world;
}

/// The same, with the robot standing at the posture `rest` (other joints at zero).
template <class R>
WorldState table_world(const RobotModel<R>& m, const Posture<R>& rest, double ahead, double cup_radius = 0.014,
                       double raise = 0) {
  JointVector<R> q = m.constant(0);
  rest.apply_to(q);
  return table_world(m, q, ahead, cup_radius, raise);
}

/// The pick-and-place world (table_world()) placed from the robot's reach: the table, cup and
/// vase raised in 5 cm steps, from where table_world() puts them up to the right shoulder's
/// height, until the right hand's grasp of the cup (`grasping`, from the palm where it is at `q`)
/// is a pose the right arm can take from some stand (BasePlacement::find_stand, as the reach task
/// looks for one, collision as `planner` checks it). A short robot's arm (the G1's) cannot take a
/// cup the humanoid takes at 0.6 of its shoulder's height. `raised` (optional) gets the raise
/// chosen; when no height works, the world is table_world()'s, and the reach will say why.
template <class R>
WorldState table_world_in_reach(const RobotModel<R>& m, const JointVector<R>& q, double ahead,
                                GraspingSkill<R>& grasping, MotionPlanningSkill<R>& planner, double cup_radius = 0.014,
                                double* raised = nullptr) {
  if (raised) *raised = 0;
  const auto arm = m.chains.find("rightarm");
  const auto hand = m.chains.find("righthand");
  if (!arm || !hand) return table_world(m, q, ahead, cup_radius);
  const double top = 0.4 * detail::shoulder_of(m, *arm, q).z();
  const Eigen::Isometry3d palm_now = pose_of_link(m, palm_link(m, *hand), q, BasePose{});
  BasePlacement<R> placement(m, *arm);
  for (double raise = 0; raise <= top + 1e-9; raise += 0.05) {
    WorldState world = table_world(m, q, ahead, cup_radius, raise);
    const GraspPlan grasp = grasping.configure(*hand, *world.find_object("cup"), palm_now);
    if (!grasp.success) continue;
    StandRequest<R> request;
    request.goal.kind = IkGoalKind::pose;
    request.goal.link = palm_link(m, *hand);
    request.goal.position = grasp.palm_pose.translation();
    request.goal.orientation = grasp.palm_pose.linear();
    request.ik.position_tolerance = 2e-5;  // as the reach task solves a grasp pose
    request.ik.angle_tolerance = 2e-4;
    request.position = q;
    request.around = world.find_object("cup")->pose.translation();
    const auto obstacles = floor_obstacles(world, 2.5);
    if (!placement.find_stand(request, world, planner, obstacles, footprint_radius(m, q)).success) continue;
    if (raised) *raised = raise;
    return world;
  }
  return table_world(m, q, ahead, cup_radius);
}

/// Where pick-and-place puts the cup: 25 cm further along the table, just above its top.
inline Eigen::Vector3d place_for(const WorldState& world) {
  return world.find_object("cup")->pose.translation() + Eigen::Vector3d(0.25, 0.0, 0.01);
}

}  // namespace taskmatrix::scenario
