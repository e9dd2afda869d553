#pragma once
/// \file grasp_release.hpp
/// The grasp task (paper V-E) and the release task (the paper's `ungrasp`). Chains: `singlehand`.
/// grasp(object): the grasp-configuration skill gives the opening at which finger and jaw touch
/// the object; the hand closes to it, and the task succeeds only if the object is then held
/// (contact, no penetration), recording which hand holds it. A one-joint gripper closes to its
/// contact opening; a hand of many joints (a `<hand>` in the chain map) closes every joint to
/// where its finger touches. The hand must already be at the object (reach it first): otherwise
/// it fails before moving, saying how far off the palm is. The grasp search and the measurement
/// of whether the closed hand touches the object (FCL) run in service(), never in the tick.
/// Given a closed-hand posture (the paper's `posture=grasp-posture.xml`), it also fails before
/// moving when the contact opening lies beyond it: the object is too thin for the hand.
/// release(): opens the hand to its release posture; the object stays where it is.

#include <taskmatrix/core/posture.hpp>
#include <taskmatrix/motion/joint_trajectory.hpp>
#include <taskmatrix/skill/grasping.hpp>
#include <taskmatrix/task/task.hpp>

#include <cmath>
#include <memory>
#include <optional>
#include <vector>

namespace taskmatrix {

/// The grasp task.
template <class R>
class GraspTask : public Task<R> {
public:
  /// A grasp task using `skill`. `closed` (optional) is how far the hand can close, a posture of
  /// one hand chain (authored for one hand, mirrored for the other): a grasp whose contact opening
  /// lies beyond it fails before the hand moves.
  explicit GraspTask(std::shared_ptr<GraspingSkill<R>> skill, std::string name = "grasp",
                     std::optional<Posture<R>> closed = std::nullopt)
      : Task<R>(std::move(name), TaskClass::procedural, "singlehand", make_schema()),
        skill_(std::move(skill)),
        closed_(std::move(closed)) {
    if (!skill_) throw ModelError("task '" + this->name() + "' needs a grasp skill");
    if (closed_ && (closed_->chains.size() != 1 || closed_->joints.empty()))
      throw ModelError("task '" + this->name() + "': the closed posture '" + closed_->name +
                       "' must cover exactly one hand chain");
  }
  /// The closed-hand limit, if any.
  const std::optional<Posture<R>>& closed() const noexcept { return closed_; }
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& parameters) const override;

private:
  static ParameterSchema make_schema() {
    ParameterSchema s;
    s.add({"object", ParameterType::object, std::nullopt});
    s.add({"duration", ParameterType::floating, ParameterValue(1.0), 0.05, 60.0});
    s.add({"palm-tolerance", ParameterType::floating, ParameterValue(0.01), 1e-4, 0.2});
    return s;
  }
  std::shared_ptr<GraspingSkill<R>> skill_;
  std::optional<Posture<R>> closed_;
};

namespace detail {
template <class R>
class GraspRun final : public TaskRun<R> {
public:
  GraspRun(const RobotModel<R>& model, std::shared_ptr<GraspingSkill<R>> skill, std::string object, double duration,
           double tolerance, std::optional<Posture<R>> closed)
      : model_(&model),
        skill_(std::move(skill)),
        object_(std::move(object)),
        duration_(duration),
        tolerance_(tolerance),
        closed_(std::move(closed)),
        kinematics_(model) {
    if (closed_) {
      try {
        mirrored_ = mirror_posture(model, *closed_);
      } catch (const ModelError&) {
        // no mirror image: the limit applies to the hand it was authored for only
      }
    }
  }

  StepResult start(TaskContext<R>& context, Outbox&) override {
    hand_ = context.resolved[0];
    const WorldObject* object = context.world.find_object(object_);
    if (!object) return StepResult::failed("there is no object called '" + object_ + "'");
    if (object->held_by) return StepResult::failed("object '" + object_ + "' is already held");
    joints_ = model_->chains[hand_].joints;
    from_.assign(joints_.size(), 0.0);
    to_.assign(joints_.size(), 0.0);
    configure_ = true;  // the grasp search (FCL) is long work: service() does it, off the tick
    this->outputs_.set("object", ParameterValue(object_));  // read by others only once it completes
    return StepResult::running();
  }

  StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox&) override {
    if (verified_) {  // service() found the hand on the object: it is held from now on
      WorldObject* object = context.world.find_object(object_);
      if (!object) return StepResult::failed("the object to grasp disappeared");
      object->held_by = hand_;
      object->grip =
          pose(palm_link(*model_, hand_), context.robot.position, context.robot.base).inverse() * object->pose;
      return StepResult::completed();  // output `object` was declared in start(): nothing allocates here
    }
    const double u = std::clamp((context.time - start_) / duration_, 0.0, 1.0);
    const double s = quintic_ease(u);
    bool still = true;
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      command.set(joints_[i], from_[i] + (to_[i] - from_[i]) * s);
      still = still && std::abs(static_cast<double>(context.robot.velocity(joints_[i]))) <= 1e-4;
    }
    if (u < 1.0 || !still) return StepResult::running();
    verify_ = true;  // closed and still: service() measures the gap (FCL), off the tick
    return StepResult::running();
  }

  /// True until service() has found the grasp (after start()), and once the hand has closed and
  /// come to rest, until service() has measured the gap.
  bool needs_service() const noexcept override { return configure_ || verify_; }

  /// The long work, off the tick: first the grasp configuration (the skill's search, with the
  /// checks that the palm is there and the object not too thin), then, once the hand has closed,
  /// the gap between it and the object (FCL distance): touching, it is held at the next step;
  /// penetrating or apart, the grasp failed.
  StepResult service(TaskContext<R>& context, Outbox&) override {
    if (configure_) {
      configure_ = false;
      return configure(context);
    }
    verify_ = false;
    const WorldObject* object = context.world.find_object(object_);
    if (!object) return StepResult::failed("object '" + object_ + "' disappeared");
    const double gap = skill_->clearance(hand_, context.robot.position, context.robot.base, *object);
    if (gap < 0) return StepResult::failed("the hand penetrates '" + object_ + "'");
    if (gap > 1e-3)
      return StepResult::failed("object '" + object_ + "' is not held: the hand is " + std::to_string(gap) +
                                " m from it");
    verified_ = true;
    return StepResult::running();
  }

private:
  // The grasp of the object by the hand, where the hand closes to, and the checks before it moves.
  StepResult configure(TaskContext<R>& context) {
    const WorldObject* object = context.world.find_object(object_);
    if (!object) return StepResult::failed("there is no object called '" + object_ + "'");
    const int palm = palm_link(*model_, hand_);
    const Eigen::Isometry3d palm_now = pose(palm, context.robot.position, context.robot.base);
    const auto plan = skill_->configure(hand_, *object, palm_now);
    if (!plan.success) return StepResult::failed(plan.reason);
    const double off = (plan.palm_pose.translation() - palm_now.translation()).norm();
    if (off > tolerance_)
      return StepResult::failed("the hand is " + std::to_string(off) + " m from where it must be to grasp '" + object_ +
                                "': reach it first");
    if (plan.hand_positions.size() != joints_.size())
      return StepResult::failed("the grasp skill gave " + std::to_string(plan.hand_positions.size()) +
                                " hand positions for the " + std::to_string(joints_.size()) + " joints of hand '" +
                                model_->chains[hand_].name + "'");
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      from_[i] = static_cast<double>(context.robot.position(joints_[i]));
      to_[i] = plan.hand_positions[i];
    }
    if (joints_.size() == 1) {
      const int joint = joints_.front();
      if (closed_) {
        const Posture<R>* closed = closed_->chains.contains(hand_)                  ? &*closed_
                                   : mirrored_ && mirrored_->chains.contains(hand_) ? &*mirrored_
                                                                                    : nullptr;
        if (!closed) return StepResult::failed("the closed posture '" + closed_->name + "' is for another hand");
        // The open side of the closed posture: the joint limit farther from it.
        const double c = static_cast<double>(closed->position(joint));
        const double lo = static_cast<double>(model_->lower(joint)), hi = static_cast<double>(model_->upper(joint));
        const double open = std::abs(hi - c) >= std::abs(c - lo) ? hi : lo;
        if ((plan.gripper_position - c) * (open - c) < 0)
          return StepResult::failed("object '" + object_ + "' is too thin for the hand: it touches at opening " +
                                    std::to_string(plan.gripper_position) + ", beyond the closed posture '" +
                                    closed_->name + "' (" + std::to_string(c) + ")");
      }
      // Squeeze a little past the 0.5 mm contact gap of the configuration, so the jaws touch.
      to_[0] = plan.gripper_position + (plan.gripper_position > from_[0] ? 1 : -1) * -4e-4;
    }
    // A hand of many joints closes to where each finger is 0.5 mm from the object: within the
    // 1 mm service() accepts as held, and no finger pushes into it.
    start_ = context.time;
    return StepResult::running();
  }

  // The world pose of `link` at `q`, `base`, through the robot's kinematics policy.
  Eigen::Isometry3d pose(int link, const JointVector<R>& q, const BasePose& base) {
    return robot_kinematics<R>::pose(*model_, kinematics_, link, q, base).template cast<double>();
  }

  const RobotModel<R>* model_;
  std::shared_ptr<GraspingSkill<R>> skill_;
  std::string object_;
  double duration_, tolerance_;
  std::optional<Posture<R>> closed_, mirrored_;
  robot_kinematics_data<R> kinematics_;  // pose()'s workspace, sized once
  ChainId hand_ = 0;
  std::vector<int> joints_;        // the hand chain's joints
  std::vector<double> from_, to_;  // where each starts and where it closes to
  double start_ = 0;
  bool configure_ = false;                  // started: the grasp to find (service())
  bool verify_ = false, verified_ = false;  // closed: the gap to measure (service()); measured: touching
};
}  // namespace detail

template <class R>
std::unique_ptr<TaskRun<R>> GraspTask<R>::instantiate(const RobotModel<R>& model, const Parameters& parameters) const {
  return std::make_unique<detail::GraspRun<R>>(model, skill_, parameters.get<std::string>("object"),
                                               parameters.number("duration"), parameters.number("palm-tolerance"),
                                               closed_);
}

/// The release task: opens the hand to `open` (authored for one hand, mirrored for the other).
template <class R>
class ReleaseTask : public Task<R> {
public:
  /// A release task opening to `open` (the robot's ungrasp posture).
  ReleaseTask(Posture<R> open, std::string name = "release")
      : Task<R>(std::move(name), TaskClass::procedural, "singlehand", make_schema()), open_(std::move(open)) {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& parameters) const override;

private:
  static ParameterSchema make_schema() {
    ParameterSchema s;
    s.add({"duration", ParameterType::floating, ParameterValue(1.0), 0.05, 60.0});
    return s;
  }
  Posture<R> open_;
};

namespace detail {
template <class R>
class ReleaseRun final : public TaskRun<R> {
public:
  ReleaseRun(const RobotModel<R>& model, Posture<R> open, double duration)
      : model_(&model), open_(std::move(open)), duration_(duration) {}

  StepResult start(TaskContext<R>& context, Outbox&) override {
    hand_ = context.resolved[0];
    if (!context.granted.contains(open_.chains)) {
      try {
        open_ = mirror_posture(*model_, open_);
      } catch (const ModelError& error) {
        return StepResult::failed(error.what());
      }
      if (!context.granted.contains(open_.chains)) return StepResult::failed("the release posture is for another hand");
    }
    // Let go first: from now on the object stays where it is.
    for (auto& object : context.world.objects)
      if (object.held_by && *object.held_by == hand_) object.held_by.reset();
    from_ = context.robot.position;
    start_ = context.time;
    return StepResult::running();
  }

  StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox&) override {
    const double u = std::clamp((context.time - start_) / duration_, 0.0, 1.0);
    const double s = quintic_ease(u);
    for (int joint : open_.joints)
      command.set(joint, static_cast<double>(from_(joint) + (open_.position(joint) - from_(joint)) * s));
    if (u < 1.0) return StepResult::running();
    for (int joint : open_.joints)
      if (std::abs(static_cast<double>(context.robot.velocity(joint))) > 1e-4) return StepResult::running();
    return StepResult::completed();
  }

private:
  const RobotModel<R>* model_;
  Posture<R> open_;
  double duration_;
  ChainId hand_ = 0;
  JointVector<R> from_;
  double start_ = 0;
};
}  // namespace detail

template <class R>
std::unique_ptr<TaskRun<R>> ReleaseTask<R>::instantiate(const RobotModel<R>& model,
                                                        const Parameters& parameters) const {
  return std::make_unique<detail::ReleaseRun<R>>(model, open_, parameters.number("duration"));
}

}  // namespace taskmatrix
