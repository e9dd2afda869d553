#pragma once
/// \file kinematics.hpp
/// The fast kinematics policy: forward kinematics of every link in one pass over the tree, in
/// plain Eigen, allocation-free once its data is sized.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>

#include <Eigen/Geometry>

#include <vector>

namespace taskmatrix {

/// Mutable results of the kinematics algorithms for one robot (the Pinocchio `Data`), sized once.
template <class R>
struct KinematicsData {
  /// A rigid transform in the robot's scalar.
  using Transform = Eigen::Transform<robot_scalar<R>, 3, Eigen::Isometry>;
  std::vector<Transform> link_pose;  ///< world pose of every link, indexed like the description

  /// Sizes the data for `model`.
  explicit KinematicsData(const RobotModel<R>& model)
      : link_pose(model.description.links.size(), Transform::Identity()) {}
};

/// World poses of every link for joint positions `q` and base pose `base`, into `data.link_pose`.
/// Visits the links parents-first; no allocation.
template <class R, class Derived>
void forward_kinematics(const RobotModel<R>& model, KinematicsData<R>& data, const Eigen::MatrixBase<Derived>& q,
                        const BasePose& base) {
  using scalar = robot_scalar<R>;
  using Transform = typename KinematicsData<R>::Transform;
  using Vector3 = Eigen::Matrix<scalar, 3, 1>;
  const auto& links = model.description.links;
  const auto& joints = model.description.joints;
  data.link_pose[0] = base.transform(model.base.height).template cast<scalar>();
  for (std::size_t l = 1; l < links.size(); ++l) {
    const auto& joint = joints[static_cast<std::size_t>(links[l].parent_joint)];
    Transform pose = data.link_pose[static_cast<std::size_t>(joint.parent_link)] * joint.origin.template cast<scalar>();
    if (joint.type == JointType::revolute) {
      const Vector3 axis = joint.axis.template cast<scalar>();
      pose.rotate(Eigen::AngleAxis<scalar>(q(joint.index), axis));
    } else if (joint.type == JointType::prismatic) {
      const Vector3 axis = joint.axis.template cast<scalar>();
      pose.translate(axis * q(joint.index));
    }
    data.link_pose[l] = pose;
  }
}

/// The kinematics policy over plain Eigen: the default for every robot.
template <class R>
struct EigenKinematics {
  /// The policy's mutable data.
  using Data = KinematicsData<R>;
  /// Forward kinematics of every link (see the free function).
  template <class Derived>
  static void forward(const RobotModel<R>& model, Data& data, const Eigen::MatrixBase<Derived>& q,
                      const BasePose& base) {
    forward_kinematics(model, data, q, base);
  }
};

}  // namespace taskmatrix
