#pragma once
/// \file operational_trajectory.hpp
/// Operational-space trajectories: the pose of one link over time (the paper's "motion descriptor":
/// segment positions and orientations rather than joint angles, so the same motion fits robots of
/// different structure). Position is a C2 cubic spline through the key poses; orientation turns
/// along the shortest arc between consecutive key orientations with a quintic ease, at rest at
/// every key. A robot plays it through inverse kinematics.

#include <taskmatrix/motion/joint_trajectory.hpp>

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace taskmatrix {

namespace detail {
struct CartesianPoint {  // x, y, z as a 3-"joint" robot, so the spline code is shared
  struct None {};
  using scalar = double;
  static constexpr int dof = 3;
  static constexpr std::string_view name = "point";
  static constexpr std::array<std::string_view, 3> joint_names = {"x", "y", "z"};
  using kinematics_policy = None;
  using collision_policy = None;
  using dynamics_policy = None;
};
}  // namespace detail

/// The pose of a named link over time.
class OperationalTrajectory {
public:
  /// An empty trajectory.
  OperationalTrajectory() = default;
  /// Key poses of `link` at `times` (strictly increasing from 0). Throws ModelError on bad input.
  OperationalTrajectory(std::string link, std::vector<double> times, std::vector<Eigen::Isometry3d> poses)
      : link_(std::move(link)), times_(std::move(times)), poses_(std::move(poses)) {
    if (poses_.size() != times_.size()) throw ModelError("operational trajectory: one pose per time");
    Eigen::MatrixXd positions(3, static_cast<Eigen::Index>(poses_.size()));
    for (std::size_t k = 0; k < poses_.size(); ++k)
      positions.col(static_cast<Eigen::Index>(k)) = poses_[k].translation();
    position_ = JointTrajectory<detail::CartesianPoint>(ChainSet{}, {0, 1, 2}, times_, positions, Interpolation::cubic,
                                                        Boundary::rest);
    for (auto& pose : poses_) pose.linear() = Eigen::Quaterniond(pose.linear()).normalized().toRotationMatrix();
  }

  /// The link it moves.
  const std::string& link() const noexcept { return link_; }
  /// Key times.
  const std::vector<double>& times() const noexcept { return times_; }
  /// Key poses.
  const std::vector<Eigen::Isometry3d>& poses() const noexcept { return poses_; }
  /// Duration, s.
  double duration() const noexcept { return times_.empty() ? 0 : times_.back(); }

  /// The link pose at `t` (held at the ends), with its linear and angular velocity in the world.
  Eigen::Isometry3d pose(double t, Eigen::Vector3d* linear_velocity = nullptr,
                         Eigen::Vector3d* angular_velocity = nullptr) const {
    Eigen::Vector3d p, v, a;
    position_.evaluate(t, p, v, a);
    const double tc = std::clamp(t, 0.0, duration());
    auto it = std::upper_bound(times_.begin(), times_.end(), tc);
    std::size_t k = it == times_.begin() ? 0 : static_cast<std::size_t>(it - times_.begin()) - 1;
    k = std::min(k, times_.size() - 2);
    const double h = times_[k + 1] - times_[k];
    const double u = (tc - times_[k]) / h;
    const double s = quintic_ease(u);  // at rest at both keys
    const double ds = quintic_ease_rate(u) / h;
    const Eigen::Quaterniond q0(poses_[k].linear()), q1(poses_[k + 1].linear());
    const Eigen::AngleAxisd step(q1 * q0.conjugate());
    double angle = step.angle();
    Eigen::Vector3d axis = step.axis();
    if (angle > M_PI) {
      angle = 2 * M_PI - angle;
      axis = -axis;
    }  // the short way round
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.translation() = p;
    out.linear() = (Eigen::AngleAxisd(s * angle, axis) * q0).toRotationMatrix();
    if (linear_velocity) *linear_velocity = (t < 0 || t > duration()) ? Eigen::Vector3d::Zero() : v;
    if (angular_velocity)
      *angular_velocity = (t < 0 || t > duration()) ? Eigen::Vector3d::Zero() : Eigen::Vector3d(ds * angle * axis);
    return out;
  }

  /// The same motion `factor` times slower.
  OperationalTrajectory time_scaled(double factor) const {
    if (!(factor > 0)) throw ModelError("time scale factor must be positive");
    std::vector<double> times = times_;
    for (double& t : times) t *= factor;
    return OperationalTrajectory(link_, std::move(times), poses_);
  }

  /// The mirror image through the robot's sagittal (x-z) plane, on the link `mirrored_link`.
  OperationalTrajectory mirrored(std::string mirrored_link) const {
    const Eigen::Matrix3d reflect = Eigen::Vector3d(1, -1, 1).asDiagonal();
    std::vector<Eigen::Isometry3d> poses = poses_;
    for (auto& pose : poses) {
      pose.translation() = reflect * pose.translation();
      pose.linear() = reflect * pose.linear() * reflect;  // a mirrored frame, kept right-handed
    }
    return OperationalTrajectory(std::move(mirrored_link), times_, std::move(poses));
  }

private:
  std::string link_;
  std::vector<double> times_;
  std::vector<Eigen::Isometry3d> poses_;
  JointTrajectory<detail::CartesianPoint> position_;
};

}  // namespace taskmatrix
