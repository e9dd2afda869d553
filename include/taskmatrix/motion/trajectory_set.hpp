#pragma once
/// \file trajectory_set.hpp
/// A motion (paper III-C): a named set of joint-space trajectories for one or more chains, stored
/// apart from the tasks that play it, scaled and mirrored as a whole.

#include <taskmatrix/motion/joint_trajectory.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace taskmatrix {

/// A named group of trajectories that play together (`wave` for the right arm).
template <class R>
class TrajectorySet {
public:
  /// An empty set.
  TrajectorySet() = default;
  /// A set of trajectories; throws ModelError when two of them drive one joint.
  TrajectorySet(std::string name, std::vector<JointTrajectory<R>> trajectories)
      : name_(std::move(name)), trajectories_(std::move(trajectories)) {
    std::vector<int> seen;
    for (const auto& trajectory : trajectories_) {
      for (int joint : trajectory.joints()) {
        if (std::find(seen.begin(), seen.end(), joint) != seen.end())
          throw ModelError("trajectory set '" + name_ + "' drives joint " + std::to_string(joint) + " twice");
        seen.push_back(joint);
      }
      chains_ |= trajectory.chains();
    }
  }

  /// The motion's name.
  const std::string& name() const noexcept { return name_; }
  /// Its trajectories.
  const std::vector<JointTrajectory<R>>& trajectories() const noexcept { return trajectories_; }
  /// The chains it drives.
  ChainSet chains() const noexcept { return chains_; }
  /// The longest trajectory's duration (a period, for periodic motions).
  double duration() const noexcept {
    double d = 0;
    for (const auto& t : trajectories_) d = std::max(d, t.duration());
    return d;
  }
  /// True when every trajectory is periodic.
  bool periodic() const noexcept {
    return !trajectories_.empty() && std::all_of(trajectories_.begin(), trajectories_.end(),
                                                 [](const auto& t) { return t.boundary() == Boundary::periodic; });
  }

  /// Evaluates every trajectory at `t` into full-size vectors (see JointTrajectory::evaluate).
  template <class Q, class V, class A>
  void evaluate(double t, Eigen::MatrixBase<Q>& q, Eigen::MatrixBase<V>& qd, Eigen::MatrixBase<A>& qdd) const {
    for (const auto& trajectory : trajectories_) trajectory.evaluate(t, q, qd, qdd);
  }

  /// The whole set `factor` times slower, keeping its trajectories in step.
  TrajectorySet time_scaled(double factor) const {
    std::vector<JointTrajectory<R>> scaled;
    for (const auto& t : trajectories_) scaled.push_back(t.time_scaled(factor));
    return TrajectorySet(name_, std::move(scaled));
  }
  /// The whole set over `duration` seconds (one period, for periodic motions).
  TrajectorySet with_duration(double duration) const { return time_scaled(duration / this->duration()); }

  /// The set on the mirrored chains.
  TrajectorySet mirrored(const RobotModel<R>& model) const {
    std::vector<JointTrajectory<R>> out;
    for (const auto& t : trajectories_) out.push_back(t.mirrored(model));
    return TrajectorySet(name_, std::move(out));
  }

private:
  std::string name_;
  std::vector<JointTrajectory<R>> trajectories_;
  ChainSet chains_;
};

}  // namespace taskmatrix
