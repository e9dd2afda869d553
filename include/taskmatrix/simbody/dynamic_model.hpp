#pragma once
/// \file dynamic_model.hpp
/// DynamicModel<R>: the robot's Simbody multibody system, built from its description (the same
/// URDF the kinematics read; nothing is written twice). Links joined by fixed joints are merged
/// into one body with their mass properties combined; the planar base is a Planar mobilizer; a
/// URDF mimic joint is a CoordinateCoupler constraint on its leader.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/motion/retiming.hpp>
#include <taskmatrix/simbody/detail/include_simbody.hpp>
#include <taskmatrix/simbody/fwd.hpp>

#include <Eigen/Geometry>

#include <vector>

namespace taskmatrix::simbody {

namespace detail {
inline SimTK::Transform to_simbody(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r(i, j);
  return SimTK::Transform(SimTK::Rotation(m, true),
                          SimTK::Vec3(t.translation().x(), t.translation().y(), t.translation().z()));
}

inline Eigen::Isometry3d to_eigen(const SimTK::Transform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = t.R().asMat33()(i, j);
    out.translation()(i) = t.p()[i];
  }
  return out;
}
}  // namespace detail

/// A Simbody model of robot `R`: system, matter, gravity and a default state. Not copyable
/// (Simbody subsystems refer to their system).
template <class R>
class DynamicModel {
public:
  /// Builds the multibody system for `model` with gravity `gravity` (m/s^2, along -z).
  explicit DynamicModel(const RobotModel<R>& model, double gravity = 9.81)
      : model_(&model), matter_(system_), forces_(system_), gravity_(forces_, matter_, SimTK::Vec3(0, 0, -gravity)) {
    const auto& links = model.description.links;
    const auto& joints = model.description.joints;
    const std::size_t n = links.size();
    link_body_.assign(n, -1);
    link_offset_.assign(n, Eigen::Isometry3d::Identity());

    // Which body each link belongs to: the nearest ancestor reached through a moving joint.
    std::vector<int> body_root;  // link that starts each body
    for (std::size_t l = 0; l < n; ++l) {
      const int j = links[l].parent_joint;
      if (j < 0 || joints[static_cast<std::size_t>(j)].type != JointType::fixed) {
        link_body_[l] = static_cast<int>(body_root.size());
        body_root.push_back(static_cast<int>(l));
      } else {
        const auto& joint = joints[static_cast<std::size_t>(j)];
        link_body_[l] = link_body_[static_cast<std::size_t>(joint.parent_link)];
        link_offset_[l] = link_offset_[static_cast<std::size_t>(joint.parent_link)] * joint.origin;
      }
    }
    // Mass properties of each body, about the body origin.
    std::vector<double> mass(body_root.size(), 0.0);
    std::vector<Eigen::Vector3d> first_moment(body_root.size(), Eigen::Vector3d::Zero());
    std::vector<Eigen::Matrix3d> inertia(body_root.size(), Eigen::Matrix3d::Zero());
    for (std::size_t l = 0; l < n; ++l) {
      const auto& inertial = links[l].inertial;
      const auto b = static_cast<std::size_t>(link_body_[l]);
      const Eigen::Vector3d c = link_offset_[l] * inertial.com;
      const Eigen::Matrix3d rotation = link_offset_[l].linear();
      mass[b] += inertial.mass;
      first_moment[b] += inertial.mass * c;
      inertia[b] += rotation * inertial.inertia * rotation.transpose() +
                    inertial.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    }
    auto mass_properties = [&](std::size_t b) {
      const Eigen::Vector3d com = mass[b] > 0 ? Eigen::Vector3d(first_moment[b] / mass[b]) : Eigen::Vector3d::Zero();
      const Eigen::Matrix3d& i = inertia[b];
      return SimTK::MassProperties(
          mass[b], SimTK::Vec3(com.x(), com.y(), com.z()),
          SimTK::Inertia(SimTK::Vec3(i(0, 0), i(1, 1), i(2, 2)), SimTK::Vec3(i(0, 1), i(0, 2), i(1, 2))));
    };

    bodies_.reserve(body_root.size());
    joint_body_.assign(static_cast<std::size_t>(model.dof()), -1);
    for (std::size_t b = 0; b < body_root.size(); ++b) {
      const auto l = static_cast<std::size_t>(body_root[b]);
      const SimTK::Body::Rigid body(mass_properties(b));
      if (links[l].parent_joint < 0) {
        // The planar base: rotation about z, then x and y, on a frame `height` above the floor.
        SimTK::MobilizedBody::Planar base(matter_.updGround(), SimTK::Transform(SimTK::Vec3(0, 0, model.base.height)),
                                          body, SimTK::Transform());
        bodies_.push_back(base);
        continue;
      }
      const auto& joint = joints[static_cast<std::size_t>(links[l].parent_joint)];
      const auto parent_link = static_cast<std::size_t>(joint.parent_link);
      SimTK::MobilizedBody& parent = bodies_[static_cast<std::size_t>(link_body_[parent_link])];
      const Eigen::Isometry3d parent_to_joint = link_offset_[parent_link] * joint.origin;
      const SimTK::UnitVec3 axis(joint.axis.x(), joint.axis.y(), joint.axis.z());
      // Pin turns about the z axis of its frames, Slider moves along x: align that axis with the
      // joint's, on both sides, so the child body frame is the URDF joint frame.
      const SimTK::CoordinateAxis moving_axis =
          joint.type == JointType::revolute ? SimTK::CoordinateAxis(SimTK::ZAxis) : SimTK::CoordinateAxis(SimTK::XAxis);
      const SimTK::Rotation align(axis, moving_axis);
      const SimTK::Transform X_PF = detail::to_simbody(parent_to_joint) * SimTK::Transform(align);
      const SimTK::Transform X_BM(align);
      if (joint.type == JointType::revolute)
        bodies_.push_back(SimTK::MobilizedBody::Pin(parent, X_PF, body, X_BM));
      else
        bodies_.push_back(SimTK::MobilizedBody::Slider(parent, X_PF, body, X_BM));
      joint_body_[static_cast<std::size_t>(joint.index)] = static_cast<int>(b);
    }
    // A mimic joint is a linkage: q_follower - multiplier * q_leader - offset = 0, held by Simbody.
    for (const auto& mimic : model.mimics) {
      SimTK::Vector coefficients(3);
      coefficients[0] = 1;
      coefficients[1] = -mimic.multiplier;
      coefficients[2] = -mimic.offset;
      const std::vector<SimTK::MobilizedBodyIndex> bodies{joint_body(mimic.follower).getMobilizedBodyIndex(),
                                                          joint_body(mimic.leader).getMobilizedBodyIndex()};
      const std::vector<SimTK::MobilizerQIndex> coordinates{SimTK::MobilizerQIndex(0), SimTK::MobilizerQIndex(0)};
      SimTK::Constraint::CoordinateCoupler(matter_, new SimTK::Function::Linear(coefficients), bodies, coordinates);
    }
    state_ = system_.realizeTopology();
  }

  DynamicModel(const DynamicModel&) = delete;
  DynamicModel& operator=(const DynamicModel&) = delete;

  /// The multibody system.
  SimTK::MultibodySystem& system() noexcept { return system_; }
  /// Its matter subsystem.
  SimTK::SimbodyMatterSubsystem& matter() noexcept { return matter_; }
  /// Its force subsystem (gravity is in it); add forces here, then call realize_topology().
  SimTK::GeneralForceSubsystem& forces() noexcept { return forces_; }
  /// The working state.
  SimTK::State& state() noexcept { return state_; }
  /// Rebuilds the working state after forces or measures were added to system(); returns it.
  SimTK::State& realize_topology() {
    state_ = system_.realizeTopology();
    return state_;
  }
  /// Number of Simbody bodies (links merged across fixed joints; ground excluded).
  int body_count() const noexcept { return static_cast<int>(bodies_.size()); }
  /// The mobilized body of joint-vector index `joint`.
  const SimTK::MobilizedBody& joint_body(int joint) const {
    return bodies_.at(static_cast<std::size_t>(joint_body_.at(static_cast<std::size_t>(joint))));
  }
  /// The mobilized body of the base (root link).
  const SimTK::MobilizedBody& base_body() const { return bodies_.front(); }

  /// Joint-vector entry `i` of `v` as Simbody is given it: a mimic joint's position (or, with
  /// `rate`, its velocity or acceleration) from its leader's; any other joint's own.
  template <class Vector>
  double joint_value(const Vector& v, int i, bool rate = false) const {
    if (const MimicJoint* mimic = model_->mimic_of(i))
      return mimic->multiplier * static_cast<double>(v(mimic->leader)) + (rate ? 0.0 : mimic->offset);
    return static_cast<double>(v(i));
  }

  /// Sets joint positions, velocities and the base from `state` and realizes to velocity stage.
  /// A mimic joint is set from its leader.
  void set_state(const RobotState<R>& state) {
    set_positions(state.position, state.base);
    for (int i = 0; i < model_->dof(); ++i) joint_body(i).setOneU(state_, 0, joint_value(state.velocity, i, true));
    system_.realize(state_, SimTK::Stage::Velocity);
  }

  /// Sets joint positions and the base pose and realizes to position stage (a mimic joint from its leader).
  template <class Derived>
  void set_positions(const Eigen::MatrixBase<Derived>& q, const BasePose& base) {
    const SimTK::MobilizedBody& root = base_body();
    root.setOneQ(state_, 0, base.yaw);
    root.setOneQ(state_, 1, base.x);
    root.setOneQ(state_, 2, base.y);
    for (int i = 0; i < model_->dof(); ++i) joint_body(i).setOneQ(state_, 0, joint_value(q, i));
    system_.realize(state_, SimTK::Stage::Position);
  }

  /// The mobilized body that carries link `link` (links behind fixed joints share one).
  const SimTK::MobilizedBody& link_body(int link) const {
    return bodies_.at(static_cast<std::size_t>(link_body_.at(static_cast<std::size_t>(link))));
  }
  /// Pose of link `link`'s frame in the frame of link_body(link).
  const Eigen::Isometry3d& link_offset(int link) const { return link_offset_.at(static_cast<std::size_t>(link)); }

  /// World pose of link `link` (description index) at the realized state.
  Eigen::Isometry3d link_pose(int link) const {
    const auto l = static_cast<std::size_t>(link);
    const SimTK::MobilizedBody& body = bodies_.at(static_cast<std::size_t>(link_body_.at(l)));
    return detail::to_eigen(body.getBodyTransform(state_)) * link_offset_[l];
  }

  /// Joint efforts (N m or N) that give joint accelerations `qdd` at positions `q` and velocities
  /// `qd`, against gravity and every force in the system, with the planar base held still.
  /// Uses the working state (its base pose is kept; gravity does not depend on it). A mimic joint
  /// moves with its leader; its effort is what its own joint must exert.
  template <class Vector>
  void inverse_dynamics(const Vector& q, const Vector& qd, const Vector& qdd, Vector& tau) {
    const int n = model_->dof();
    for (int i = 0; i < n; ++i) {
      joint_body(i).setOneQ(state_, 0, joint_value(q, i));
      joint_body(i).setOneU(state_, 0, joint_value(qd, i, true));
    }
    for (int k = 0; k < 3; ++k) base_body().setOneU(state_, k, 0.0);
    system_.realize(state_, SimTK::Stage::Dynamics);
    udot_.resize(state_.getNU());
    udot_ = 0;
    for (int i = 0; i < n; ++i) udot_[joint_body(i).getFirstUIndex(state_)] = joint_value(qdd, i, true);
    matter_.calcResidualForceIgnoringConstraints(state_, system_.getMobilityForces(state_, SimTK::Stage::Dynamics),
                                                 system_.getRigidBodyForces(state_, SimTK::Stage::Dynamics), udot_,
                                                 residual_);
    for (int i = 0; i < n; ++i)
      tau(i) = static_cast<typename Vector::Scalar>(residual_[joint_body(i).getFirstUIndex(state_)]);
  }

  /// inverse_dynamics() as a function for retime_to_limits (it refers to this model).
  InverseDynamicsFunction<R> inverse_dynamics_function() {
    return [this](const JointVector<R>& q, const JointVector<R>& qd, const JointVector<R>& qdd, JointVector<R>& tau) {
      inverse_dynamics(q, qd, qdd, tau);
    };
  }

  /// Total mass of the system, kg.
  double total_mass() const { return matter_.calcSystemMass(state_); }

private:
  const RobotModel<R>* model_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::Force::Gravity gravity_;
  std::vector<SimTK::MobilizedBody> bodies_;
  std::vector<int> link_body_;
  std::vector<Eigen::Isometry3d> link_offset_;
  std::vector<int> joint_body_;
  SimTK::State state_;
  SimTK::Vector udot_;
  SimTK::Vector residual_;
};

}  // namespace taskmatrix::simbody
