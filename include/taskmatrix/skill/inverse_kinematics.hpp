#pragma once
/// \file inverse_kinematics.hpp
/// Inverse kinematics for one link: position, full pose, or position plus approach direction, by
/// damped least squares over the joints of some chains, within joint limits, warm-started.
/// When the goal is out of reach (a 5-joint arm asked for a full 6-D pose) it returns the
/// closest configuration it found and says how far off it is. With the planar base as three more
/// unknowns (solve_with_base), it also says where to stand for a pose the joints alone cannot take.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace taskmatrix {

/// What an IK goal constrains.
enum class IkGoalKind {
  position,           ///< the point reaches the target position
  pose,               ///< position and full orientation of the link frame
  position_approach,  ///< position, and the link's approach axis points along a direction
};

/// An IK goal for a point on a link.
struct IkGoal {
  IkGoalKind kind = IkGoalKind::position;                          ///< what is constrained
  int link = -1;                                                   ///< description link index
  Eigen::Vector3d point = Eigen::Vector3d::Zero();                 ///< the point, in the link frame
  Eigen::Vector3d position = Eigen::Vector3d::Zero();              ///< target position, world
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();       ///< pose: target link orientation, world
  Eigen::Vector3d approach_axis = Eigen::Vector3d::UnitZ();        ///< approach: the link axis, link frame
  Eigen::Vector3d approach_direction = -Eigen::Vector3d::UnitZ();  ///< approach: where it must point, world
};

/// Solver settings.
struct IkOptions {
  int max_iterations = 300;          ///< iterations before giving up
  double position_tolerance = 1e-5;  ///< m
  double angle_tolerance = 1e-4;     ///< rad
  double orientation_weight = 0.3;   ///< metres per radian: trades orientation against position error
  double damping = 1e-3;             ///< base damping of the least-squares step
  double max_step = 0.2;             ///< rad (or m) per joint per iteration
  double time_budget = 0;            ///< s; stop with the best found so far after this long (0: no limit)
  bool random_restarts = true;       ///< with a time budget: restart from random configurations while time remains
  unsigned seed = 1;                 ///< seed of the restarts' random configurations
  /// solve_with_base: m (or rad of turn) of base per unit of step; below 1 a base move costs more than a joint move
  double base_scale = 0.3;
};

/// The answer: the best configuration found and how far it is from the goal.
template <class R>
struct IkResult {
  JointVector<R> position;    ///< full joint vector (joints outside the chains unchanged)
  bool converged = false;     ///< within both tolerances
  double position_error = 0;  ///< m, at `position`
  double angle_error = 0;     ///< rad (pose: rotation angle; approach: angle between axes)
  int iterations = 0;         ///< iterations used
};

/// The answer of an IK solve that moves the planar base too: the joints, and where the base stands.
template <class R>
struct BaseIkResult : IkResult<R> {
  BasePose base;  ///< the base pose at `position` (yaw in [-pi, pi])
};

/// Sets the `joints` of `q` to uniformly random positions within their limits (within [-pi, pi]
/// where a limit is infinite), drawing one number from `rng` per joint, in order.
template <class R, class Rng>
void randomise_joints(const RobotModel<R>& model, const std::vector<int>& joints, JointVector<R>& q, Rng& rng) {
  for (int joint : joints) {
    const double lo =
        std::isfinite(static_cast<double>(model.lower(joint))) ? static_cast<double>(model.lower(joint)) : -M_PI;
    const double hi =
        std::isfinite(static_cast<double>(model.upper(joint))) ? static_cast<double>(model.upper(joint)) : M_PI;
    q(joint) = static_cast<robot_scalar<R>>(std::uniform_real_distribution<double>(lo, hi)(rng));
  }
}

/// IK for robot `R` over the joints of a set of chains; holds its workspace, so repeated solves do
/// not allocate.
template <class R>
class InverseKinematics {
public:
  /// A solver for `model` moving the joints of `chains` (other joints stay as seeded).
  InverseKinematics(const RobotModel<R>& model, ChainSet chains) : model_(&model), data_(model) {
    chains.for_each([&](ChainId id) {
      for (int joint : model.chains[id].joints) joints_.push_back(joint);
    });
    if (joints_.empty()) throw ModelError("inverse kinematics needs chains with joints");
    jacobian_.setZero(6, model.dof());
  }

  /// The joints it moves.
  const std::vector<int>& joints() const noexcept { return joints_; }

  /// Solves from `seed` (full joint vector) with the base at `base`. With a time budget and
  /// random restarts on, a stalled descent restarts from a random configuration of the chains'
  /// joints (as TRAC-IK does), keeping the best answer found.
  IkResult<R> solve(const IkGoal& goal, const JointVector<R>& seed, const BasePose& base = {},
                    const IkOptions& options = {}) {
    const auto started = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };
    IkResult<R> best = descend(goal, seed, base, options, started);
    if (!(options.time_budget > 0) || !options.random_restarts) return best;
    std::mt19937 rng(options.seed);
    const auto& m = *model_;
    int iterations = best.iterations;
    while (!best.converged && elapsed() < options.time_budget) {
      JointVector<R> restart = seed;
      randomise_joints(m, joints_, restart, rng);
      IkResult<R> next = descend(goal, restart, base, options, started);
      iterations += next.iterations;
      if (cost_of(next, options) < cost_of(best, options)) best = next;
    }
    best.iterations = iterations;
    return best;
  }

  /// Solves a pose goal (position and full orientation; other kinds throw ModelError) over the
  /// joints and the planar base together, by damped least squares from `seed` and `base`: how to
  /// stand and hold the chains so that the goal link takes the goal pose. The base moves along x,
  /// along y and turns about the vertical; a base move costs more than a joint move
  /// (IkOptions::base_scale), so the base stays near where it starts. Every step keeps the joints
  /// within their limits (a seed outside them is not clamped first); the time budget and restarts
  /// of `options` are not used.
  BaseIkResult<R> solve_with_base(const IkGoal& goal, const JointVector<R>& seed, const BasePose& base,
                                  const IkOptions& options = {}) {
    const auto& m = *model_;
    if (goal.kind != IkGoalKind::pose)
      throw ModelError("inverse kinematics with the base: only pose goals are supported");
    if (goal.link < 0 || goal.link >= static_cast<int>(m.description.links.size()))
      throw ModelError("inverse kinematics: goal link index out of range");
    const auto n = static_cast<Eigen::Index>(joints_.size());
    const double base_scale = options.base_scale;
    const double w = options.orientation_weight;
    BaseIkResult<R> result;
    JointVector<R>& q = result.position;
    BasePose& b = result.base;
    q = seed;
    b = base;
    Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, n + 3);
    Eigen::VectorXd step(n + 3);
    Eigen::Matrix<double, 6, 1> error, next_error;
    JointVector<R> next = q;
    auto error_at = [&](const JointVector<R>& x, const BasePose& at, Eigen::Matrix<double, 6, 1>& out) {
      forward_kinematics(m, data_, x, at);
      const Eigen::Isometry3d pose = data_.link_pose[static_cast<std::size_t>(goal.link)].template cast<double>();
      out.head<3>() = goal.position - pose * goal.point;
      const Eigen::AngleAxisd delta(goal.orientation * pose.linear().transpose());
      out.tail<3>() = w * delta.angle() * delta.axis();
      return delta.angle();
    };
    auto converged = [&](double angle) {
      return error.head<3>().norm() <= options.position_tolerance && angle <= options.angle_tolerance;
    };
    double angle = error_at(q, b, error), damping = options.damping;
    int iteration = 0;
    for (; iteration < options.max_iterations && !converged(angle); ++iteration) {
      link_jacobian(m, data_, goal.link, goal.point, jacobian_);
      for (Eigen::Index c = 0; c < n; ++c) {
        jacobian.col(c) = jacobian_.col(joints_[static_cast<std::size_t>(c)]).template cast<double>();
        jacobian.template block<3, 1>(3, c) *= w;
      }
      // The base: along x, along y, and turning about its vertical axis.
      const Eigen::Vector3d p =
          data_.link_pose[static_cast<std::size_t>(goal.link)].template cast<double>() * goal.point;
      jacobian.rightCols(3).setZero();
      jacobian(0, n) = base_scale;
      jacobian(1, n + 1) = base_scale;
      jacobian(0, n + 2) = -(p.y() - b.y) * base_scale;
      jacobian(1, n + 2) = (p.x() - b.x) * base_scale;
      jacobian(5, n + 2) = w * base_scale;
      Eigen::Matrix<double, 6, 6> normal = jacobian * jacobian.transpose();
      normal.diagonal().array() += damping * damping;
      step = jacobian.transpose() * normal.ldlt().solve(error);
      const double largest = step.cwiseAbs().maxCoeff();
      if (largest > options.max_step) step *= options.max_step / largest;
      next = q;
      for (Eigen::Index c = 0; c < n; ++c) {
        const int joint = joints_[static_cast<std::size_t>(c)];
        next(joint) = static_cast<robot_scalar<R>>(std::clamp(static_cast<double>(q(joint)) + step(c),
                                                              static_cast<double>(m.lower(joint)),
                                                              static_cast<double>(m.upper(joint))));
      }
      const BasePose moved{b.x + base_scale * step(n), b.y + base_scale * step(n + 1),
                           b.yaw + base_scale * step(n + 2)};
      const double next_angle = error_at(next, moved, next_error);
      if (next_error.squaredNorm() < error.squaredNorm()) {
        q = next;
        b = moved;
        error = next_error;
        angle = next_angle;
        damping = std::max(options.damping, damping * 0.5);
      } else {
        damping *= 4;
        if (damping > 1e3) break;
        angle = error_at(q, b, error);  // back at the best point
      }
    }
    b.yaw = std::remainder(b.yaw, 2 * M_PI);
    result.converged = converged(angle);
    result.position_error = error.head<3>().norm();
    result.angle_error = angle;
    result.iterations = iteration;
    return result;
  }

private:
  static double cost_of(const IkResult<R>& r, const IkOptions& options) {
    return r.position_error * r.position_error + std::pow(options.orientation_weight * r.angle_error, 2);
  }

  // One damped least-squares descent from `seed`; stops on convergence, on stalling, at the
  // iteration limit or when the budget (counted from `started`) is spent.
  IkResult<R> descend(const IkGoal& goal, const JointVector<R>& seed, const BasePose& base, const IkOptions& options,
                      std::chrono::steady_clock::time_point started) {
    const auto& m = *model_;
    if (goal.link < 0 || goal.link >= static_cast<int>(m.description.links.size()))
      throw ModelError("inverse kinematics: goal link index out of range");
    const Eigen::Index n = static_cast<Eigen::Index>(joints_.size());
    IkResult<R> best;
    JointVector<R> q = seed.cwiseMax(m.lower).cwiseMin(m.upper);
    best.position = q;
    double best_cost = std::numeric_limits<double>::infinity();
    double damping = options.damping;
    Eigen::Matrix<double, 6, 1> error;
    Eigen::Matrix<double, 6, Eigen::Dynamic> reduced(6, n);
    Eigen::Matrix<double, 6, 6> normal;
    Eigen::VectorXd step(n);
    int stalled = 0;
    for (int iteration = 0; iteration <= options.max_iterations; ++iteration) {
      forward_kinematics(m, data_, q, base);
      task_error(goal, options, error);
      const double position_error = error.head<3>().norm();
      const double angle_error = angle_of(goal);
      const double cost = error.squaredNorm();
      if (cost < best_cost) {
        // Progress: keep it, and trust the linearisation more.
        stalled = cost > best_cost * (1 - 1e-6) ? stalled + 1 : 0;  // creeping counts as stalling
        best_cost = cost;
        best.position = q;
        best.position_error = position_error;
        best.angle_error = angle_error;
        best.iterations = iteration;
        damping = std::max(options.damping, damping * 0.5);
      } else {
        // No progress: go back to the best point and damp harder.
        q = best.position;
        damping *= 4;
        if (damping > 1e3) break;
        forward_kinematics(m, data_, q, base);
        task_error(goal, options, error);
      }
      best.converged = best.position_error <= options.position_tolerance &&
                       (goal.kind == IkGoalKind::position || best.angle_error <= options.angle_tolerance);
      if (best.converged || iteration == options.max_iterations || stalled > 20) break;
      if (options.time_budget > 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() > options.time_budget)
        break;
      link_jacobian(m, data_, goal.link, goal.point, jacobian_);
      for (Eigen::Index c = 0; c < n; ++c) {
        reduced.col(c) = jacobian_.col(joints_[static_cast<std::size_t>(c)]).template cast<double>();
        reduced.template block<3, 1>(3, c) *= options.orientation_weight;
      }
      if (goal.kind == IkGoalKind::position) {
        reduced.bottomRows(3).setZero();  // orientation is free
      } else if (goal.kind == IkGoalKind::position_approach) {
        // Turning about the approach axis itself does not change it: only ask for the other two
        // components of the angular velocity.
        const Eigen::Vector3d axis = current_axis(goal);
        const Eigen::Matrix3d project = Eigen::Matrix3d::Identity() - axis * axis.transpose();
        reduced.bottomRows(3) = project * reduced.bottomRows(3);
      }
      normal.noalias() = reduced * reduced.transpose();
      normal.diagonal().array() += damping * damping;
      step.noalias() = reduced.transpose() * normal.ldlt().solve(error);
      const double largest = step.cwiseAbs().maxCoeff();
      if (largest > options.max_step) step *= options.max_step / largest;
      for (Eigen::Index c = 0; c < n; ++c) {
        const int joint = joints_[static_cast<std::size_t>(c)];
        q(joint) = std::clamp(static_cast<double>(q(joint)) + step(c), static_cast<double>(m.lower(joint)),
                              static_cast<double>(m.upper(joint)));
      }
    }
    return best;
  }

  Eigen::Vector3d current_axis(const IkGoal& goal) const {
    return data_.link_pose[static_cast<std::size_t>(goal.link)].linear().template cast<double>() *
           goal.approach_axis.normalized();
  }

  // Weighted task error: position, then the orientation part (zero for position goals).
  void task_error(const IkGoal& goal, const IkOptions& options, Eigen::Matrix<double, 6, 1>& error) const {
    const auto& pose = data_.link_pose[static_cast<std::size_t>(goal.link)];
    error.head<3>() = goal.position - (pose * goal.point.template cast<robot_scalar<R>>()).template cast<double>();
    error.tail<3>().setZero();
    switch (goal.kind) {
      case IkGoalKind::position:
        return;
      case IkGoalKind::pose: {
        const Eigen::AngleAxisd delta(goal.orientation * pose.linear().template cast<double>().transpose());
        error.tail<3>() = options.orientation_weight * delta.angle() * delta.axis();
        return;
      }
      case IkGoalKind::position_approach: {
        // The rotation vector taking the current axis onto the wanted one.
        const Eigen::Vector3d a = current_axis(goal), d = goal.approach_direction.normalized();
        Eigen::Vector3d axis = a.cross(d);
        const double angle = std::atan2(axis.norm(), a.dot(d));
        if (axis.norm() < 1e-12) axis = a.unitOrthogonal();  // aligned (angle 0) or opposite (angle pi)
        error.tail<3>() = options.orientation_weight * angle * axis.normalized();
        return;
      }
    }
  }

  double angle_of(const IkGoal& goal) const {
    const auto& pose = data_.link_pose[static_cast<std::size_t>(goal.link)];
    switch (goal.kind) {
      case IkGoalKind::position:
        return 0;
      case IkGoalKind::pose:
        return Eigen::AngleAxisd(goal.orientation * pose.linear().template cast<double>().transpose()).angle();
      case IkGoalKind::position_approach:
        return std::acos(std::clamp(current_axis(goal).dot(goal.approach_direction.normalized()), -1.0, 1.0));
    }
    return 0;
  }

  const RobotModel<R>* model_;
  KinematicsData<R> data_;
  std::vector<int> joints_;
  LinkJacobian<R> jacobian_;
};

}  // namespace taskmatrix
