#pragma once
/// \file reach.hpp
/// The reach task (paper V-C): bring the tip of an arm to a point in the world without collision;
/// when the point is out of the arm's reach, walk the base closer first (locomotion skill), then
/// reach (inverse kinematics for the goal, the motion-planning skill for the path). Chains:
/// `singlearm base`. Parameters: `target` (vector), `tolerance` (float, m, default 0.01).

#include <taskmatrix/motion/path_timing.hpp>
#include <taskmatrix/skill/inverse_kinematics.hpp>
#include <taskmatrix/skill/locomotion.hpp>
#include <taskmatrix/skill/motion_planning.hpp>
#include <taskmatrix/task/task.hpp>

#include <memory>
#include <optional>
#include <random>

namespace taskmatrix {

/// The reach task.
template <class R>
class ReachTask : public Task<R> {
public:
  /// A reach task planning with `planner`.
  explicit ReachTask(std::shared_ptr<MotionPlanningSkill<R>> planner, std::string name = "reach")
      : Task<R>(std::move(name), TaskClass::procedural, "singlearm base", make_schema()), planner_(std::move(planner)) {
    if (!planner_) throw ModelError("task '" + this->name() + "' needs a motion-planning skill");
  }
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& parameters) const override;

private:
  static ParameterSchema make_schema() {
    ParameterSchema s;
    s.add({"target", ParameterType::vector3, std::nullopt});
    s.add({"tolerance", ParameterType::floating, ParameterValue(0.01), 1e-4, 0.5});
    return s;
  }
  std::shared_ptr<MotionPlanningSkill<R>> planner_;
};

namespace detail {
template <class R>
class ReachRun final : public TaskRun<R> {
public:
  ReachRun(const RobotModel<R>& model, std::shared_ptr<MotionPlanningSkill<R>> planner, Eigen::Vector3d target, double tolerance)
      : model_(&model), planner_(std::move(planner)), target_(target), tolerance_(tolerance), q_(model.constant(0)),
        qd_(model.constant(0)), qdd_(model.constant(0)) {}

  StepResult start(TaskContext<R>& context, Outbox& outbox) override {
    arm_ = context.resolved[0];
    tip_ = *model_->description.find_link(model_->chains[arm_].tip_link);
    ik_ = std::make_unique<InverseKinematics<R>>(*model_, ChainSet::of(arm_));
    if (auto failure = try_from_here(context, outbox)) return *failure;
    if (phase_ == Phase::moving) return StepResult::running();
    // Out of reach: walk to a place from where it is within reach.
    const BasePose stand = stand_pose(context);
    const double radius = footprint_radius(*model_, context.robot.position);
    BasePath path = plan_base_path(context.robot.base, stand, floor_obstacles(context.world, 2.5), radius);
    if (!path.success) return StepResult::failed("out of reach, and no way to walk closer: " + path.reason);
    walker_.emplace(std::move(path), model_->base.max_linear_velocity, model_->base.max_angular_velocity);
    phase_ = Phase::walking;
    return StepResult::running();
  }

  StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox& outbox) override {
    if (phase_ == Phase::walking) {
      command.set_base(walker_->command(context.robot.base));
      if (!walker_->done()) return StepResult::running();
      command.set_base(BaseVelocity{});
      if (auto failure = try_from_here(context, outbox)) return *failure;
      if (phase_ != Phase::moving) return StepResult::failed("still out of reach after walking closer");
      return StepResult::running();
    }
    const double t = context.time - start_;
    command_trajectory(command, trajectory_, t, q_, qd_, qdd_);
    if (t < trajectory_.duration()) return StepResult::running();
    const Eigen::Vector3d tip = link_pose(*model_, tip_, context.robot.position, context.robot.base).translation();
    bool still = true;
    for (int joint : trajectory_.joints()) still = still && std::abs(static_cast<double>(context.robot.velocity(joint))) < 1e-3;
    if (still && (tip - target_).norm() <= tolerance_) {
      this->outputs_.set("reached", ParameterValue(tip));
      return StepResult::completed();
    }
    if (t > trajectory_.duration() + 5.0)
      return StepResult::failed("the hand stopped " + std::to_string((tip - target_).norm()) + " m from the target");
    return StepResult::running();
  }

private:
  enum class Phase { idle, walking, moving };

  // IK from the current state; when it reaches, plan the arm there and start moving.
  std::optional<StepResult> try_from_here(TaskContext<R>& context, Outbox& outbox) {
    IkGoal goal;
    goal.kind = IkGoalKind::position;
    goal.link = tip_;
    goal.position = target_;
    IkOptions options;
    options.position_tolerance = 0.2 * tolerance_;
    options.time_budget = 0.05;
    // Several arm configurations put the hand there: take the first that touches nothing.
    std::optional<JointVector<R>> solution;
    std::string collision;
    bool reached = false;
    std::mt19937 rng(7);
    JointVector<R> seed = context.robot.position;
    for (unsigned attempt = 1; attempt <= 12 && !solution; ++attempt) {
      if (attempt > 1)  // from here first, then from random arm configurations
        for (int joint : model_->chains[arm_].joints)
          seed(joint) = std::uniform_real_distribution<double>(model_->lower(joint), model_->upper(joint))(rng);
      options.seed = attempt;
      const auto ik = ik_->solve(goal, seed, context.robot.base, options);
      if (!ik.converged) continue;
      reached = true;
      if (planner_->valid(ik.position, context.robot.base, context.world, &collision)) solution = ik.position;
    }
    if (!reached) return std::nullopt;
    if (!solution) return StepResult::failed("the hand can be there only in collision: " + collision);
    outbox.post(MessageKind::planning_started, context.time);
    const auto path = planner_->plan(ChainSet::of(arm_), context.robot.position, *solution, context.robot.base, context.world);
    if (!path.success) return StepResult::failed("no collision-free way to the target: " + path.reason);
    trajectory_ = time_path(*model_, ChainSet::of(arm_), path.waypoints);
    start_ = context.time;
    phase_ = Phase::moving;
    return std::nullopt;
  }

  // Where the base should stand: facing the target (as seen from where it is now), with the
  // target straight in front of the arm's shoulder (where its first joint is), at 70% of the
  // straight arm's length ahead of it, or closer when the target's height leaves less.
  BasePose stand_pose(const TaskContext<R>& context) const {
    const auto& m = *model_;
    const int first = m.chains[arm_].joints.front();
    // The shoulder point: where the first joint sits (its child link's frame origin), not the
    // link it hangs from, which may be the whole torso.
    const int shoulder = m.description.joints[static_cast<std::size_t>(m.joint_of_index[static_cast<std::size_t>(first)])].child_link;
    JointVector<R> straight = context.robot.position;
    for (int joint : m.chains[arm_].joints) straight(joint) = std::clamp(robot_scalar<R>(0), m.lower(joint), m.upper(joint));
    const Eigen::Vector3d s = link_pose(m, shoulder, straight, BasePose{}).translation();  // in the base frame
    const double length = (link_pose(m, tip_, straight, BasePose{}).translation() - s).norm();
    const double height = target_.z() - s.z();
    // Well out in front of the body (70% of the arm), but no farther than the arm reaches at that height.
    const double forward = std::min(0.7 * length, std::sqrt(std::max(0.01, std::pow(0.95 * length, 2) - height * height)));
    const double yaw = std::atan2(target_.y() - context.robot.base.y, target_.x() - context.robot.base.x);
    // A little outboard of the shoulder, so the arm swings clear of the body rather than across it.
    const double outboard = s.y() + std::copysign(0.1 * length, s.y());
    const Eigen::Vector2d offset = Eigen::Rotation2Dd(yaw) * Eigen::Vector2d(s.x() + forward, outboard);
    const Eigen::Vector2d stand = target_.head<2>() - offset;
    return BasePose{stand.x(), stand.y(), yaw};
  }

  const RobotModel<R>* model_;
  std::shared_ptr<MotionPlanningSkill<R>> planner_;
  Eigen::Vector3d target_;
  double tolerance_;
  ChainId arm_ = 0;
  int tip_ = -1;
  std::unique_ptr<InverseKinematics<R>> ik_;
  std::optional<BaseController> walker_;
  Phase phase_ = Phase::idle;
  JointTrajectory<R> trajectory_;
  double start_ = 0;
  JointVector<R> q_, qd_, qdd_;
};
}  // namespace detail

template <class R>
std::unique_ptr<TaskRun<R>> ReachTask<R>::instantiate(const RobotModel<R>& model, const Parameters& parameters) const {
  return std::make_unique<detail::ReachRun<R>>(model, planner_, parameters.get<Eigen::Vector3d>("target"), parameters.number("tolerance"));
}

}  // namespace taskmatrix
