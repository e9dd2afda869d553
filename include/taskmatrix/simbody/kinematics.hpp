#pragma once
/// \file kinematics.hpp
/// SimbodyKinematics<R>: a second kinematics policy, computed by Simbody (realize position,
/// station Jacobians) on the robot's multibody model. A robot selects it with
/// `using kinematics_policy = taskmatrix::simbody::SimbodyKinematics<MyRobot>;`. Slower than
/// EigenKinematics; it is an independent check of it (the two agree to 1e-9:
/// tests/skill/policies_test.cpp), and the choice of users who already trust a Simbody model.

#include <taskmatrix/simbody/dynamic_model.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <vector>

namespace taskmatrix::simbody {

/// Forward kinematics and Jacobians through Simbody, with the layout of EigenKinematics (world
/// link poses; Jacobian rows linear then angular, one column per joint).
template <class R>
struct SimbodyKinematics {
  /// A rigid transform in the robot's scalar.
  using Transform = Eigen::Transform<robot_scalar<R>, 3, Eigen::Isometry>;
  /// A point in a link's frame.
  using Point = Eigen::Matrix<robot_scalar<R>, 3, 1>;

  /// The policy's mutable data: the Simbody model with its working state, and the link poses.
  struct Data {
    /// Builds the Simbody model of `model`.
    explicit Data(const RobotModel<R>& model)
        : dynamics(model), link_pose(model.description.links.size(), Transform::Identity()) {}
    mutable DynamicModel<R> dynamics;      ///< realized at the last forward() or pose()
    std::vector<Transform> link_pose;      ///< world pose of every link at the last forward()
    mutable SimTK::Matrix frame_jacobian;  ///< Simbody's 6 x nu frame Jacobian, reused
  };

  /// World poses of every link at `q` and `base` (realizes position).
  static void forward(const RobotModel<R>&, Data& data, const JointVector<R>& q, const BasePose& base) {
    data.dynamics.set_positions(q, base);
    for (std::size_t l = 0; l < data.link_pose.size(); ++l)
      data.link_pose[l] = data.dynamics.link_pose(static_cast<int>(l)).template cast<robot_scalar<R>>();
  }
  /// The world pose of `link` as of the last forward().
  static const Transform& frame(const Data& data, int link) { return data.link_pose[static_cast<std::size_t>(link)]; }
  /// The world pose of one link at `q` and `base` (realizes position; the other poses are not copied).
  static Transform pose(const RobotModel<R>&, Data& data, int link, const JointVector<R>& q, const BasePose& base) {
    data.dynamics.set_positions(q, base);
    return data.dynamics.link_pose(link).template cast<robot_scalar<R>>();
  }
  /// Jacobian of `point` (link frame) on `link` at the state of the last forward() or pose().
  static void jacobian(const RobotModel<R>& model, const Data& data, int link, const Point& point,
                       LinkJacobian<R>& out) {
    auto& dynamics = data.dynamics;
    const Eigen::Vector3d station = dynamics.link_offset(link) * point.template cast<double>();
    dynamics.matter().calcFrameJacobian(dynamics.state(), dynamics.link_body(link).getMobilizedBodyIndex(),
                                        SimTK::Vec3(station.x(), station.y(), station.z()), data.frame_jacobian);
    out.setZero(6, model.dof());
    for (int i = 0; i < model.dof(); ++i) {
      // A mimic joint's motion goes to its leader's column, times its multiplier.
      const MimicJoint* mimic = model.mimic_of(i);
      const int column = mimic ? mimic->leader : i;
      const double rate = mimic ? mimic->multiplier : 1.0;
      const int u = dynamics.joint_body(i).getFirstUIndex(dynamics.state());
      for (int r = 0; r < 3; ++r) {
        out(r, column) += static_cast<robot_scalar<R>>(rate * data.frame_jacobian(3 + r, u));  // Simbody: angular first
        out(3 + r, column) += static_cast<robot_scalar<R>>(rate * data.frame_jacobian(r, u));
      }
    }
  }
  /// The link's pose and the Jacobian of `point` on it at `q` and `base`.
  static Transform pose_and_jacobian(const RobotModel<R>& model, Data& data, int link, const Point& point,
                                     const JointVector<R>& q, const BasePose& base, LinkJacobian<R>& out) {
    const Transform at = pose(model, data, link, q, base);
    data.link_pose[static_cast<std::size_t>(link)] = at;
    jacobian(model, data, link, point, out);
    return at;
  }
};

}  // namespace taskmatrix::simbody
