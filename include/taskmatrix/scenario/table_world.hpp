#pragma once
/// \file table_world.hpp
/// The pick-and-place world of the scenario layer (docs/scenarios.md): a table beside the robot's
/// right arm with a cup on it and a vase behind the cup, placed from the robot's own shoulder, so
/// it suits any robot with a `rightarm` chain. Used by the demos, the tests that run them and the
/// `taskmatrix` program's `table` command. Core headers only (no FCL, no planner).

#include <taskmatrix/core/posture.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <Eigen/Geometry>

namespace taskmatrix::scenario {

/// The pick-and-place world: a table along the robot's right side, `ahead` metres further
/// forward, a cup standing on it level with the right shoulder and 25 cm outboard of it (where
/// the humanoid's five-joint arm can take it from above), and a vase on the table just behind the
/// cup, which the arm must keep clear of. `cup_radius`: 14 mm fits the hand; 8 cm does not.
/// objects: table, cup, vase. The shoulder is where it is at joint positions `q`, the base at the origin.
template <class R>
WorldState table_world(const RobotModel<R>& m, const JointVector<R>& q, double ahead, double cup_radius = 0.014) {
  const int first = m.chains[m.chains.at("rightarm")].joints.front();
  const int shoulder =
      m.description.joints[static_cast<std::size_t>(m.joint_of_index[static_cast<std::size_t>(first)])].child_link;
  const Eigen::Vector3d s = pose_of_link(m, shoulder, q, BasePose{}).translation();
  const Eigen::Vector3d cup(s.x() + ahead, s.y() - 0.25, 0.6 * s.z());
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
WorldState table_world(const RobotModel<R>& m, const Posture<R>& rest, double ahead, double cup_radius = 0.014) {
  JointVector<R> q = m.constant(0);
  rest.apply_to(q);
  return table_world(m, q, ahead, cup_radius);
}

/// Where pick-and-place puts the cup: 25 cm further along the table, just above its top.
inline Eigen::Vector3d place_for(const WorldState& world) {
  return world.find_object("cup")->pose.translation() + Eigen::Vector3d(0.25, 0.0, 0.01);
}

}  // namespace taskmatrix::scenario
