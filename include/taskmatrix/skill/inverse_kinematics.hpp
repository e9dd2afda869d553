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
    const auto n = static_cast<Eigen::Index>(joints_.size());
    reduced_.setZero(6, n);
    best_reduced_.setZero(6, n);
    step_.setZero(n);
    held_step_.setZero(n);
    held_.assign(joints_.size(), 0);
    gradient_.setZero(std::min<Eigen::Index>(n, 6));
    q_ = model.constant(0);
    start_ = q_;
    attempt_.position = q_;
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
    IkResult<R> best;
    descend(goal, seed, base, options, started, best);
    if (!(options.time_budget > 0) || !options.random_restarts) return best;
    std::mt19937 rng(options.seed);
    const auto& m = *model_;
    int iterations = best.iterations;
    while (!best.converged && elapsed() < options.time_budget) {
      start_ = seed;
      randomise_joints(m, joints_, start_, rng);
      descend(goal, start_, base, options, started, attempt_);
      iterations += attempt_.iterations;
      if (attempt_.converged || cost_of(attempt_, options) < cost_of(best, options)) best = attempt_;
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
      Kinematics::forward(m, data_, x, at);
      const Eigen::Isometry3d pose = Kinematics::frame(data_, goal.link).template cast<double>();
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
      Kinematics::jacobian(m, data_, goal.link, goal.point.template cast<robot_scalar<R>>(), jacobian_);
      for (Eigen::Index c = 0; c < n; ++c) {
        jacobian.col(c) = jacobian_.col(joints_[static_cast<std::size_t>(c)]).template cast<double>();
        jacobian.template block<3, 1>(3, c) *= w;
      }
      // The base: along x, along y, and turning about its vertical axis.
      const Eigen::Vector3d p = Kinematics::frame(data_, goal.link).template cast<double>() * goal.point;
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

  // One damped least-squares descent from `seed` over the chains' joints alone, into `best`: each
  // iteration is one call of the policy's pose_and_jacobian (forward kinematics and the Jacobian
  // along the goal link's path only), the chains' columns gathered into a 6 x n Jacobian, and a
  // damped step solved in the smaller of the n x n and 6 x 6 normal equations. A step that does
  // not lower the error is taken back (from the kept Jacobian of the best point) with harder
  // damping. Stops on convergence, on stalling, at the iteration limit or when the budget
  // (counted from `started`) is spent. No allocation.
  void descend(const IkGoal& goal, const JointVector<R>& seed, const BasePose& base, const IkOptions& options,
               std::chrono::steady_clock::time_point started, IkResult<R>& best) {
    const auto& m = *model_;
    if (goal.link < 0 || goal.link >= static_cast<int>(m.description.links.size()))
      throw ModelError("inverse kinematics: goal link index out of range");
    const Eigen::Index n = static_cast<Eigen::Index>(joints_.size());
    q_ = seed.cwiseMax(m.lower).cwiseMin(m.upper);
    best.position = q_;
    best.converged = false;
    best.iterations = 0;
    double damping = options.damping;
    Eigen::Matrix<double, 6, 1> error, best_error;
    double best_cost = evaluate(goal, options, base, error, best.position_error, best.angle_error);
    best_error = error;
    best_reduced_ = reduced_;
    double window_cost = best_cost;
    constexpr int stall_window = 16;
    auto converged = [&] {
      return best.position_error <= options.position_tolerance &&
             (goal.kind == IkGoalKind::position || best.angle_error <= options.angle_tolerance);
    };
    for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
      best.converged = converged();
      if (best.converged) break;
      if (options.time_budget > 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() > options.time_budget)
        break;
      // The damped least-squares step from the best point. A joint the step would take past a
      // limit stops at it, and the others are solved again for what is left of the error (a
      // projected step: clamping alone would lose the progress along the free joints).
      error = best_error;
      reduced_ = best_reduced_;
      std::fill(held_.begin(), held_.end(), char{0});
      for (int pass = 0; pass < 3; ++pass) {
        damped_step(reduced_, error, damping);
        const double largest = step_.cwiseAbs().maxCoeff();
        if (largest > options.max_step) step_ *= options.max_step / largest;
        bool clamped = false;
        for (Eigen::Index c = 0; c < n; ++c) {
          const auto k = static_cast<std::size_t>(c);
          if (held_[k]) continue;
          const int joint = joints_[k];
          const double now = static_cast<double>(best.position(joint));
          const double next =
              std::clamp(now + step_(c), static_cast<double>(m.lower(joint)), static_cast<double>(m.upper(joint)));
          if (next != now + step_(c) && pass < 2) {  // it would cross its limit: hold it there
            held_[k] = 1;
            held_step_(c) = next - now;
            error.noalias() -= reduced_.col(c) * held_step_(c);
            reduced_.col(c).setZero();
            clamped = true;
          }
        }
        if (!clamped) break;
      }
      q_ = best.position;
      for (Eigen::Index c = 0; c < n; ++c) {
        const auto k = static_cast<std::size_t>(c);
        const int joint = joints_[k];
        const double now = static_cast<double>(best.position(joint));
        q_(joint) =
            static_cast<robot_scalar<R>>(held_[k] ? now + held_step_(c)
                                                  : std::clamp(now + step_(c), static_cast<double>(m.lower(joint)),
                                                               static_cast<double>(m.upper(joint))));
      }
      double position_error = 0, angle_error = 0;
      const double cost = evaluate(goal, options, base, error, position_error, angle_error);
      // Stalling: the error's square not quartered over a window of iterations (creeping along a
      // limit, or in a local minimum); a descent that stalls ends, and the solve restarts elsewhere.
      if (iteration % stall_window == 0) {
        if (std::min(best_cost, cost) > 0.25 * window_cost) break;
        window_cost = std::min(best_cost, cost);
      }
      if (cost < best_cost) {
        // Progress: keep it, and trust the linearisation more.
        best_cost = cost;
        best.position = q_;
        best.position_error = position_error;
        best.angle_error = angle_error;
        best.iterations = iteration;
        best_error = error;
        best_reduced_.swap(reduced_);
        damping = std::max(options.damping, damping * 0.5);
      } else {
        // No progress: stay at the best point and damp harder.
        damping *= 4;
        if (damping > 1e3) break;
      }
    }
    best.converged = converged();
  }

  // step_ = the damped least-squares step for `jacobian` and `error`, from the smaller of the
  // n x n and the 6 x 6 normal equations.
  void damped_step(const Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian, const Eigen::Matrix<double, 6, 1>& error,
                   double damping) {
    const Eigen::Index n = jacobian.cols();
    if (n <= 6) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> normal(n, n);
      normal.noalias() = jacobian.transpose() * jacobian;
      normal.diagonal().array() += damping * damping;
      gradient_.head(n).noalias() = jacobian.transpose() * error;
      step_ = normal.llt().solve(gradient_.head(n));
    } else {
      Eigen::Matrix<double, 6, 6> normal;
      normal.noalias() = jacobian * jacobian.transpose();
      normal.diagonal().array() += damping * damping;
      const Eigen::Matrix<double, 6, 1> y = normal.llt().solve(error);
      step_.noalias() = jacobian.transpose() * y;
    }
  }

  // The goal link's pose and Jacobian at q_ (through the policy), the weighted task error and
  // its parts, and the chains' columns of the Jacobian, weighted like the error, in reduced_.
  // Returns the squared norm of the error.
  double evaluate(const IkGoal& goal, const IkOptions& options, const BasePose& base,
                  Eigen::Matrix<double, 6, 1>& error, double& position_error, double& angle_error) {
    const auto pose = Kinematics::pose_and_jacobian(*model_, data_, goal.link,
                                                    goal.point.template cast<robot_scalar<R>>(), q_, base, jacobian_);
    const Eigen::Isometry3d frame = pose.template cast<double>();
    task_error(goal, options, frame, error);
    position_error = error.head<3>().norm();
    angle_error = angle_of(goal, frame);
    const Eigen::Index n = static_cast<Eigen::Index>(joints_.size());
    for (Eigen::Index c = 0; c < n; ++c) {
      const int joint = joints_[static_cast<std::size_t>(c)];
      reduced_.col(c) = jacobian_.col(joint).template cast<double>();
      reduced_.template block<3, 1>(3, c) *= options.orientation_weight;
    }
    if (goal.kind == IkGoalKind::position) {
      reduced_.bottomRows(3).setZero();  // orientation is free
    } else if (goal.kind == IkGoalKind::position_approach) {
      // Turning about the approach axis itself does not change it: only ask for the other two
      // components of the angular velocity.
      const Eigen::Vector3d axis = current_axis(goal, frame);
      const Eigen::Matrix3d project = Eigen::Matrix3d::Identity() - axis * axis.transpose();
      for (Eigen::Index c = 0; c < n; ++c)
        reduced_.template block<3, 1>(3, c) = (project * reduced_.template block<3, 1>(3, c)).eval();
    }
    return error.squaredNorm();
  }

  static Eigen::Vector3d current_axis(const IkGoal& goal, const Eigen::Isometry3d& pose) {
    return pose.linear() * goal.approach_axis.normalized();
  }

  // Weighted task error at the goal link's pose `pose`: position, then the orientation part (zero
  // for position goals).
  static void task_error(const IkGoal& goal, const IkOptions& options, const Eigen::Isometry3d& pose,
                         Eigen::Matrix<double, 6, 1>& error) {
    error.head<3>() = goal.position - pose * goal.point;
    error.tail<3>().setZero();
    switch (goal.kind) {
      case IkGoalKind::position:
        return;
      case IkGoalKind::pose: {
        const Eigen::AngleAxisd delta(goal.orientation * pose.linear().transpose());
        error.tail<3>() = options.orientation_weight * delta.angle() * delta.axis();
        return;
      }
      case IkGoalKind::position_approach: {
        // The rotation vector taking the current axis onto the wanted one.
        const Eigen::Vector3d a = current_axis(goal, pose), d = goal.approach_direction.normalized();
        Eigen::Vector3d axis = a.cross(d);
        const double angle = std::atan2(axis.norm(), a.dot(d));
        if (axis.norm() < 1e-12) axis = a.unitOrthogonal();  // aligned (angle 0) or opposite (angle pi)
        error.tail<3>() = options.orientation_weight * angle * axis.normalized();
        return;
      }
    }
  }

  static double angle_of(const IkGoal& goal, const Eigen::Isometry3d& pose) {
    switch (goal.kind) {
      case IkGoalKind::position:
        return 0;
      case IkGoalKind::pose:
        return Eigen::AngleAxisd(goal.orientation * pose.linear().transpose()).angle();
      case IkGoalKind::position_approach:
        return std::acos(std::clamp(current_axis(goal, pose).dot(goal.approach_direction.normalized()), -1.0, 1.0));
    }
    return 0;
  }

  using Kinematics = robot_kinematics<R>;
  const RobotModel<R>* model_;
  robot_kinematics_data<R> data_;
  std::vector<int> joints_;
  LinkJacobian<R> jacobian_;
  // The descent's workspace, sized once: the chains' Jacobian (6 x n) at the point tried and at
  // the best point, the step, the normal equations' right-hand side, the joints tried, a restart's start.
  Eigen::Matrix<double, 6, Eigen::Dynamic> reduced_, best_reduced_;
  Eigen::VectorXd step_, held_step_, gradient_;
  std::vector<char> held_;  // the step's joints held at a limit
  JointVector<R> q_, start_;
  IkResult<R> attempt_;
};

}  // namespace taskmatrix
