#pragma once
/// \file grasp_skill.hpp
/// GraspingSkill<R> bound to FCL: GraspPlanner (one-joint grippers) and HandGraspPlanner (hands of
/// many joints, described by a `<hand>` in the chain map) for configurations, CollisionModel for
/// contact.

#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/collision/hand_grasp.hpp>
#include <taskmatrix/skill/grasping.hpp>

#include <algorithm>
#include <atomic>
#include <map>
#include <memory>
#include <mutex>

namespace taskmatrix::collision {

/// The grasp skill over FCL for every hand of robot `R`. Safe to share between threads (a grasp
/// measures its gap on the execution manager's planning worker): its calls are serialised.
template <class R>
class GraspSkill final : public GraspingSkill<R> {
public:
  /// A skill for `model` with the collision exclusions its `resources` name (a LoadError when they
  /// name none); its hands are checked as by the constructor below.
  GraspSkill(const RobotModel<R>& model, const RobotResources& resources)
      : GraspSkill(model, read_collision_exclusions(model, resources)) {}
  /// A skill with explicit collision exclusions (for robots without an exclusions file). The
  /// robot's hands (`lefthand`, `righthand`) are checked now: when it has hands and the grasp
  /// planner can use none of them (a many-fingered hand, say), this throws ModelError with each
  /// hand's reason, so that grasping tasks load as not applicable instead of failing when they run.
  GraspSkill(const RobotModel<R>& model, const AllowedCollisions& allowed)
      : model_(&model), allowed_(allowed), collision_(model, allowed) {
    std::string refused;
    bool any_hand = false, usable = false;
    for (const char* name : {"lefthand", "righthand"}) {
      const auto hand = model.chains.find(name);
      if (!hand || model.chains[*hand].joints.empty()) continue;
      any_hand = true;
      try {
        planner(*hand);
        usable = true;
      } catch (const ModelError& error) {
        refused += std::string(refused.empty() ? "" : "; ") + error.what();
      }
    }
    if (any_hand && !usable) throw ModelError(refused);
  }

  GraspPlan configure(ChainId hand, const WorldObject& object, const Eigen::Isometry3d& palm_now) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto grasp = planner(hand).configure(object, palm_now);
    GraspPlan out;
    out.success = grasp.success;
    out.reason = grasp.reason;
    out.palm_link = grasp.palm_link;
    out.palm_pose = grasp.palm_pose;
    out.gripper_position = grasp.gripper_position;
    out.hand_positions = grasp.hand_positions;
    out.force_closure = grasp.quality.force_closure;
    out.quality = grasp.quality.epsilon;
    if (out.success && require_force_closure_ && !out.force_closure) {
      out.success = false;
      out.reason = "the grasp of '" + object.name + "' is not force-closure (" + std::to_string(grasp.contacts.size()) +
                   " contacts): " + grasp.quality.reason;
    }
    return out;
  }

  /// Refuse grasps that are not force-closure (default: accept them, as a parallel gripper's
  /// pinch of a ball is often good enough in practice). Safe to call while the skill is in use.
  void require_force_closure(bool required = true) noexcept { require_force_closure_ = required; }

  double clearance(ChainId hand, const JointVector<R>& q, const BasePose& base, const WorldObject& object) override {
    std::lock_guard<std::mutex> lock(mutex_);
    WorldState world;
    world.objects.push_back(object);
    world.objects.back().held_by.reset();  // measure against the hand, whoever holds it
    collision_.set_world(world);
    collision_.update(q, base);
    const auto links = hand_links(hand);
    std::vector<WorldContact> contacts;
    collision_.world_collision(&contacts);
    for (const auto& contact : contacts)
      if (std::find(links.begin(), links.end(), contact.link) != links.end()) return -1;  // penetrating
    double nearest = std::numeric_limits<double>::infinity();
    for (int link : links)
      if (!model_->description.links[static_cast<std::size_t>(link)].collision.empty())
        nearest = std::min(nearest, collision_.distance(link, object.name));
    return nearest;
  }

private:
  // The hand's links, its palm, and everything fixed to them (the jaw).
  std::vector<int> hand_links(ChainId hand) const {
    std::vector<int> links = collision_.hand_links(hand);
    const auto& description = model_->description;
    for (std::size_t l = 1; l < description.links.size(); ++l) {
      const auto& joint = description.joints[static_cast<std::size_t>(description.links[l].parent_joint)];
      if (joint.type == JointType::fixed && std::find(links.begin(), links.end(), joint.parent_link) != links.end() &&
          std::find(links.begin(), links.end(), static_cast<int>(l)) == links.end())
        links.push_back(static_cast<int>(l));
    }
    return links;
  }

  // A hand's planner: for many joints from its <hand>, else the one-joint gripper's.
  struct Planner {
    std::unique_ptr<GraspPlanner<R>> gripper;
    std::unique_ptr<HandGraspPlanner<R>> hand;
    GraspConfiguration configure(const WorldObject& object, const Eigen::Isometry3d& palm_now) const {
      return hand ? hand->configure(object, palm_now) : gripper->configure(object, palm_now);
    }
  };
  Planner& planner(ChainId hand) {
    auto it = planners_.find(hand);
    if (it == planners_.end()) {
      Planner made;
      if (model_->hand_of(hand))
        made.hand = std::make_unique<HandGraspPlanner<R>>(*model_, hand, allowed_);
      else
        made.gripper = std::make_unique<GraspPlanner<R>>(*model_, hand);
      it = planners_.emplace(hand, std::move(made)).first;
    }
    return it->second;
  }
  std::mutex mutex_;
  std::atomic<bool> require_force_closure_{false};
  const RobotModel<R>* model_;
  AllowedCollisions allowed_;  // the robot's exclusions, for the hands' checks against themselves
  robot_collision<R> collision_;
  std::map<ChainId, Planner> planners_;
};

}  // namespace taskmatrix::collision
