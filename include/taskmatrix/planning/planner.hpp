#pragma once
/// \file planner.hpp
/// MotionPlanner<R>: collision-free joint-space paths for some chains with OMPL, the FCL collision
/// model as the state validity checker. Returns way-points only; timing them is the motion layer's
/// job. This folder is the only place that includes OMPL.

#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/core/chain_set.hpp>
#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/posture.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/motion/path_timing.hpp>
#include <taskmatrix/planning/detail/plan_seeds.hpp>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace taskmatrix::planning {

/// The outcome of one planning request.
template <class R>
struct PlanResult {
  bool success = false;                   ///< true when `waypoints` is a collision-free path to the goal
  std::string reason;                     ///< why planning failed (empty on success)
  std::vector<JointVector<R>> waypoints;  ///< full joint vectors, start first, goal last (empty on failure)
  double planning_time = 0;               ///< wall-clock seconds spent in plan(), checks and simplification included
  std::string planner;                    ///< the OMPL planner used
};

/// How to plan.
struct PlannerOptions {
  std::string planner = "RRTConnect";  ///< an entry of known_planners()
  double time_budget = 2.0;            ///< seconds the OMPL planner may search
  /// Largest joint-space step (Euclidean, in rad, or m for prismatic joints) between two states
  /// checked along a motion; converted to OMPL's fraction of the space's extent.
  double resolution = 0.01;
  /// The plan's random seed: every generator the plan makes is seeded from it, so a plan gives the
  /// same path whatever other plans run, on any thread (planning/detail/plan_seeds.hpp). Only
  /// KPIECE1, BKPIECE1, SBL and BITstar also reset OMPL's global seed. 0 is refused.
  std::uint32_t seed = 1;
  bool simplify = true;  ///< shortcut and smooth the path (PathSimplifier)
  BasePose base;         ///< where the robot stands in the world
};

namespace detail {

/// Makes a planner whose own generator is seeded from the plan's seed.
using PlannerFactory =
    std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr&, std::uint32_t plan_seed)>;

/// A planner plan() knows: its name, how to make it, and whether it keeps generators a subclass
/// cannot reach (see plan_seeds.hpp), so that OMPL's global seed must be reset to make it.
struct PlannerEntry {
  std::string name;
  PlannerFactory make;
  bool global_seed = false;
};

template <class P>
PlannerEntry planner_entry(std::string name, bool global_seed = false) {
  return {std::move(name),
          [](const ompl::base::SpaceInformationPtr& si, std::uint32_t plan_seed) -> ompl::base::PlannerPtr {
            return std::make_shared<Seeded<P>>(stream_seed(plan_seed, planner_stream), si);
          },
          global_seed};
}

inline const std::vector<PlannerEntry>& planner_table() {
  namespace og = ompl::geometric;
  static const std::vector<PlannerEntry> table = {
      planner_entry<og::RRTConnect>("RRTConnect"),
      planner_entry<og::RRT>("RRT"),
      planner_entry<og::RRTstar>("RRTstar"),
      planner_entry<og::PRM>("PRM"),
      // KPIECE's discretisation keeps a private generator; SBL and KPIECE grid with the state
      // space's default projection, a random one OMPL draws with a generator of its own.
      planner_entry<og::KPIECE1>("KPIECE1", true),
      planner_entry<og::BKPIECE1>("BKPIECE1", true),
      planner_entry<og::EST>("EST"),
      planner_entry<og::SBL>("SBL", true),
      // BIT*'s generators live in its implicit graph. It defaults to k-nearest and warns unless it
      // is given that variant's name.
      {"BITstar",
       [](const ompl::base::SpaceInformationPtr& si, std::uint32_t) -> ompl::base::PlannerPtr {
         return std::make_shared<og::BITstar>(si, "kBITstar");
       },
       true},
  };
  return table;
}

/// Lowers OMPL's process-wide log level to warnings while any plan runs, and puts the user's level
/// back when the last plan ends, whatever order plans on several threads end in.
class QuietOmpl {
public:
  QuietOmpl() {
    const std::lock_guard<std::mutex> lock(state().mutex);
    if (state().users++ == 0) {
      state().saved = ompl::msg::getLogLevel();
      ompl::msg::setLogLevel(std::max(state().saved, ompl::msg::LOG_WARN));
    }
  }
  ~QuietOmpl() {
    const std::lock_guard<std::mutex> lock(state().mutex);
    if (--state().users == 0) ompl::msg::setLogLevel(state().saved);
  }
  QuietOmpl(const QuietOmpl&) = delete;
  QuietOmpl& operator=(const QuietOmpl&) = delete;

  /// Resets OMPL's seed generator without its warning that random numbers were drawn before (they
  /// were, and every generator made afterwards draws its seed from the new sequence all the same).
  static void reset_global_seed(std::uint_fast32_t seed) {
    const std::lock_guard<std::mutex> lock(state().mutex);
    const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    ompl::msg::setLogLevel(level);
  }

private:
  struct State {
    std::mutex mutex;
    int users = 0;
    ompl::msg::LogLevel saved = ompl::msg::LOG_INFO;
  };
  static State& state() {
    static State shared;
    return shared;
  }
};

}  // namespace detail

/// The planner names plan() accepts.
inline std::vector<std::string> known_planners() {
  std::vector<std::string> names;
  for (const auto& entry : detail::planner_table()) names.push_back(entry.name);
  return names;
}

/// Plans collision-free joint-space paths for a set of chains; every other joint stays at its
/// start value. Owns a collision model and a world. One plan at a time per planner; planners of
/// their own plan on several threads at once, each with its own random numbers.
template <class R>
class MotionPlanner {
public:
  /// A planner for `model` whose self-collision check skips `allowed` (load the robot's file with
  /// collision::read_collision_exclusions()). `model` must outlive the planner.
  MotionPlanner(const RobotModel<R>& model, const collision::AllowedCollisions& allowed)
      : model_(&model), collision_(model, allowed), scratch_(model.constant(0)) {
    collision_.set_world(WorldState{});
  }

  /// Replaces the obstacles. An object a hand holds is carried with the hand in every check, and
  /// must clear everything but that hand (see collision::CollisionModel::set_world).
  void set_world(const WorldState& world) { collision_.set_world(world); }
  /// The collision model the planner checks with (placed at the last checked state).
  robot_collision<R>& collision() noexcept { return collision_; }

  /// Plans from `start` to `goal` moving only the joints of `chains`; `goal`'s other entries are
  /// ignored. Fails with a reason (never a straight line) when the start or goal is invalid or no
  /// path is found in the budget. Throws ModelError for an unknown planner, wrong vector sizes, no
  /// joint to plan or a non-positive budget or resolution.
  PlanResult<R> plan(ChainSet chains, const JointVector<R>& start, const JointVector<R>& goal,
                     const PlannerOptions& options = {}) {
    const auto started = std::chrono::steady_clock::now();
    const auto& model = *model_;
    const detail::PlannerEntry& planner_kind = find_planner(options.planner);
    if (start.size() != model.dof() || goal.size() != model.dof())
      throw ModelError("robot '" + model.name + "': plan() needs joint vectors of size " + std::to_string(model.dof()));
    if (!(options.time_budget > 0) || !(options.resolution > 0))
      throw ModelError("plan() needs a positive time budget and resolution");
    if (options.seed == 0) throw ModelError("plan() needs a non-zero seed (OMPL ignores 0)");
    std::vector<int> joints;
    chains.for_each([&](ChainId id) {
      for (int joint : model.chains[id].joints) joints.push_back(joint);
    });
    std::sort(joints.begin(), joints.end());
    joints.erase(std::unique(joints.begin(), joints.end()), joints.end());
    if (joints.empty()) throw ModelError("robot '" + model.name + "': the chains to plan have no joints");

    PlanResult<R> result;
    result.planner = options.planner;
    auto finish = [&](std::string reason) {
      result.reason = std::move(reason);
      result.success = result.reason.empty();
      if (!result.success) result.waypoints.clear();
      result.planning_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      return result;
    };

    JointVector<R> target = start;
    for (int joint : joints) target(joint) = goal(joint);
    for (int i = 0; i < model.dof(); ++i)
      if (!(start(i) >= model.lower(i) && start(i) <= model.upper(i)))
        return finish("start outside joint limits: " + model.joint_names[static_cast<std::size_t>(i)]);
    for (int joint : joints)
      if (!(target(joint) >= model.lower(joint) && target(joint) <= model.upper(joint)))
        return finish("goal outside joint limits: " + model.joint_names[static_cast<std::size_t>(joint)]);
    base_ = options.base;
    collision_.update(start, base_);
    if (collision_.in_collision()) return finish("start in collision: " + collision_.collisions());
    collision_.update(target, base_);
    if (collision_.in_collision()) return finish("goal in collision: " + collision_.collisions());

    namespace ob = ompl::base;
    namespace og = ompl::geometric;
    const detail::QuietOmpl quiet;
    const auto dimension = static_cast<unsigned int>(joints.size());
    auto space = std::make_shared<ob::RealVectorStateSpace>(dimension);
    ob::RealVectorBounds bounds(dimension);
    constexpr double pi = 3.14159265358979323846;
    for (unsigned int k = 0; k < dimension; ++k) {
      const int joint = joints[k];
      // Joints without limits get one turn around where they start and end.
      const double lo = static_cast<double>(model.lower(joint)), hi = static_cast<double>(model.upper(joint));
      const double s = static_cast<double>(start(joint)), g = static_cast<double>(target(joint));
      bounds.setLow(k, std::isfinite(lo) ? lo : std::min(s, g) - pi);
      bounds.setHigh(k, std::isfinite(hi) ? hi : std::max(s, g) + pi);
      if (!(bounds.high[k] > bounds.low[k])) bounds.setHigh(k, bounds.low[k] + 1e-9);  // a locked joint
    }
    space->setBounds(bounds);
    // Every generator this plan makes is seeded from options.seed (plan_seeds.hpp); its OMPL
    // objects are made under the construction lock, which is released before the search.
    detail::seed_samplers(*space, options.seed);
    std::unique_lock<std::recursive_mutex> making(detail::construction_mutex());
    if (planner_kind.global_seed)
      detail::QuietOmpl::reset_global_seed(detail::stream_seed(options.seed, detail::global_stream));
    og::SimpleSetup setup(space);
    scratch_ = start;
    setup.setStateValidityChecker([this, &joints](const ob::State* state) { return valid_state(joints, state); });
    const double extent = space->getMaximumExtent();
    setup.getSpaceInformation()->setStateValidityCheckingResolution(std::min(options.resolution / extent, 0.5));
    ob::ScopedState<> from(space), to(space);
    for (unsigned int k = 0; k < dimension; ++k) {
      from[k] = static_cast<double>(start(joints[k]));
      to[k] = static_cast<double>(target(joints[k]));
    }
    setup.setStartAndGoalStates(from, to, 1e-9);
    // Any path satisfies the objective, so optimising planners (PRM, RRT*, BIT*) return their
    // first solution instead of using the whole budget; simplification shortens it afterwards.
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(setup.getSpaceInformation());
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    setup.setOptimizationObjective(objective);
    setup.setPlanner(planner_kind.make(setup.getSpaceInformation(), options.seed));
    setup.setup();
    setup.getPathSimplifier() = std::make_shared<detail::Seeded<og::PathSimplifier>>(
        detail::stream_seed(options.seed, detail::simplifier_stream), setup.getSpaceInformation(),
        setup.getProblemDefinition()->getGoal(), objective);
    making.unlock();
    const ob::PlannerStatus status = setup.solve(options.time_budget);
    if (!setup.haveExactSolutionPath() || status != ob::PlannerStatus::EXACT_SOLUTION) {
      std::ostringstream reason;
      reason << "no path found within " << options.time_budget << " s by " << options.planner;
      if (status != ob::PlannerStatus::TIMEOUT && status != ob::PlannerStatus::APPROXIMATE_SOLUTION)
        reason << " (" << status.asString() << ")";
      return finish(reason.str());
    }
    if (options.simplify) setup.simplifySolution();
    const og::PathGeometric& path = setup.getSolutionPath();
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      const auto* values = path.getState(i)->as<ob::RealVectorStateSpace::StateType>()->values;
      JointVector<R> q = start;
      for (unsigned int k = 0; k < dimension; ++k) q(joints[k]) = static_cast<robot_scalar<R>>(values[k]);
      result.waypoints.push_back(std::move(q));
    }
    // The ends are the caller's exact vectors, not OMPL's copies of them.
    result.waypoints.front() = start;
    if ((result.waypoints.back() - target).cwiseAbs().maxCoeff() > 1e-6) result.waypoints.push_back(target);
    result.waypoints.back() = target;
    return finish("");
  }

  /// plan() to a posture: its joints must belong to `chains`.
  PlanResult<R> plan(ChainSet chains, const JointVector<R>& start, const Posture<R>& goal,
                     const PlannerOptions& options = {}) {
    std::vector<int> planned;
    chains.for_each([&](ChainId id) {
      for (int joint : model_->chains[id].joints) planned.push_back(joint);
    });
    for (int joint : goal.joints)
      if (std::find(planned.begin(), planned.end(), joint) == planned.end())
        throw ModelError("posture '" + goal.name + "' sets joint '" +
                         model_->joint_names[static_cast<std::size_t>(joint)] +
                         "', which is not in the chains to plan");
    JointVector<R> target = start;
    goal.apply_to(target);
    return plan(chains, start, target, options);
  }

  /// plan() to a posture over the posture's own chains.
  PlanResult<R> plan(const JointVector<R>& start, const Posture<R>& goal, const PlannerOptions& options = {}) {
    return plan(goal.chains, start, goal, options);
  }

  /// True when `q` is within limits and free of self and world collision; `why` gets the contacts.
  bool valid(const JointVector<R>& q, const BasePose& base = {}, std::string* why = nullptr) {
    for (int i = 0; i < model_->dof(); ++i)
      if (!(q(i) >= model_->lower(i) && q(i) <= model_->upper(i))) {
        if (why) *why = "joint '" + model_->joint_names[static_cast<std::size_t>(i)] + "' outside its limits";
        return false;
      }
    collision_.update(q, base);
    if (!collision_.in_collision()) return true;
    if (why) *why = collision_.collisions();
    return false;
  }

  /// Checks a plan densely: every state on the straight segments between way-points, at most
  /// `resolution` apart (Euclidean joint-space distance), ends included. `why` names the first
  /// colliding state's segment and contacts.
  bool path_is_collision_free(const PlanResult<R>& result, double resolution, std::string* why = nullptr,
                              const BasePose& base = {}) {
    if (!(resolution > 0)) throw ModelError("path_is_collision_free needs a positive resolution");
    if (result.waypoints.empty()) {
      if (why) *why = "the plan has no way-points";
      return false;
    }
    for (std::size_t i = 0; i + 1 < result.waypoints.size() || i == 0; ++i) {
      const JointVector<R>& a = result.waypoints[i];
      const JointVector<R>& b = i + 1 < result.waypoints.size() ? result.waypoints[i + 1] : a;
      const int steps = std::max(1, static_cast<int>(std::ceil(static_cast<double>((b - a).norm()) / resolution)));
      for (int s = 0; s <= steps; ++s) {
        const JointVector<R> q = a + (b - a) * (static_cast<robot_scalar<R>>(s) / static_cast<robot_scalar<R>>(steps));
        std::string reason;
        if (!valid(q, base, &reason)) {
          if (why)
            *why = "segment " + std::to_string(i) + " at " + std::to_string(s) + "/" + std::to_string(steps) + ": " +
                   reason;
          return false;
        }
      }
    }
    return true;
  }

private:
  static const detail::PlannerEntry& find_planner(const std::string& name) {
    for (const auto& entry : detail::planner_table())
      if (entry.name == name) return entry;
    std::string list;
    for (const auto& entry : detail::planner_table()) list += (list.empty() ? "" : ", ") + entry.name;
    throw ModelError("unknown planner '" + name + "' (known: " + list + ")");
  }

  bool valid_state(const std::vector<int>& joints, const ompl::base::State* state) {
    const auto* values = state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
    for (std::size_t k = 0; k < joints.size(); ++k) scratch_(joints[k]) = static_cast<robot_scalar<R>>(values[k]);
    collision_.update(scratch_, base_);
    return !collision_.in_collision();
  }

  const RobotModel<R>* model_;
  robot_collision<R> collision_;
  JointVector<R> scratch_;  // the state being checked: frozen joints at the start, planned ones from OMPL
  BasePose base_;
};

/// Free-function form of MotionPlanner::path_is_collision_free, for tests and callers holding a planner.
template <class R>
bool path_is_collision_free(MotionPlanner<R>& planner, const PlanResult<R>& result, double resolution,
                            std::string* why = nullptr) {
  return planner.path_is_collision_free(result, resolution, why);
}

/// The planned path as a time-parameterized trajectory of `chains`' joints: the straight segments
/// the planner checked, followed exactly, at rest at each way-point, within velocity and
/// acceleration limits (time_path). Throws ModelError for a failed plan.
template <class R>
JointTrajectory<R> planned_trajectory(const RobotModel<R>& model, ChainSet chains, const PlanResult<R>& plan) {
  if (!plan.success) throw ModelError("planned_trajectory: the plan failed: " + plan.reason);
  return time_path(model, chains, plan.waypoints);
}

}  // namespace taskmatrix::planning
