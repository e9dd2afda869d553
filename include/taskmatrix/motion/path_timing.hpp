#pragma once
/// \file path_timing.hpp
/// Time-parameterizes a geometric path (a planner's way-points) so that it is followed exactly:
/// straight joint-space segments, at rest at every way-point, each segment as short as the
/// velocity and acceleration limits of its joints allow. Effort limits are then a matter for
/// retime_to_limits().

#include <taskmatrix/motion/joint_trajectory.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace taskmatrix {

/// Peak speed of the quintic rest-to-rest profile, in units of (distance / duration).
inline constexpr double quintic_peak_velocity = 15.0 / 8.0;
/// Peak acceleration of the quintic rest-to-rest profile, in units of (distance / duration^2).
inline constexpr double quintic_peak_acceleration = 5.773502691896258;  // 10 / sqrt(3)

/// A trajectory of the joints of `chains` through `waypoints` (full joint vectors), following the
/// straight segments between them exactly. Way-points that repeat the previous one are dropped.
/// Throws ModelError for fewer than one distinct segment's worth of input or an out-of-limit way-point.
template <class R>
JointTrajectory<R> time_path(const RobotModel<R>& model, ChainSet chains,
                             const std::vector<JointVector<R>>& waypoints) {
  std::vector<int> joints;
  chains.for_each([&](ChainId id) {
    for (int joint : model.chains[id].joints) joints.push_back(joint);
  });
  if (joints.empty()) throw ModelError("time_path: the chains have no joints");
  std::vector<const JointVector<R>*> kept;
  for (const auto& waypoint : waypoints) {
    for (int joint : joints)
      if (waypoint(joint) < model.lower(joint) - 1e-9 || waypoint(joint) > model.upper(joint) + 1e-9)
        throw ModelError("time_path: a way-point puts joint '" + model.joint_names[static_cast<std::size_t>(joint)] +
                         "' outside its limits");
    double distance = kept.empty() ? 1.0 : 0.0;
    for (int joint : joints)
      if (!kept.empty())
        distance = std::max(distance, std::abs(static_cast<double>(waypoint(joint) - (*kept.back())(joint))));
    if (distance > 1e-12) kept.push_back(&waypoint);
  }
  if (kept.size() == 1) kept.push_back(kept.front());  // already there: a rest trajectory of minimal length
  std::vector<double> times{0.0};
  typename JointTrajectory<R>::Matrix positions(static_cast<Eigen::Index>(joints.size()),
                                                static_cast<Eigen::Index>(kept.size()));
  for (std::size_t c = 0; c < kept.size(); ++c) {
    for (std::size_t j = 0; j < joints.size(); ++j)
      positions(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(c)) = (*kept[c])(joints[j]);
    if (c == 0) continue;
    double duration = 1e-3;  // a segment with no motion still takes a control tick
    for (int joint : joints) {
      const double delta = std::abs(static_cast<double>((*kept[c])(joint) - (*kept[c - 1])(joint)));
      duration =
          std::max({duration, quintic_peak_velocity * delta / static_cast<double>(model.max_velocity(joint)),
                    std::sqrt(quintic_peak_acceleration * delta / static_cast<double>(model.max_acceleration(joint)))});
    }
    times.push_back(times.back() + duration);
  }
  return JointTrajectory<R>(chains, std::move(joints), std::move(times), std::move(positions),
                            Interpolation::stop_at_waypoints, Boundary::rest);
}

}  // namespace taskmatrix
