#pragma once
/// \file state.hpp
/// Robot state and world state as plain values.

#include <taskmatrix/core/chain_set.hpp>
#include <taskmatrix/core/geometry.hpp>
#include <taskmatrix/core/robot_model.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace taskmatrix {

/// The planar base pose: position on the floor and heading.
struct BasePose {
  double x = 0;    ///< m
  double y = 0;    ///< m
  double yaw = 0;  ///< rad, about the vertical

  /// The root link frame in the world, `height` above the floor.
  Eigen::Isometry3d transform(double height) const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(x, y, height);
    t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return t;
  }
};

/// The planar base velocity, in the base frame (forward, left, turn).
struct BaseVelocity {
  double forward = 0;  ///< m/s along the base x axis
  double left = 0;     ///< m/s along the base y axis
  double turn = 0;     ///< rad/s about the vertical
};

/// Joint positions, velocities and accelerations plus the base: everything a condition of the
/// robot's body reads. Sized once from the model.
template <class R>
struct RobotState {
  /// One value per joint.
  using Vector = JointVector<R>;
  Vector position;             ///< rad or m
  Vector velocity;             ///< per s
  Vector acceleration;         ///< per s^2
  BasePose base;               ///< planar base pose
  BaseVelocity base_velocity;  ///< planar base velocity

  /// A state at rest with every joint at zero (clamped into its limits).
  explicit RobotState(const RobotModel<R>& model)
      : position(model.constant(0).cwiseMax(model.lower).cwiseMin(model.upper)),
        velocity(model.constant(0)),
        acceleration(model.constant(0)) {}
};

/// An object in the world: something to grasp, an obstacle, a table.
struct WorldObject {
  std::string name;                                        ///< unique name
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< shape frame in the world
  Shape shape;                                             ///< geometry
  std::optional<ChainId> held_by;                          ///< the hand holding it, if any
  /// when held: its pose in the frame of the hand's parent link
  Eigen::Isometry3d grip = Eigen::Isometry3d::Identity();
};

/// A person the robot may face or greet.
struct Person {
  std::string name;                                    ///< unique name
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< in the world
};

/// Everything outside the robot that conditions and tasks read.
struct WorldState {
  std::vector<WorldObject> objects;  ///< objects and obstacles
  std::vector<Person> people;        ///< people

  /// The object called `name`, or nullptr.
  const WorldObject* find_object(std::string_view name) const noexcept {
    for (const auto& object : objects)
      if (object.name == name) return &object;
    return nullptr;
  }
  /// The object called `name`, or nullptr.
  WorldObject* find_object(std::string_view name) noexcept {
    for (auto& object : objects)
      if (object.name == name) return &object;
    return nullptr;
  }
  /// The person called `name`, or nullptr.
  const Person* find_person(std::string_view name) const noexcept {
    for (const auto& person : people)
      if (person.name == name) return &person;
    return nullptr;
  }
  /// The object held by `hand`, or nullptr.
  const WorldObject* held_by(ChainId hand) const noexcept {
    for (const auto& object : objects)
      if (object.held_by && *object.held_by == hand) return &object;
    return nullptr;
  }
};

}  // namespace taskmatrix
