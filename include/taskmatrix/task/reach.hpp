#pragma once
/// \file reach.hpp
/// The reach task (paper V-C): bring a hand somewhere in the world without collision; when it is
/// out of the arm's reach, walk the base closer first (where to: the base-placement skill; how: the
/// locomotion skill), then reach (inverse kinematics for the goal, the motion-planning skill for
/// the path). Chains: `singlearm base?`: on a robot without a mobile base (an arm bolted to a
/// table) the arm reaches alone, and a goal out of its reach from where it stands fails, saying so.
///
/// Parameters: exactly one of `target`, `object` and `place` says where; `tolerance` (float, m,
/// default 0.01) is how close the tip, palm or object must end.
/// - `target` (vector): the arm chain's tip link to that point (position only).
/// - `object` (object): the palm of the arm's hand to the grasp pose of that world object, as the
///   grasping skill configures it (the task needs a GraspingSkill for this; run `grasp` next). The
///   pose is solved to 0.02 mm and 0.2 mrad, which closing on the object needs. When the arm
///   alone cannot take it from where the robot stands (a 5-joint arm turns only some ways), the
///   base steps to where it can, or walks there and then steps onto the exact spot. The object
///   being approached is an obstacle like any other: the grasp pose keeps 0.5 mm from it. Outputs:
///   `reached` (vector, the palm position) and `object` (string, the object's name).
/// - `place` (vector): the object the arm's hand holds carried so that its origin ends at that
///   point. Standing on something (5 mm lower it would touch it), it is lifted 3 cm first. It
///   arrives turned as it is now, or at least with its z axis kept, from where the robot stands;
///   else turned as it is, after a step or a walk to where the arm can do that; else tilted
///   (position-only IK on the object's origin), from here or after walking closer. Put the place
///   a little above the surface: an object resting on something touches it, and touching counts
///   as collision. While carried it moves with the hand in the planner's collision checks and
///   must clear everything but the hand. Output: `reached` (vector, the object's position).
///
/// The hand is the `singlehand` chain whose palm is the arm's tip link or hangs below it (else the
/// one on the arm's side). `target`, `object` and `place` are declared with "not given" defaults
/// (NaN, "" and NaN): the parameter schema has no optional parameter without a default. What is
/// searched for and planned, at the start and after walking, stepping or lifting, is done in
/// service() (needs_service()), never in start() or step(): off the control thread when the
/// execution manager has planning workers.

#include <taskmatrix/motion/path_timing.hpp>
#include <taskmatrix/skill/base_placement.hpp>
#include <taskmatrix/skill/grasping.hpp>
#include <taskmatrix/skill/inverse_kinematics.hpp>
#include <taskmatrix/skill/locomotion.hpp>
#include <taskmatrix/skill/motion_planning.hpp>
#include <taskmatrix/task/task.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace taskmatrix {

/// What a reach run brings where.
enum class ReachMode {
  target,  ///< the arm's tip to a point
  object,  ///< the hand's palm to an object's grasp pose
  place,   ///< the held object to a point
};

/// The reach task.
template <class R>
class ReachTask : public Task<R> {
public:
  /// A reach task planning with `planner`; `grasping` (optional) configures grasps for `object`.
  explicit ReachTask(std::shared_ptr<MotionPlanningSkill<R>> planner, std::string name = "reach",
                     std::shared_ptr<GraspingSkill<R>> grasping = nullptr)
      : Task<R>(std::move(name), TaskClass::procedural, "singlearm base?", make_schema()),
        planner_(std::move(planner)),
        grasping_(std::move(grasping)) {
    if (!planner_) throw ModelError("task '" + this->name() + "' needs a motion-planning skill");
  }
  /// A run for one of `target`, `object` or `place`; throws ModelError when none or several are
  /// given, or `object` without a grasping skill.
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& parameters) const override;

private:
  static ParameterSchema make_schema() {
    const Eigen::Vector3d none = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    ParameterSchema s;
    s.add({"target", ParameterType::vector3, ParameterValue(none)});
    s.add({"object", ParameterType::object, ParameterValue(std::string())});
    s.add({"place", ParameterType::vector3, ParameterValue(none)});
    s.add({"tolerance", ParameterType::floating, ParameterValue(0.01), 1e-4, 0.5});
    return s;
  }
  std::shared_ptr<MotionPlanningSkill<R>> planner_;
  std::shared_ptr<GraspingSkill<R>> grasping_;
};

namespace detail {
template <class R>
class ReachRun final : public TaskRun<R> {
public:
  ReachRun(const RobotModel<R>& model, std::shared_ptr<MotionPlanningSkill<R>> planner,
           std::shared_ptr<GraspingSkill<R>> grasping, ReachMode mode, Eigen::Vector3d point, std::string object,
           double tolerance)
      : model_(&model),
        planner_(std::move(planner)),
        grasping_(std::move(grasping)),
        mode_(mode),
        point_(point),
        object_(std::move(object)),
        tolerance_(tolerance),
        kinematics_(model),
        q_(model.constant(0)),
        qd_(model.constant(0)),
        qdd_(model.constant(0)) {}

  StepResult start(TaskContext<R>& context, Outbox&) override {
    const auto& m = *model_;
    arm_ = context.resolved[0];
    mobile_ = false;  // granted a base: it can walk closer; none on this robot: the arm alone
    context.granted.for_each([&](ChainId id) { mobile_ = mobile_ || m.chains[id].base; });
    tip_ = *m.description.find_link(m.chains[arm_].tip_link);
    ik_ = std::make_unique<InverseKinematics<R>>(m, ChainSet::of(arm_));
    placement_ = std::make_unique<BasePlacement<R>>(m, arm_);
    this->outputs_.set(
        "reached", ParameterValue(Eigen::Vector3d(Eigen::Vector3d::Zero())));  // declared now: step() only updates it
    if (mode_ != ReachMode::target) {
      const auto hand = hand_of_arm();
      if (!hand)
        return StepResult::failed("arm '" + m.chains[arm_].name +
                                  "' has no hand (no 'singlehand' chain hangs from its tip link '" +
                                  m.chains[arm_].tip_link + "'): give the reach a `target` instead");
      hand_ = *hand;
      palm_ = palm_link(m, hand_);
    }
    if (auto failure = set_goals(context)) return *failure;
    phase_ = Phase::starting;  // the rest searches and plans: service(), maybe on a planning worker
    serviced_ = false;
    return StepResult::running();
  }

  StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox&) override {
    if (!clock_started_) {  // the first step after service(): what it planned starts now
      start_ = stepping_since_ = context.time;
      clock_started_ = true;
    }
    if (phase_ == Phase::walking) {
      command.set_base(walker_->command(context.robot.base));
      if (!walker_->done()) return StepResult::running();
      command.set_base(BaseVelocity{});
      // Within a centimetre of the stand: an exact pose needs the exact spot, the others plan now.
      if (mode_ != ReachMode::target && walk_first_) {
        phase_ = Phase::stepping;
        stepping_since_ = context.time;
      } else {
        serviced_ = false;
      }
      return StepResult::running();
    }
    if (phase_ == Phase::stepping) {
      // Onto the stand exactly; when that takes too long (step_timeout), the arm tries from where the base is.
      const auto twist =
          placement_->step_to_stand(context.robot.base, stand_, context.time - stepping_since_, context.step);
      command.set_base(twist ? *twist : BaseVelocity{});
      if (twist) return StepResult::running();
      serviced_ = false;  // there: plan (service())
      return StepResult::running();
    }
    const double t = context.time - start_;
    command_trajectory(command, trajectory_, t, q_, qd_, qdd_);
    if (t < trajectory_.duration()) return StepResult::running();
    bool still = true;
    for (int joint : trajectory_.joints())
      still = still && std::abs(static_cast<double>(context.robot.velocity(joint))) < 1e-3;
    if (phase_ == Phase::lifting) {
      if (still)
        serviced_ = false;  // lifted: plan the rest (service())
      else if (t > trajectory_.duration() + 5.0)
        return StepResult::failed("the arm did not come to rest after lifting the object");
      return StepResult::running();
    }
    const Eigen::Vector3d at = reached(context);
    const double off = (at - aim_).norm();
    if (still && off <= tolerance_) {
      this->outputs_.set("reached", ParameterValue(at));
      return StepResult::completed();
    }
    if (t > trajectory_.duration() + 5.0) {
      const char* what = mode_ == ReachMode::target   ? "the hand stopped "
                         : mode_ == ReachMode::object ? "the palm stopped "
                                                      : "the object stopped ";
      const char* where = mode_ == ReachMode::target   ? " m from the target"
                          : mode_ == ReachMode::object ? " m from the grasp pose"
                                                       : " m from the place";
      return StepResult::failed(what + std::to_string(off) + where);
    }
    return StepResult::running();
  }

  /// True after starting, walking, stepping or lifting, until service() has planned what comes next.
  bool needs_service() const noexcept override { return !serviced_; }

  /// Searches and plans from where the robot now is: at the start, whether to lift a held object
  /// and then whatever reaching takes; the arm's motion after walking or stepping; after lifting,
  /// whatever reaching the place takes.
  StepResult service(TaskContext<R>& context, Outbox& outbox) override {
    const auto& m = *model_;
    serviced_ = true;
    clock_started_ = false;
    if (phase_ == Phase::starting) {
      phase_ = Phase::idle;
      if (mode_ == ReachMode::place) {
        // A held object standing on something touches it (or all but): lift it clear first, then plan
        // from there. Standing means: 5 mm lower, it would touch something.
        std::string why;
        const Eigen::Matrix3d palm = pose(palm_, context.robot.position, context.robot.base).linear();
        WorldState lower = context.world;
        for (auto& object : lower.objects)
          if (object.held_by && *object.held_by == hand_)
            object.grip.translation() -= palm.transpose() * Eigen::Vector3d(0, 0, 0.005);
        if (!planner_->valid(context.robot.position, context.robot.base, lower, &why)) {
          why.clear();
          const auto lifted = lift(context, why);
          if (!lifted) return StepResult::failed("the held object cannot be lifted off what it stands on: " + why);
          trajectory_ = time_path(m, ChainSet::of(arm_), std::vector<JointVector<R>>{context.robot.position, *lifted});
          phase_ = Phase::lifting;
          return StepResult::running();
        }
      }
      return begin(context, outbox);
    }
    if (phase_ == Phase::lifting) {
      phase_ = Phase::idle;
      return begin(context, outbox);
    }
    // On the spot found for the exact goal, that goal; after a plain walk, any.
    const bool stood = phase_ == Phase::stepping;
    if (auto failure = try_from_here(context, outbox, !stood)) return *failure;
    if (phase_ == Phase::moving) return StepResult::running();
    return StepResult::failed(blocked_.empty() ? std::string("still out of reach after walking closer") : blocked_);
  }

private:
  enum class Phase { starting, idle, lifting, walking, stepping, moving };

  /// How far a held object is lifted off what it stands on before it is carried, m.
  static constexpr double lift_height = 0.03;

  // Reach from here; or find where to stand for the exact pose and step (or walk) there; or, for a
  // place, carry it there anyhow from here; or walk closer.
  StepResult begin(TaskContext<R>& context, Outbox& outbox) {
    const auto& m = *model_;
    if (auto failure = try_from_here(context, outbox, false)) return *failure;
    if (phase_ == Phase::moving) return StepResult::running();
    if (!mobile_) return from_where_it_stands(context, outbox);
    std::string blocked = blocked_;
    const double radius = footprint_radius(m, context.robot.position);
    const auto obstacles = floor_obstacles(context.world, 2.5);
    if (mode_ == ReachMode::target) {
      if (!blocked.empty()) return StepResult::failed(blocked);
      stand_ = placement_->stand_pose(context.robot.position, context.robot.base, point_);
    } else {
      // An exact pose: find where the arm can take it, then step there or walk there.
      const Stand<R> stand =
          placement_->find_stand(stand_request(context), context.world, *planner_, obstacles, radius);
      if (stand.success) {
        stand_ = stand.base;
        seed_ = stand.position;
        walk_first_ = stand.walk;
        if (!walk_first_) {
          phase_ = Phase::stepping;
          stepping_since_ = context.time;
          return StepResult::running();
        }
      } else if (mode_ == ReachMode::object) {
        if (!blocked.empty()) return StepResult::failed(blocked);
        return StepResult::failed("out of reach, and no place to stand from where the hand reaches the " + goal_name() +
                                  ": " + stand.reason);
      } else {
        // A place: anyhow from here, or walk closer.
        if (auto failure = try_from_here(context, outbox, true)) return *failure;
        if (phase_ == Phase::moving) return StepResult::running();
        if (blocked.empty()) blocked = blocked_;
        if (!blocked.empty()) return StepResult::failed(blocked);
        stand_ = placement_->stand_pose(context.robot.position, context.robot.base, point_);
      }
    }
    // Out of reach: walk to a place from where it is within reach.
    BasePath path = plan_base_path(context.robot.base, stand_, obstacles, radius, placement_->options().path);
    if (!path.success) return StepResult::failed("out of reach, and no way to walk closer: " + path.reason);
    walker_.emplace(std::move(path), m.base.max_linear_velocity, m.base.max_angular_velocity);
    phase_ = Phase::walking;
    return StepResult::running();
  }

  // A robot without a mobile base: a place tilted if that is the only way, else out of reach, why.
  StepResult from_where_it_stands(TaskContext<R>& context, Outbox& outbox) {
    const auto& m = *model_;
    std::string blocked = blocked_;
    if (mode_ == ReachMode::place) {
      if (auto failure = try_from_here(context, outbox, true)) return *failure;
      if (phase_ == Phase::moving) return StepResult::running();
      if (blocked.empty()) blocked = blocked_;
    }
    if (!blocked.empty()) return StepResult::failed(blocked);
    std::string closest;
    if (std::isfinite(closest_)) closest = " (the nearest it came was " + std::to_string(closest_) + " m away)";
    return StepResult::failed("out of reach: arm '" + m.chains[arm_].name + "' cannot take " + goal_subject() +
                              " to the " + goal_name() + closest + ", and " + m.name +
                              " has no mobile base to move closer (its chain map has no base chain)");
  }

  std::string goal_subject() const {
    return mode_ == ReachMode::target   ? "its tip '" + model_->chains[arm_].tip_link + "'"
           : mode_ == ReachMode::object ? std::string("the palm")
                                        : std::string("the held object");
  }

  // The arm with the palm `lift_height` higher (its orientation kept when the arm can), free of
  // collision there and halfway up.
  std::optional<JointVector<R>> lift(const TaskContext<R>& context, std::string& why) {
    const Eigen::Isometry3d palm = pose(palm_, context.robot.position, context.robot.base);
    IkGoal goal;
    goal.kind = IkGoalKind::pose;
    goal.link = palm_;
    goal.orientation = palm.linear();
    goal.position = palm.translation() + Eigen::Vector3d(0, 0, lift_height);
    for (IkGoalKind kind : {IkGoalKind::pose, IkGoalKind::position}) {
      goal.kind = kind;
      IkOptions options = ik_options(goal);
      options.position_tolerance = 1e-3;
      const auto ik = ik_->solve(goal, context.robot.position, context.robot.base, options);
      if (!ik.converged) continue;
      const JointVector<R> halfway = context.robot.position + 0.5 * (ik.position - context.robot.position);
      if (planner_->valid(ik.position, context.robot.base, context.world, &why) &&
          planner_->valid(halfway, context.robot.base, context.world, &why))
        return ik.position;
    }
    if (why.empty()) why = "the arm cannot raise the hand " + std::to_string(lift_height) + " m";
    return std::nullopt;
  }

  // The hand on the arm: the `singlehand` candidate whose palm is the arm's tip or below it, else
  // the one on the arm's side.
  std::optional<ChainId> hand_of_arm() const {
    const auto& m = *model_;
    const auto index = m.chains.find_abstract("singlehand");
    if (!index) return std::nullopt;
    const auto& candidates = m.chains.abstract_chains()[*index].candidates;
    for (ChainId hand : candidates) {
      if (m.chains[hand].joints.empty()) continue;
      for (int link = palm_link(m, hand); link >= 0;) {
        if (link == tip_) return hand;
        const int joint = m.description.links[static_cast<std::size_t>(link)].parent_joint;
        link = joint < 0 ? -1 : m.description.joints[static_cast<std::size_t>(joint)].parent_link;
      }
    }
    for (ChainId hand : candidates)
      if (!m.chains[hand].joints.empty() && m.chains[hand].side != Side::none &&
          m.chains[hand].side == m.chains[arm_].side)
        return hand;
    return std::nullopt;
  }

  // The IK goals to try, in order, and the point `aim_` the run ends at.
  std::optional<StepResult> set_goals(const TaskContext<R>& context) {
    const auto& m = *model_;
    goals_.clear();
    IkGoal goal;
    switch (mode_) {
      case ReachMode::target:
        goal.kind = IkGoalKind::position;
        goal.link = tip_;
        goal.position = point_;
        goals_.push_back(goal);
        aim_ = point_;
        return std::nullopt;
      case ReachMode::object: {
        const WorldObject* object = context.world.find_object(object_);
        if (!object) return StepResult::failed("there is no object called '" + object_ + "'");
        if (object->held_by) return StepResult::failed("object '" + object_ + "' is already held");
        const Eigen::Isometry3d palm_now = pose(palm_, context.robot.position, context.robot.base);
        const GraspPlan plan = grasping_->configure(hand_, *object, palm_now);
        if (!plan.success) return StepResult::failed("no grasp of '" + object_ + "': " + plan.reason);
        goal.kind = IkGoalKind::pose;
        goal.link = palm_;
        goal.position = plan.palm_pose.translation();
        goal.orientation = plan.palm_pose.linear();
        goals_.push_back(goal);
        aim_ = goal.position;
        point_ = object->pose.translation();  // where to walk to
        this->outputs_.set("object", ParameterValue(object_));
        return std::nullopt;
      }
      case ReachMode::place: {
        const WorldObject* held = context.world.held_by(hand_);
        if (!held)
          return StepResult::failed("hand '" + m.chains[hand_].name +
                                    "' holds nothing to place: grasp something first");
        grip_ = held->grip;
        const Eigen::Isometry3d palm_now = pose(palm_, context.robot.position, context.robot.base);
        // Upright stays upright: the palm keeps its orientation, the object's origin on the place.
        goal.kind = IkGoalKind::pose;
        goal.link = palm_;
        goal.orientation = palm_now.linear();
        goal.position = point_ - palm_now.linear() * grip_.translation();
        goals_.push_back(goal);
        // Or its axis (z) kept, turned about it, the origin (a point on the palm) on the place.
        IkGoal axis;
        axis.kind = IkGoalKind::position_approach;
        axis.link = palm_;
        axis.point = grip_.translation();
        axis.position = point_;
        axis.approach_axis = grip_.linear().col(2);
        axis.approach_direction = palm_now.linear() * grip_.linear().col(2);
        goals_.push_back(axis);
        // Or anyhow (tilted).
        fallback_ = axis;
        fallback_->kind = IkGoalKind::position;
        aim_ = point_;
        return std::nullopt;
      }
    }
    return std::nullopt;
  }

  // How the goal is solved: an object's grasp pose exactly, the others within a fifth of the tolerance.
  IkOptions ik_options(const IkGoal& goal) const {
    IkOptions options;
    if (mode_ == ReachMode::object) {
      options.position_tolerance = 2e-5;
      options.angle_tolerance = 2e-4;
    } else {
      options.position_tolerance = 0.2 * tolerance_;
      options.angle_tolerance = goal.kind == IkGoalKind::pose ? 1e-3 : options.angle_tolerance;
    }
    options.time_budget = 0.05;
    return options;
  }

  // What the run brings to `aim_`, where it is now: the tip, the palm, or the held object.
  Eigen::Vector3d reached(const TaskContext<R>& context) const {
    const auto& q = context.robot.position;
    switch (mode_) {
      case ReachMode::target:
        return pose(tip_, q, context.robot.base).translation();
      case ReachMode::object:
        return pose(palm_, q, context.robot.base).translation();
      case ReachMode::place:
        return pose(palm_, q, context.robot.base) * grip_.translation();
    }
    return Eigen::Vector3d::Zero();
  }

  // IK from the current state, goal by goal (the fallback too, if `anyhow`); when one is reached
  // free of collision, plan the arm there and start moving. Nothing reached free of collision: no
  // failure, phase unchanged, and blocked_ says what it touches where it was reached (if it was).
  std::optional<StepResult> try_from_here(TaskContext<R>& context, Outbox& outbox, bool anyhow) {
    // Several arm configurations put the hand there: take the first that touches nothing.
    std::optional<JointVector<R>> solution;
    std::string collision;
    bool converged = false;
    blocked_.clear();
    closest_ = std::numeric_limits<double>::infinity();
    for (std::size_t g = 0; g < goals_.size() + (anyhow && fallback_ ? 1 : 0) && !solution; ++g) {
      const IkGoal& goal = g < goals_.size() ? goals_[g] : *fallback_;
      IkOptions options = ik_options(goal);
      std::mt19937 rng(7);
      for (unsigned attempt = 1; attempt <= 12 && !solution; ++attempt) {
        // From the stand's solution (after stepping there) or from here first, then from random arm configurations.
        JointVector<R> seed = attempt == 1 && seed_ ? *seed_ : context.robot.position;
        if (attempt > 1) randomise_joints(*model_, model_->chains[arm_].joints, seed, rng);
        options.seed = attempt;
        const auto ik = ik_->solve(goal, seed, context.robot.base, options);
        closest_ = std::min(closest_, ik.position_error);
        if (!ik.converged) continue;
        converged = true;
        if (planner_->valid(ik.position, context.robot.base, context.world, &collision)) solution = ik.position;
      }
    }
    if (!solution) {
      if (converged) blocked_ = "the hand can be there only in collision: " + collision;
      return std::nullopt;
    }
    outbox.post(MessageKind::planning_started, context.time);
    const auto path =
        planner_->plan(ChainSet::of(arm_), context.robot.position, *solution, context.robot.base, context.world);
    if (!path.success) return StepResult::failed("no collision-free way to the " + goal_name() + ": " + path.reason);
    trajectory_ = time_path(*model_, ChainSet::of(arm_), path.waypoints);
    start_ = context.time;
    phase_ = Phase::moving;
    return std::nullopt;
  }

  std::string goal_name() const {
    switch (mode_) {
      case ReachMode::target:
        return "target";
      case ReachMode::object:
        return "grasp pose of '" + object_ + "'";
      case ReachMode::place:
        return "place";
    }
    return "goal";
  }

  // What the stand search looks for: the exact pose (the first goal), solved as from here, around
  // the object or place; carrying, first tried with the arm as it is and the base moved as far as
  // the object must go.
  StandRequest<R> stand_request(const TaskContext<R>& context) const {
    StandRequest<R> request;
    request.goal = goals_.front();
    request.ik = ik_options(request.goal);
    request.position = context.robot.position;
    request.base = context.robot.base;
    request.around = point_;
    request.goal_name = goal_name();
    if (mode_ == ReachMode::place) {
      const BasePose& here = context.robot.base;
      const Eigen::Vector3d now = pose(palm_, context.robot.position, here) * grip_.translation();
      request.guess = BasePose{here.x + point_.x() - now.x(), here.y + point_.y() - now.y(), here.yaw};
    }
    return request;
  }

  // The world pose of `link` at `q`, `base`, through the robot's kinematics policy.
  Eigen::Isometry3d pose(int link, const JointVector<R>& q, const BasePose& base) const {
    return robot_kinematics<R>::pose(*model_, kinematics_, link, q, base).template cast<double>();
  }

  const RobotModel<R>* model_;
  std::shared_ptr<MotionPlanningSkill<R>> planner_;
  std::shared_ptr<GraspingSkill<R>> grasping_;
  ReachMode mode_;
  Eigen::Vector3d point_;  // target or place; for an object, where it stands
  std::string object_;
  double tolerance_;
  mutable robot_kinematics_data<R> kinematics_;  // pose()'s workspace, sized once
  ChainId arm_ = 0, hand_ = 0;
  int tip_ = -1, palm_ = -1;
  Eigen::Isometry3d grip_ = Eigen::Isometry3d::Identity();  // place: the held object in the palm frame
  std::string blocked_;                            // from try_from_here(): reached, but only in collision (why)
  double closest_ = 0;                             // from try_from_here(): the least position error IK reached, m
  bool mobile_ = true;                             // granted a base chain: it may walk or step closer
  std::vector<IkGoal> goals_;                      // tried from here, in order; the first is the exact one stood for
  std::optional<IkGoal> fallback_;                 // place: the object's origin there, however it turns
  Eigen::Vector3d aim_ = Eigen::Vector3d::Zero();  // where reached() must end
  std::unique_ptr<InverseKinematics<R>> ik_;
  std::unique_ptr<BasePlacement<R>> placement_;
  std::optional<BaseController> walker_;
  BasePose stand_;
  std::optional<JointVector<R>> seed_;  // the arm at stand_
  bool walk_first_ = false;
  double stepping_since_ = 0;
  bool serviced_ = true;
  bool clock_started_ = true;  // false after service(): the next step restarts start_ and stepping_since_
  Phase phase_ = Phase::idle;
  JointTrajectory<R> trajectory_;
  double start_ = 0;
  JointVector<R> q_, qd_, qdd_;
};
}  // namespace detail

template <class R>
std::unique_ptr<TaskRun<R>> ReachTask<R>::instantiate(const RobotModel<R>& model, const Parameters& parameters) const {
  const Eigen::Vector3d& target = parameters.get<Eigen::Vector3d>("target");
  const std::string& object = parameters.get<std::string>("object");
  const Eigen::Vector3d& place = parameters.get<Eigen::Vector3d>("place");
  const bool has_target = !target.hasNaN(), has_object = !object.empty(), has_place = !place.hasNaN();
  if (int(has_target) + int(has_object) + int(has_place) != 1)
    throw ModelError("task '" + this->name() +
                     "' needs exactly one of `target` (a point for the hand), `object` (an object to " +
                     "reach for) and `place` (where to carry the held object); it was given " +
                     (has_target || has_object || has_place ? "several" : "none"));
  if (has_object && !grasping_)
    throw ModelError("task '" + this->name() + "' needs a grasping skill to reach for `object` '" + object +
                     "': construct it with one (ReachTask(planner, name, grasping))");
  const ReachMode mode = has_target ? ReachMode::target : has_object ? ReachMode::object : ReachMode::place;
  return std::make_unique<detail::ReachRun<R>>(model, planner_, grasping_, mode, has_target ? target : place, object,
                                               parameters.number("tolerance"));
}

}  // namespace taskmatrix
