#pragma once
/// \file kinematics.hpp
/// A kinematics policy computed by Simbody (realize position, frame Jacobians) on the robot's
/// dynamic model. Slower than EigenKinematics; it exists as an independent check of it, and for
/// users who already hold a Simbody model of their robot.

#include <taskmatrix/simbody/dynamic_model.hpp>
#include <taskmatrix/skill/kinematics.hpp>

namespace taskmatrix::simbody {

/// Forward kinematics and Jacobians through Simbody, with the same results layout as
/// EigenKinematics (KinematicsData poses, LinkJacobian rows linear then angular).
template <class R>
class SimbodyKinematics {
public:
  /// Builds the Simbody model of `model`.
  explicit SimbodyKinematics(const RobotModel<R>& model) : model_(&model), dynamics_(model) {}

  /// World poses of every link at `q`, `base`.
  template <class Derived>
  void forward(const Eigen::MatrixBase<Derived>& q, const BasePose& base, KinematicsData<R>& data) {
    dynamics_.set_positions(q, base);
    for (std::size_t l = 0; l < data.link_pose.size(); ++l)
      data.link_pose[l] = dynamics_.link_pose(static_cast<int>(l)).template cast<robot_scalar<R>>();
  }

  /// Jacobian of `point` (link frame) on `link` at the configuration of the last forward().
  void jacobian(int link, const Eigen::Vector3d& point, LinkJacobian<R>& out) {
    const Eigen::Vector3d station = dynamics_.link_offset(link) * point;
    dynamics_.matter().calcFrameJacobian(dynamics_.state(), dynamics_.link_body(link).getMobilizedBodyIndex(),
                                         SimTK::Vec3(station.x(), station.y(), station.z()), frame_jacobian_);
    out.setZero(6, model_->dof());
    for (int i = 0; i < model_->dof(); ++i) {
      const int u = dynamics_.joint_body(i).getFirstUIndex(dynamics_.state());
      for (int r = 0; r < 3; ++r) {
        out(r, i) = static_cast<robot_scalar<R>>(frame_jacobian_(3 + r, u));  // Simbody: angular first
        out(3 + r, i) = static_cast<robot_scalar<R>>(frame_jacobian_(r, u));
      }
    }
  }

  /// The underlying dynamic model.
  DynamicModel<R>& dynamics() noexcept { return dynamics_; }

private:
  const RobotModel<R>* model_;
  DynamicModel<R> dynamics_;
  SimTK::Matrix frame_jacobian_;
};

}  // namespace taskmatrix::simbody
