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

/// The child link's frame in the parent link's frame for joint `joint` at joint positions `q`.
template <class R, class Derived>
typename KinematicsData<R>::Transform joint_transform(const JointDescription& joint,
                                                      const Eigen::MatrixBase<Derived>& q) {
  using scalar = robot_scalar<R>;
  typename KinematicsData<R>::Transform local = joint.origin.template cast<scalar>();
  if (joint.type == JointType::revolute)
    local.rotate(Eigen::AngleAxis<scalar>(q(joint.index), joint.axis.template cast<scalar>()));
  else if (joint.type == JointType::prismatic)
    local.translate(joint.axis.template cast<scalar>() * q(joint.index));
  return local;
}

/// World poses of every link for joint positions `q` and base pose `base`, into `data.link_pose`.
/// Visits the links parents-first; no allocation.
template <class R, class Derived>
void forward_kinematics(const RobotModel<R>& model, KinematicsData<R>& data, const Eigen::MatrixBase<Derived>& q,
                        const BasePose& base) {
  using scalar = robot_scalar<R>;
  const auto& links = model.description.links;
  const auto& joints = model.description.joints;
  data.link_pose[0] = base.transform(model.base.height).template cast<scalar>();
  for (std::size_t l = 1; l < links.size(); ++l) {
    const auto& joint = joints[static_cast<std::size_t>(links[l].parent_joint)];
    data.link_pose[l] = data.link_pose[static_cast<std::size_t>(joint.parent_link)] * joint_transform<R>(joint, q);
  }
}

/// World pose of one link for joint positions `q` and base pose `base`, composing only the joints
/// between it and the root (cheaper than forward_kinematics when one frame is wanted). No allocation.
template <class R, class Derived>
typename KinematicsData<R>::Transform link_pose(const RobotModel<R>& model, int link,
                                                const Eigen::MatrixBase<Derived>& q, const BasePose& base) {
  using scalar = robot_scalar<R>;
  using Transform = typename KinematicsData<R>::Transform;
  const auto& links = model.description.links;
  const auto& joints = model.description.joints;
  Transform pose = Transform::Identity();
  for (int l = link; l > 0;) {
    const auto& joint = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(l)].parent_joint)];
    pose = joint_transform<R>(joint, q) * pose;
    l = joint.parent_link;
  }
  return base.transform(model.base.height).template cast<scalar>() * pose;
}

/// A 6 x dof Jacobian: rows 0-2 linear velocity of a point, rows 3-5 angular velocity, world frame.
template <class R>
using LinkJacobian = Eigen::Matrix<robot_scalar<R>, 6, robot_dof<R>>;

/// True when joint-vector index `joint` moves `link` (it lies on the path from the root).
template <class R>
bool joint_moves_link(const RobotModel<R>& model, int joint, int link) noexcept {
  const auto& links = model.description.links;
  const auto& joints = model.description.joints;
  for (int l = link; l > 0;) {
    const auto& parent = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(l)].parent_joint)];
    if (parent.index == joint) return true;
    l = parent.parent_link;
  }
  return false;
}

/// Geometric Jacobian of the point `point` (in `link`'s frame) on `link`, in the world frame,
/// from poses already in `data` (run forward_kinematics first). Columns of joints that do not move
/// the link are zero. Allocation-free: walks from the link to the root.
template <class R, class Point>
void link_jacobian(const RobotModel<R>& model, const KinematicsData<R>& data, int link,
                   const Eigen::MatrixBase<Point>& point, LinkJacobian<R>& jacobian) {
  using scalar = robot_scalar<R>;
  using Vector3 = Eigen::Matrix<scalar, 3, 1>;
  jacobian.setZero(6, model.dof());
  const auto& links = model.description.links;
  const auto& joints = model.description.joints;
  const Vector3 p = data.link_pose[static_cast<std::size_t>(link)] * point.template cast<scalar>();
  for (int l = link; l > 0;) {
    const auto& joint = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(l)].parent_joint)];
    if (joint.type != JointType::fixed) {
      // The joint frame is the child link frame: its axis in the world is the child's rotation of it.
      const auto& frame = data.link_pose[static_cast<std::size_t>(joint.child_link)];
      const Vector3 axis = frame.linear() * joint.axis.template cast<scalar>();
      if (joint.type == JointType::revolute) {
        jacobian.template block<3, 1>(0, joint.index) = axis.cross(p - frame.translation());
        jacobian.template block<3, 1>(3, joint.index) = axis;
      } else {
        jacobian.template block<3, 1>(0, joint.index) = axis;
      }
    }
    l = joint.parent_link;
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
  /// Jacobian of a point on a link (see the free function).
  template <class Point>
  static void jacobian(const RobotModel<R>& model, const Data& data, int link, const Eigen::MatrixBase<Point>& point,
                       LinkJacobian<R>& out) {
    link_jacobian(model, data, link, point, out);
  }
};

}  // namespace taskmatrix
