#pragma once
/// \file recording.hpp
/// Recording<R>: what a run looked like, sample by sample. The robot's joints (as a
/// JointRecording, so the same recording can be plotted against the limits), its planar base, and
/// every world object's pose and every person's position, by name. Objects and people that appear
/// part-way through are added when they first appear; one that is gone from the world is marked
/// absent in the samples it is missing from. Written by a simulation loop between control periods
/// (it allocates); read by the replay page and the trajectory plots (viz/replay_page.hpp,
/// viz/trajectory_plot.hpp), which depend on it, never the other way round.

#include <taskmatrix/core/state.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace taskmatrix {

/// A recorded run: times and, at each, every joint's position and velocity.
template <class R>
struct JointRecording {
  std::vector<double> time;              ///< s
  std::vector<JointVector<R>> position;  ///< per sample
  std::vector<JointVector<R>> velocity;  ///< per sample
  /// Appends one sample.
  void add(double t, const JointVector<R>& q, const JointVector<R>& qd) {
    time.push_back(t);
    position.push_back(q);
    velocity.push_back(qd);
  }
};

/// A recorded run of one robot in its world.
template <class R>
struct Recording {
  /// An object seen in the world during the run: its name and its shape (as first seen).
  struct Object {
    std::string name;  ///< the world object's name
    Shape shape;       ///< its geometry
  };

  JointRecording<R> joints;     ///< time, joint positions and velocities
  std::vector<BasePose> base;   ///< the planar base, per sample
  std::vector<Object> objects;  ///< every object seen, in order of appearance
  std::vector<std::vector<std::optional<Eigen::Isometry3d>>>
      object_pose;                  ///< per sample, per object: its pose, or absent
  std::vector<std::string> people;  ///< every person seen, in order of appearance
  std::vector<std::vector<std::optional<Eigen::Vector3d>>>
      person_position;  ///< per sample, per person: where, or absent

  /// Number of samples.
  std::size_t size() const noexcept { return joints.time.size(); }
  /// True when nothing was recorded.
  bool empty() const noexcept { return joints.time.empty(); }

  /// Appends the sample at time `t`: the robot's `state` and the `world` as they are. Times must be
  /// finite and must not decrease (std::invalid_argument otherwise), so a recording always plays
  /// forwards.
  void add(double t, const RobotState<R>& state, const WorldState& world) {
    if (!std::isfinite(t)) throw std::invalid_argument("Recording::add: the time is not a finite number");
    if (!joints.time.empty() && !(t >= joints.time.back()))
      throw std::invalid_argument("Recording::add: time " + std::to_string(t) + " s is before the last sample's " +
                                  std::to_string(joints.time.back()) + " s");
    joints.add(t, state.position, state.velocity);
    base.push_back(state.base);
    for (const auto& object : world.objects)
      if (find(objects, object.name) < 0) objects.push_back({object.name, object.shape});
    for (const auto& person : world.people)
      if (find(people, person.name) < 0) people.push_back(person.name);
    std::vector<std::optional<Eigen::Isometry3d>> poses(objects.size());
    for (const auto& object : world.objects) poses[static_cast<std::size_t>(find(objects, object.name))] = object.pose;
    object_pose.push_back(std::move(poses));
    std::vector<std::optional<Eigen::Vector3d>> positions(people.size());
    for (const auto& person : world.people)
      positions[static_cast<std::size_t>(find(people, person.name))] = person.position;
    person_position.push_back(std::move(positions));
  }

  /// The pose of object `o` in sample `s`, or none when it was absent then (or not seen yet).
  std::optional<Eigen::Isometry3d> pose_of(std::size_t s, std::size_t o) const {
    const auto& poses = object_pose.at(s);
    return o < poses.size() ? poses[o] : std::nullopt;
  }
  /// The position of person `p` in sample `s`, or none when they were absent then (or not seen yet).
  std::optional<Eigen::Vector3d> position_of(std::size_t s, std::size_t p) const {
    const auto& positions = person_position.at(s);
    return p < positions.size() ? positions[p] : std::nullopt;
  }

private:
  static int find(const std::vector<Object>& list, const std::string& name) {
    for (std::size_t i = 0; i < list.size(); ++i)
      if (list[i].name == name) return static_cast<int>(i);
    return -1;
  }
  static int find(const std::vector<std::string>& list, const std::string& name) {
    for (std::size_t i = 0; i < list.size(); ++i)
      if (list[i] == name) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace taskmatrix
