// Forward kinematics, Jacobians and IK: ours against Orocos KDL, same binary, same flags, KDL
// chains built from the same URDF-loaded description (the way kdl_parser builds them).
//
// IK follows the TRAC-IK protocol: random reachable poses of one arm (forward kinematics of random
// configurations), tolerance 1e-5, 5 ms budget, seed at mid-range. Counters: success rate; the
// benchmark time is the mean time per solve.
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/skill/inverse_kinematics.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <dualarm/dualarm.hpp>
#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>

#include <chrono>
#include <random>

using namespace taskmatrix;

namespace {

template <class R>
const RobotModel<R>& model() {
  return bench::model<R>();
}

KDL::Frame to_kdl(const Eigen::Isometry3d& t) {
  KDL::Frame f;
  for (int i = 0; i < 3; ++i) {
    f.p(i) = t.translation()(i);
    for (int j = 0; j < 3; ++j) f.M(i, j) = t.linear()(i, j);
  }
  return f;
}

// A KDL segment for description joint `j`, as kdl_parser makes it from the URDF joint.
template <class R>
KDL::Segment segment_of(const RobotModel<R>& m, const JointDescription& joint) {
  const KDL::Frame origin = to_kdl(joint.origin);
  const KDL::Vector axis(joint.axis.x(), joint.axis.y(), joint.axis.z());
  KDL::Joint kdl_joint(joint.name, KDL::Joint::None);
  if (joint.type == JointType::revolute)
    kdl_joint = KDL::Joint(joint.name, origin.p, origin.M * axis, KDL::Joint::RotAxis);
  if (joint.type == JointType::prismatic)
    kdl_joint = KDL::Joint(joint.name, origin.p, origin.M * axis, KDL::Joint::TransAxis);
  return KDL::Segment(m.description.links[static_cast<std::size_t>(joint.child_link)].name, kdl_joint, origin);
}

// The KDL chain from link `root` (default: the robot's root) to `tip`, and the joint-vector index
// of each of its joints.
template <class R>
KDL::Chain kdl_chain(const RobotModel<R>& m, int tip, std::vector<int>& indices, int root = 0) {
  std::vector<const JointDescription*> path;
  for (int l = tip; l != root && l > 0;) {
    const auto& joint =
        m.description.joints[static_cast<std::size_t>(m.description.links[static_cast<std::size_t>(l)].parent_joint)];
    path.push_back(&joint);
    l = joint.parent_link;
  }
  KDL::Chain chain;
  indices.clear();
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    chain.addSegment(segment_of(m, **it));
    if ((*it)->index >= 0) indices.push_back((*it)->index);
  }
  return chain;
}

template <class R>
KDL::Tree kdl_tree(const RobotModel<R>& m) {
  KDL::Tree tree(m.description.links.front().name);
  for (std::size_t l = 1; l < m.description.links.size(); ++l) {
    const auto& joint = m.description.joints[static_cast<std::size_t>(m.description.links[l].parent_joint)];
    tree.addSegment(segment_of(m, joint), m.description.links[static_cast<std::size_t>(joint.parent_link)].name);
  }
  return tree;
}

template <class R>
int arm_tip(const RobotModel<R>& m) {
  return *m.description.find_link(m.chains[m.chains.at("rightarm")].tip_link);
}

// The link the arm hangs from (the parent of its first joint): IK chains start there, so KDL
// solves for exactly the arm's joints, as ours does.
template <class R>
int arm_root(const RobotModel<R>& m) {
  const int first = m.chains[m.chains.at("rightarm")].joints.front();
  return m.description.joints[static_cast<std::size_t>(m.joint_of_index[static_cast<std::size_t>(first)])].parent_link;
}

// --- FK of one arm's end pose ---
template <class R>
void BM_Ours_FK_ArmEnd(benchmark::State& state) {
  const auto& m = model<R>();
  const int tip = arm_tip(m);
  JointVector<R> q = m.constant(0.3).cwiseMax(m.lower).cwiseMin(m.upper);
  for (auto _ : state) {
    auto pose = link_pose(m, tip, q, BasePose{});
    benchmark::DoNotOptimize(pose);
    q(3) += 1e-9;
  }
}
template <class R>
void BM_KDL_FK_ArmEnd(benchmark::State& state) {
  const auto& m = model<R>();
  std::vector<int> indices;
  const KDL::Chain chain = kdl_chain(m, arm_tip(m), indices);
  KDL::ChainFkSolverPos_recursive solver(chain);
  KDL::JntArray q(chain.getNrOfJoints());
  for (unsigned i = 0; i < q.rows(); ++i) q(i) = std::clamp(0.3, m.lower(indices[i]), m.upper(indices[i]));
  KDL::Frame pose;
  for (auto _ : state) {
    solver.JntToCart(q, pose);
    benchmark::DoNotOptimize(pose);
    q(1) += 1e-9;
  }
}

// --- FK of every link frame ---
template <class R>
void BM_Ours_FK_AllFrames(benchmark::State& state) {
  const auto& m = model<R>();
  KinematicsData<R> data(m);
  JointVector<R> q = m.constant(0.3).cwiseMax(m.lower).cwiseMin(m.upper);
  for (auto _ : state) {
    forward_kinematics(m, data, q, BasePose{});
    benchmark::DoNotOptimize(data.link_pose.data());
    q(3) += 1e-9;
  }
  state.counters["frames"] = static_cast<double>(data.link_pose.size());
}
template <class R>
void BM_KDL_FK_AllFrames(benchmark::State& state) {
  const auto& m = model<R>();
  const KDL::Tree tree = kdl_tree(m);
  KDL::TreeFkSolverPos_recursive solver(tree);
  KDL::JntArray q(tree.getNrOfJoints());
  for (unsigned i = 0; i < q.rows(); ++i) q(i) = 0.1;
  std::vector<std::string> names;
  for (std::size_t l = 1; l < m.description.links.size(); ++l) names.push_back(m.description.links[l].name);
  KDL::Frame pose;
  for (auto _ : state) {
    for (const auto& name : names) {
      solver.JntToCart(q, pose, name);
      benchmark::DoNotOptimize(pose);
    }
    q(1) += 1e-9;
  }
  state.counters["frames"] = static_cast<double>(names.size() + 1);
}

// --- Jacobian of the arm's end ---
template <class R>
void BM_Ours_Jacobian_ArmEnd(benchmark::State& state) {
  const auto& m = model<R>();
  KinematicsData<R> data(m);
  LinkJacobian<R> jacobian;
  const int tip = arm_tip(m);
  JointVector<R> q = m.constant(0.3).cwiseMax(m.lower).cwiseMin(m.upper);
  for (auto _ : state) {
    forward_kinematics(m, data, q, BasePose{});  // ours needs the poses: counted in
    link_jacobian(m, data, tip, Eigen::Vector3d::Zero(), jacobian);
    benchmark::DoNotOptimize(jacobian.data());
    q(3) += 1e-9;
  }
}
template <class R>
void BM_KDL_Jacobian_ArmEnd(benchmark::State& state) {
  const auto& m = model<R>();
  std::vector<int> indices;
  const KDL::Chain chain = kdl_chain(m, arm_tip(m), indices);
  KDL::ChainJntToJacSolver solver(chain);
  KDL::JntArray q(chain.getNrOfJoints());
  for (unsigned i = 0; i < q.rows(); ++i) q(i) = std::clamp(0.3, m.lower(indices[i]), m.upper(indices[i]));
  KDL::Jacobian jacobian(chain.getNrOfJoints());
  for (auto _ : state) {
    solver.JntToJac(q, jacobian);
    benchmark::DoNotOptimize(jacobian.data.data());
    q(1) += 1e-9;
  }
}

// --- IK, TRAC-IK protocol ---
template <class R>
struct IkProblems {
  std::vector<Eigen::Isometry3d> goals;        // world frame, for ours
  std::vector<Eigen::Isometry3d> local_goals;  // in the arm root's frame, for KDL's arm chain
  JointVector<R> seed;
  std::vector<int> indices;
  KDL::Chain chain;
  explicit IkProblems(const RobotModel<R>& m) {
    chain = kdl_chain(m, arm_tip(m), indices, arm_root(m));
    seed = m.constant(0);
    for (int i = 0; i < m.dof(); ++i)
      seed(i) = std::isfinite(m.lower(i) + m.upper(i)) ? 0.5 * (m.lower(i) + m.upper(i)) : 0.0;
    const Eigen::Isometry3d root = link_pose(m, arm_root(m), seed, BasePose{});
    std::mt19937 rng(2006);
    for (int k = 0; k < 200; ++k) {
      JointVector<R> q = seed;
      for (int joint : indices) q(joint) = std::uniform_real_distribution<double>(m.lower(joint), m.upper(joint))(rng);
      goals.push_back(link_pose(m, arm_tip(m), q, BasePose{}));
      local_goals.push_back(root.inverse() * goals.back());
    }
  }
};

constexpr double ik_tolerance = 1e-5;
constexpr double ik_budget = 0.005;

template <class R>
void BM_Ours_IK_Pose(benchmark::State& state) {
  const auto& m = model<R>();
  static const IkProblems<R> problems(m);
  InverseKinematics<R> ik(m, ChainSet::of(m.chains.at("rightarm")));
  IkOptions options;
  options.max_iterations = 100000;
  options.position_tolerance = ik_tolerance;
  options.angle_tolerance = ik_tolerance;
  options.time_budget = ik_budget;
  IkGoal goal;
  goal.kind = IkGoalKind::pose;
  goal.link = arm_tip(m);
  std::size_t k = 0, solved = 0, tried = 0;
  for (auto _ : state) {
    const auto& target = problems.goals[k++ % problems.goals.size()];
    goal.position = target.translation();
    goal.orientation = target.linear();
    const auto started = std::chrono::steady_clock::now();
    const auto result = ik.solve(goal, problems.seed, BasePose{}, options);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    solved += result.converged && took <= ik_budget;
    ++tried;
  }
  state.counters["success"] = static_cast<double>(solved) / static_cast<double>(tried);
}

template <class R, bool Lma>
void BM_KDL_IK_Pose(benchmark::State& state) {
  const auto& m = model<R>();
  static const IkProblems<R> problems(m);
  const KDL::Chain& chain = problems.chain;
  const unsigned n = chain.getNrOfJoints();
  KDL::JntArray lower(n), upper(n), seed(n), out(n);
  for (unsigned i = 0; i < n; ++i) {
    lower(i) = m.lower(problems.indices[i]);
    upper(i) = m.upper(problems.indices[i]);
    seed(i) = problems.seed(problems.indices[i]);
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainIkSolverVel_pinv velocity(chain);
  // Iterations capped near the 5 ms budget (KDL has no clock): failures then cost about the budget.
  KDL::ChainIkSolverPos_NR_JL nr(chain, lower, upper, fk, velocity, 2000, ik_tolerance);
  // LMA weighs orientation 100x less by default; weigh it like position so 1e-5 means 1e-5 rad too.
  KDL::ChainIkSolverPos_LMA lma(chain, Eigen::Matrix<double, 6, 1>::Ones(), ik_tolerance, 2000);
  std::size_t k = 0, solved = 0, tried = 0, outside_limits = 0;
  KDL::Frame reached;
  for (auto _ : state) {
    const KDL::Frame target = to_kdl(problems.local_goals[k++ % problems.local_goals.size()]);
    const auto started = std::chrono::steady_clock::now();
    // KDL has no time budget: give it its iterations and count it solved only within 5 ms.
    const int status = Lma ? lma.CartToJnt(seed, target, out) : nr.CartToJnt(seed, target, out);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    fk.JntToCart(out, reached);
    const KDL::Twist error = KDL::diff(reached, target);
    bool within_limits = true;
    for (unsigned i = 0; i < n; ++i)
      within_limits = within_limits && out(i) >= lower(i) - 1e-9 && out(i) <= upper(i) + 1e-9;
    const bool reached_goal =
        status >= 0 && took <= ik_budget && error.vel.Norm() <= ik_tolerance && error.rot.Norm() <= ik_tolerance;
    solved += reached_goal && within_limits;
    outside_limits += reached_goal && !within_limits;  // LMA ignores joint limits
    ++tried;
  }
  state.counters["success"] = static_cast<double>(solved) / static_cast<double>(tried);
  state.counters["outside_limits"] = static_cast<double>(outside_limits) / static_cast<double>(tried);
}

}  // namespace

using robots::DualArm;
using robots::Humanoid26;
BENCHMARK_TEMPLATE(BM_Ours_FK_ArmEnd, Humanoid26);
BENCHMARK_TEMPLATE(BM_KDL_FK_ArmEnd, Humanoid26);
BENCHMARK_TEMPLATE(BM_Ours_FK_ArmEnd, DualArm);
BENCHMARK_TEMPLATE(BM_KDL_FK_ArmEnd, DualArm);
BENCHMARK_TEMPLATE(BM_Ours_FK_AllFrames, Humanoid26);
BENCHMARK_TEMPLATE(BM_KDL_FK_AllFrames, Humanoid26);
BENCHMARK_TEMPLATE(BM_Ours_Jacobian_ArmEnd, Humanoid26);
BENCHMARK_TEMPLATE(BM_KDL_Jacobian_ArmEnd, Humanoid26);
BENCHMARK_TEMPLATE(BM_Ours_Jacobian_ArmEnd, DualArm);
BENCHMARK_TEMPLATE(BM_KDL_Jacobian_ArmEnd, DualArm);
BENCHMARK_TEMPLATE(BM_Ours_IK_Pose, DualArm)->Iterations(200)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_KDL_IK_Pose, DualArm, false)
    ->Iterations(200)
    ->Unit(benchmark::kMicrosecond)
    ->Name("BM_KDL_NR_JL_IK_Pose<DualArm>");
BENCHMARK_TEMPLATE(BM_KDL_IK_Pose, DualArm, true)
    ->Iterations(200)
    ->Unit(benchmark::kMicrosecond)
    ->Name("BM_KDL_LMA_IK_Pose<DualArm>");
BENCHMARK_TEMPLATE(BM_Ours_IK_Pose, Humanoid26)->Iterations(200)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_KDL_IK_Pose, Humanoid26, false)
    ->Iterations(200)
    ->Unit(benchmark::kMicrosecond)
    ->Name("BM_KDL_NR_JL_IK_Pose<Humanoid26>");
BENCHMARK_TEMPLATE(BM_KDL_IK_Pose, Humanoid26, true)
    ->Iterations(200)
    ->Unit(benchmark::kMicrosecond)
    ->Name("BM_KDL_LMA_IK_Pose<Humanoid26>");

TASKMATRIX_BENCHMARK_MAIN()
