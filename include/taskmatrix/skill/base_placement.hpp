#pragma once
/// \file base_placement.hpp
/// Base placement: where the planar base should stand for one arm to reach something. A stand
/// facing a point, with it in front of the arm's shoulder (stand_pose: where to walk to reach a
/// point); a search for where the arm can take an exact pose (find_stand: a short step when one
/// does, else a stand around the goal, free of collision, clear of the floor obstacles, that a
/// base path leads to); and the twist that puts the base onto a stand exactly (step_to_stand).

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/skill/inverse_kinematics.hpp>
#include <taskmatrix/skill/locomotion.hpp>
#include <taskmatrix/skill/motion_planning.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace taskmatrix {

/// Settings of base placement: every number stand_pose(), find_stand() and step_to_stand() use.
/// "The arm's length" is the straight arm's, shoulder (where its first joint sits) to tip.
struct BasePlacementOptions {
  // stand_pose()
  double reach_fraction = 0.7;  ///< stand_pose: the target this fraction of the arm's length ahead of the shoulder...
  /// ...or nearer, so it is within this fraction of the arm's length of the shoulder at its height...
  double height_reach_fraction = 0.95;
  double min_forward = 0.1;  ///< ...but at least this far ahead (m; a target far above or below the shoulder)
  /// stand_pose: the target this fraction of the arm's length outboard of the shoulder
  double outboard_fraction = 0.1;
  // find_stand()
  int ik_iterations = 500;         ///< find_stand: iteration limit of each arm-and-base solve (replaces the request's)
  unsigned seed = 11;              ///< find_stand: seed of the random arm configurations solves start from
  double max_step_distance = 0.3;  ///< find_stand: the farthest a step moves the base, m (farther: it walks)
  double max_step_turn = 0.6;      ///< find_stand: the most a step turns the base, rad (more: it walks)
  double turn_cost = 0.3;     ///< find_stand: m per rad; the step taken is the least distance plus this times the turn
  int step_random_arms = 11;  ///< find_stand: step solves from random arms, after the arm as it is and the guess
  int step_checks = 4;  ///< find_stand: base poses checked along a step (evenly, the last on the stand), arm as it is
  /// find_stand: m kept beyond path.clearance between the footprint and floor obstacles at a walked-to stand
  double stand_margin = 0.01;
  /// find_stand: walked-to stands are the shoulder's distance from the base axis plus this fraction of the arm's length from the point
  double ring_arm_fraction = 0.5;
  std::vector<double> approach_degrees{
      0,   45,  -45,  90,
      -90, 135, -135, 180};  ///< find_stand: sides to come from, degrees from the way from here to the point, in order
  std::vector<double> bearing_degrees{
      0, -45, -90, 45,
      90};  ///< find_stand: where the point is seen from a stand, degrees from ahead, negative towards the arm's side
  int stand_random_arms = 2;  ///< find_stand: solves per walked-to stand from random arms, after the arm as it is
  BasePathOptions path;       ///< find_stand: how walks to a stand are planned (a walked-to stand needs a path)
  // step_to_stand()
  double arrival_tolerance = 1e-7;  ///< step_to_stand: m and rad; nearer than this in both, the base is there
  /// step_to_stand: m and rad; nearer than this in both, the rest is commanded in one control period
  double final_approach = 1e-3;
  double step_gain = 3.0;  ///< step_to_stand: 1/s, twist per metre (or rad) still to go
  /// step_to_stand: of the base's linear and angular speed limits, the most it commands
  double step_speed_fraction = 0.5;
  double step_timeout = 10.0;     ///< step_to_stand: s after which it stops trying
  double control_period = 0.005;  ///< step_to_stand: s, the control period assumed when it is given none
};

/// Where find_stand() says to stand, or why there is no such place.
template <class R>
struct Stand {
  bool success = false;     ///< a stand was found
  std::string reason;       ///< why not, when it was not
  BasePose base;            ///< where the base stands
  JointVector<R> position;  ///< the joints there: the arm takes the goal pose, the other joints as they were
  bool walk = false;        ///< false: a step (straight there, the arm as it is); true: walk there along a base path
};

/// What find_stand() looks for a stand for, and from where.
template <class R>
struct StandRequest {
  IkGoal goal;              ///< the pose the arm must take (kind pose)
  IkOptions ik;             ///< how exactly (its iteration limit is BasePlacementOptions::ik_iterations)
  JointVector<R> position;  ///< the joints now: the arm as it is seeds the first solves and is held along a step
  BasePose base;            ///< where the base is now
  /// the point walked-to stands are sought around (an object, a place)
  Eigen::Vector3d around = Eigen::Vector3d::Zero();
  std::optional<BasePose>
      guess;  ///< a base pose tried first with the arm as it is (e.g. carrying: where the base must go)
  std::string goal_name = "goal";  ///< how reasons name the goal
};

/// Base placement for one arm of robot `R`; holds an arm-and-base IK solver, so repeated searches
/// do not allocate it.
template <class R>
class BasePlacement {
public:
  /// Placement for the arm chain `arm` of `model` (its tip link is the one that reaches).
  BasePlacement(const RobotModel<R>& model, ChainId arm, BasePlacementOptions options = {})
      : model_(&model), arm_(arm), options_(std::move(options)), ik_(model, ChainSet::of(arm)), kinematics_(model) {
    const auto tip = model.description.find_link(model.chains[arm].tip_link);
    if (!tip)
      throw ModelError("base placement: arm '" + model.chains[arm].name + "' has no tip link '" +
                       model.chains[arm].tip_link + "'");
    tip_ = *tip;
    // The shoulder point: where the first joint sits (its child link's frame origin), not the link
    // it hangs from, which may be the whole torso.
    const int first = model.chains[arm].joints.front();
    shoulder_ =
        model.description.joints[static_cast<std::size_t>(model.joint_of_index[static_cast<std::size_t>(first)])]
            .child_link;
  }

  /// The settings.
  const BasePlacementOptions& options() const noexcept { return options_; }

  /// The straight arm's length, shoulder (where its first joint sits) to tip, the other joints at `q`.
  double arm_length(const JointVector<R>& q) const {
    const JointVector<R> straight = straight_arm(q);
    return (pose(tip_, straight).translation() - pose(shoulder_, straight).translation()).norm();
  }

  /// Where the base should stand to reach `target` with the joints at `q`: facing it (as seen from
  /// `base`), with it straight in front of the arm's shoulder at reach_fraction of the arm's length
  /// ahead (nearer when the target's height leaves less), outboard_fraction of it outboard.
  BasePose stand_pose(const JointVector<R>& q, const BasePose& base, const Eigen::Vector3d& target) const {
    const JointVector<R> straight = straight_arm(q);
    const Eigen::Vector3d s = pose(shoulder_, straight).translation();  // in the base frame
    const double length = (pose(tip_, straight).translation() - s).norm();
    const double height = target.z() - s.z();
    // Well out in front of the body, but no farther than the arm reaches at that height.
    const double least = options_.min_forward * options_.min_forward;
    const double forward =
        std::min(options_.reach_fraction * length,
                 std::sqrt(std::max(least, std::pow(options_.height_reach_fraction * length, 2) - height * height)));
    const double yaw = std::atan2(target.y() - base.y, target.x() - base.x);
    // A little outboard of the shoulder, so the arm swings clear of the body rather than across it.
    const double outboard = s.y() + std::copysign(options_.outboard_fraction * length, s.y());
    const Eigen::Vector2d offset = Eigen::Rotation2Dd(yaw) * Eigen::Vector2d(s.x() + forward, outboard);
    const Eigen::Vector2d stand = target.head<2>() - offset;
    return BasePose{stand.x(), stand.y(), yaw};
  }

  /// Where to stand for the arm to take the exact pose `request.goal`: first a step from here (the
  /// arm-and-base solve from the current base, from the guess, then from random arms; the least
  /// move within max_step_distance and max_step_turn, free of collision there and along the straight
  /// way with the arm as it is); else a walk to the guess, or to stands around `request.around`
  /// from every side in approach_degrees, with the point at each bearing_degrees. A walked-to stand
  /// is taken when the solve converges there, the robot there is free of collision, its footprint
  /// (a disc of `radius`) keeps path.clearance plus stand_margin from every floor obstacle and a
  /// base path leads there. Collision is as `planner` checks it in `world`.
  Stand<R> find_stand(const StandRequest<R>& request, const WorldState& world, MotionPlanningSkill<R>& planner,
                      const std::vector<FloorObstacle>& obstacles, double radius) {
    IkOptions ik = request.ik;
    ik.max_iterations = options_.ik_iterations;
    std::mt19937 rng(options_.seed);
    Stand<R> stand;
    if (find_step(request, ik, world, planner, rng, stand)) return stand;
    find_walk(request, ik, world, planner, obstacles, radius, rng, stand);
    return stand;
  }

  /// The base twist (base frame) that puts the base at `base` onto `stand` exactly: proportional
  /// (step_gain, within step_speed_fraction of the limits), the last bit (final_approach) in one
  /// control `period` (control_period when 0). None once there (arrival_tolerance) or after
  /// step_timeout of trying (`elapsed`, s).
  std::optional<BaseVelocity> step_to_stand(const BasePose& base, const BasePose& stand, double elapsed,
                                            double period = 0) const {
    const BasePose& b = base;
    const double dx = stand.x - b.x, dy = stand.y - b.y, dyaw = std::remainder(stand.yaw - b.yaw, 2 * M_PI);
    const double there = options_.arrival_tolerance;
    if ((std::hypot(dx, dy) < there && std::abs(dyaw) < there) || elapsed > options_.step_timeout) return std::nullopt;
    const double forward = std::cos(b.yaw) * dx + std::sin(b.yaw) * dy,
                 left = -std::sin(b.yaw) * dx + std::cos(b.yaw) * dy;
    const double dt = period > 0 ? period : options_.control_period;
    const bool last = std::hypot(dx, dy) < options_.final_approach && std::abs(dyaw) < options_.final_approach;
    const double gain = last ? 1.0 / dt : options_.step_gain;  // 1/s
    BaseVelocity v{gain * forward, gain * left, gain * dyaw};
    const double speed = std::hypot(v.forward, v.left),
                 top = options_.step_speed_fraction * model_->base.max_linear_velocity;
    if (speed > top) {
      v.forward *= top / speed;
      v.left *= top / speed;
    }
    const double turn = options_.step_speed_fraction * model_->base.max_angular_velocity;
    v.turn = std::clamp(v.turn, -turn, turn);
    return v;
  }

private:
  // The pose of `link` in the base frame at `q`, through the robot's kinematics policy.
  Eigen::Isometry3d pose(int link, const JointVector<R>& q) const {
    return robot_kinematics<R>::pose(*model_, kinematics_, link, q, BasePose{}).template cast<double>();
  }

  // `q` with the arm's joints at zero (or the limit nearest it).
  JointVector<R> straight_arm(const JointVector<R>& q) const {
    const auto& m = *model_;
    JointVector<R> straight = q;
    for (int joint : m.chains[arm_].joints)
      straight(joint) = std::clamp(robot_scalar<R>(0), m.lower(joint), m.upper(joint));
    return straight;
  }

  // The least step within the limits; true (and `stand` set) when there is one.
  bool find_step(const StandRequest<R>& request, const IkOptions& ik, const WorldState& world,
                 MotionPlanningSkill<R>& planner, std::mt19937& rng, Stand<R>& stand) {
    const BasePose& here = request.base;
    auto moved = [&](const BasePose& b) {
      return std::hypot(b.x - here.x, b.y - here.y) +
             options_.turn_cost * std::abs(std::remainder(b.yaw - here.yaw, 2 * M_PI));
    };
    std::string collision;
    double best = std::numeric_limits<double>::infinity();
    for (int attempt = 0; attempt < 2 + options_.step_random_arms; ++attempt) {
      JointVector<R> q = request.position;
      BasePose b = here;
      if (attempt == 1) {
        if (!request.guess) continue;
        b = *request.guess;
      } else if (attempt > 1) {
        randomise_joints(*model_, model_->chains[arm_].joints, q, rng);
      }
      const BaseIkResult<R> solved = ik_.solve_with_base(request.goal, q, b, ik);
      if (!solved.converged) continue;
      q = solved.position;
      b = solved.base;
      if (std::hypot(b.x - here.x, b.y - here.y) > options_.max_step_distance ||
          std::abs(std::remainder(b.yaw - here.yaw, 2 * M_PI)) > options_.max_step_turn)
        continue;
      if (!(moved(b) < best) || !planner.valid(q, b, world, &collision)) continue;
      bool clear = true;
      for (int k = 1; k <= options_.step_checks; ++k) {
        const double s = static_cast<double>(k) / options_.step_checks;
        const BasePose between{here.x + s * (b.x - here.x), here.y + s * (b.y - here.y),
                               here.yaw + s * std::remainder(b.yaw - here.yaw, 2 * M_PI)};
        clear = clear && planner.valid(request.position, between, world, &collision);
      }
      if (!clear) continue;
      best = moved(b);
      stand.base = b;
      stand.position = q;
    }
    if (!(best < std::numeric_limits<double>::infinity())) return false;
    stand.success = true;
    stand.walk = false;
    return true;
  }

  // A stand to walk to: the guess, then around the point; true (and `stand` set) when there is
  // one, else `stand.reason` says why the last place tried was not taken.
  bool find_walk(const StandRequest<R>& request, const IkOptions& ik, const WorldState& world,
                 MotionPlanningSkill<R>& planner, const std::vector<FloorObstacle>& obstacles, double radius,
                 std::mt19937& rng, Stand<R>& stand) {
    const auto& m = *model_;
    const BasePose& here = request.base;
    const double keep = radius + options_.path.clearance + options_.stand_margin;
    std::string collision, why = "no arm-and-base configuration found";
    auto walk_to = [&](const BasePose& from, const JointVector<R>& arm) {
      const BaseIkResult<R> solved = ik_.solve_with_base(request.goal, arm, from, ik);
      if (!solved.converged) return false;
      const BasePose& b = solved.base;
      for (const auto& obstacle : obstacles)
        if (obstacle.distance(Eigen::Vector2d(b.x, b.y)) < keep) {
          why = "every place found is too close to '" + obstacle.name + "'";
          return false;
        }
      if (!planner.valid(solved.position, b, world, &collision)) {
        why = "the hand reaches the " + request.goal_name + " only in collision: " + collision;
        return false;
      }
      if (!plan_base_path(here, b, obstacles, radius, options_.path).success) {
        why = "no way to walk to where the hand reaches the " + request.goal_name;
        return false;
      }
      stand.base = b;
      stand.position = solved.position;
      stand.success = true;
      stand.walk = true;
      return true;
    };
    if (request.guess && walk_to(*request.guess, request.position)) return true;
    // Around the object or place, nearest side first, with it in front or to either side.
    const Eigen::Vector3d s = pose(shoulder_, request.position).translation();
    const double side = s.y() < 0 ? 1.0 : -1.0;  // the arm's side is to the right for a right arm
    const double distance = s.head<2>().norm() + options_.ring_arm_fraction * arm_length(request.position);
    const Eigen::Vector2d object = request.around.template head<2>();
    const double toward = std::atan2(object.y() - here.y, object.x() - here.x);
    const double deg = M_PI / 180;
    for (double approach : options_.approach_degrees) {
      const double from = toward + approach * deg;       // the direction the robot comes from, towards the object
      for (double bearing : options_.bearing_degrees) {  // where the object is, seen from the robot
        for (int attempt = 0; attempt <= options_.stand_random_arms; ++attempt) {
          JointVector<R> q = request.position;
          if (attempt > 0) randomise_joints(m, m.chains[arm_].joints, q, rng);
          if (walk_to(BasePose{object.x() - distance * std::cos(from), object.y() - distance * std::sin(from),
                               from - side * bearing * deg},
                      q))
            return true;
        }
      }
    }
    stand.reason = why;
    return false;
  }

  const RobotModel<R>* model_;
  ChainId arm_;
  BasePlacementOptions options_;
  InverseKinematics<R> ik_;
  mutable robot_kinematics_data<R> kinematics_;  // pose()'s workspace, sized once
  int tip_ = -1, shoulder_ = -1;
};

}  // namespace taskmatrix
