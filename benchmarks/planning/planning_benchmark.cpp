// Seeded posture plans (rest to wave-ready, right arm) among a few boxes: TaskMatrix's
// MotionPlanner against bare OMPL SimpleSetup with RRTConnect and the same state checker (the
// TaskMatrix collision model on the full joint vector), the same resolution, the same budget and
// the same simplification. Each benchmark runs a fixed 100 plans, seeds 1..100; success_rate is the
// fraction solved, the time is per plan. Same binary, same flags.
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/planning/planner.hpp>

#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <random>
#include <vector>

using namespace taskmatrix;
using robots::Humanoid26;

namespace {

constexpr double budget = 1.0;
constexpr double resolution = 0.01;
constexpr int plans = 100;

const RobotModel<Humanoid26>& model() { return bench::model<Humanoid26>(); }

struct Problem {
  JointVector<Humanoid26> start, goal;
  Posture<Humanoid26> wave;
  WorldState world;
};

/// Rest to wave-ready with a box on the straight line's midpoint and three seeded boxes around the
/// arm's workspace that touch neither the start nor the goal.
const Problem& problem() {
  static const Problem p = [] {
    const auto& m = model();
    Problem out;
    const std::string dir = io::robots_directory() + "/humanoid26/postures/";
    const auto rest = io::read_posture(m, dir + "rest.xml");
    out.wave = io::read_posture(m, dir + "wave-posture.xml");
    out.start = m.constant(0);
    for (int j : rest.joints) out.start(j) = rest.position(j);
    out.goal = out.start;
    for (int j : out.wave.joints) out.goal(j) = out.wave.position(j);
    collision::CollisionModel<Humanoid26> check(
        m, collision::read_collision_exclusions(m, taskmatrix::installed_robot(m.name)));
    const int hand = *m.description.find_link("r_hand");
    check.update(((out.start + out.goal) / 2).eval());
    const Eigen::Vector3d mid = check.kinematics().link_pose[static_cast<std::size_t>(hand)].translation();
    out.world.objects.push_back(
        {"block", Eigen::Isometry3d(Eigen::Translation3d(mid)), Shape::box(0.09, 0.09, 0.09), {}});
    std::mt19937_64 rng(3);
    auto unit = [&] { return collision::detail::unit_interval(rng); };
    while (out.world.objects.size() < 4) {
      WorldState trial = out.world;
      const Eigen::Vector3d at = mid + Eigen::Vector3d(0.5 * unit() - 0.25, 0.5 * unit() - 0.25, 0.5 * unit() - 0.25);
      trial.objects.push_back({"clutter" + std::to_string(trial.objects.size()),
                               Eigen::Isometry3d(Eigen::Translation3d(at)),
                               Shape::box(0.06, 0.06, 0.06),
                               {}});
      check.set_world(trial);
      check.update(out.start);
      const bool start_free = !check.in_collision();
      check.update(out.goal);
      if (start_free && !check.in_collision()) out.world = trial;
    }
    return out;
  }();
  return p;
}

void BM_TaskMatrix_MotionPlanner(benchmark::State& state) {
  const auto& p = problem();
  planning::MotionPlanner<Humanoid26> planner(
      model(), collision::read_collision_exclusions(model(), taskmatrix::installed_robot(model().name)));
  planner.set_world(p.world);
  int solved = 0, run = 0;
  for (auto _ : state) {
    planning::PlannerOptions options;
    options.time_budget = budget;
    options.resolution = resolution;
    options.seed = static_cast<std::uint32_t>(++run);
    const auto result = planner.plan(p.start, p.wave, options);
    solved += result.success;
    benchmark::DoNotOptimize(result.waypoints.data());
  }
  state.counters["success_rate"] = static_cast<double>(solved) / run;
}
BENCHMARK(BM_TaskMatrix_MotionPlanner)->Iterations(plans)->Unit(benchmark::kMillisecond);

void BM_BareOmpl_SimpleSetup(benchmark::State& state) {
  namespace ob = ompl::base;
  namespace og = ompl::geometric;
  const auto& p = problem();
  const auto& m = model();
  collision::CollisionModel<Humanoid26> check(
      m, collision::read_collision_exclusions(m, taskmatrix::installed_robot(m.name)));
  check.set_world(p.world);
  const std::vector<int> joints = p.wave.joints;
  JointVector<Humanoid26> q = p.start;
  int solved = 0, run = 0;
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  for (auto _ : state) {
    ompl::RNG::setSeed(static_cast<std::uint32_t>(++run));
    const auto n = static_cast<unsigned int>(joints.size());
    auto space = std::make_shared<ob::RealVectorStateSpace>(n);
    ob::RealVectorBounds bounds(n);
    for (unsigned int k = 0; k < n; ++k) {
      bounds.setLow(k, m.lower(joints[k]));
      bounds.setHigh(k, m.upper(joints[k]));
    }
    space->setBounds(bounds);
    og::SimpleSetup setup(space);
    setup.setStateValidityChecker([&](const ob::State* s) {
      const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
      for (unsigned int k = 0; k < n; ++k) q(joints[k]) = v[k];
      check.update(q);
      return !check.in_collision();
    });
    setup.getSpaceInformation()->setStateValidityCheckingResolution(resolution / space->getMaximumExtent());
    ob::ScopedState<> from(space), to(space);
    for (unsigned int k = 0; k < n; ++k) {
      from[k] = p.start(joints[k]);
      to[k] = p.goal(joints[k]);
    }
    setup.setStartAndGoalStates(from, to);
    setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
    if (setup.solve(budget) == ob::PlannerStatus::EXACT_SOLUTION) {
      setup.simplifySolution();
      ++solved;
    }
    benchmark::DoNotOptimize(setup.getProblemDefinition().get());
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  state.counters["success_rate"] = static_cast<double>(solved) / run;
}
BENCHMARK(BM_BareOmpl_SimpleSetup)->Iterations(plans)->Unit(benchmark::kMillisecond);

}  // namespace

TASKMATRIX_BENCHMARK_MAIN()
