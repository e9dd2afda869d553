// Forward kinematics, Jacobians and IK: ours (the Eigen kinematics policy) against Orocos KDL and
// Simbody, same binary, same flags, KDL chains and trees built from the same URDF-loaded
// description (the way kdl_parser builds them), on Humanoid26, DualArm, the Unitree H1 and G1 (read at
// run time from the shared robots folder; each skipped, saying so, when it is absent).
//
// IK follows the TRAC-IK protocol: 10,000 random reachable poses of the right arm (forward
// kinematics of random configurations within the limits), tolerance 1e-5, 5 ms budget, seed at
// mid-range, a solve counting only within the budget and the limits. Counters: success rate; the
// benchmark time is the mean time per solve. A short run (--benchmark_min_time under 0.5 s: ctest's
// entry, benchmark_report.py --quick) solves the first 200 poses only.
//
// Every figure is checked first (ours against KDL and Simbody to 1e-9, every converged IK answer
// against forward kinematics): a wrong answer fails the run (bench::fail).
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/runtime_robot.hpp>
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

// The Simbody peer of the every-frame figure (the target links TaskMatrix::simbody).
#include <taskmatrix/simbody/dynamic_model.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <utility>

using namespace taskmatrix;

namespace {

// --- The robots ---
using bench::g1_urdf;
using bench::h1_urdf;
bool present(const std::string& file) { return std::ifstream(file).good(); }

struct UseHumanoid26 {
  using R = robots::Humanoid26;
  static const RobotModel<R>& model() { return bench::model<R>(); }
  static constexpr const char* name = "Humanoid26";
};
struct UseDualArm {
  using R = robots::DualArm;
  static const RobotModel<R>& model() { return bench::model<R>(); }
  static constexpr const char* name = "DualArm";
};
struct UseUnitreeH1 {
  using R = RuntimeRobot;
  static const RobotModel<R>& model() { return bench::unitree_h1(); }
  static constexpr const char* name = "UnitreeH1";
};
// The G1 as published (floating root, Dex3 hands, STL meshes resolved but not read here).
struct UseUnitreeG1 {
  using R = RuntimeRobot;
  static const RobotModel<R>& model() { return bench::unitree_g1(); }
  static constexpr const char* name = "UnitreeG1";
};

KDL::Frame to_kdl(const Eigen::Isometry3d& t) {
  KDL::Frame f;
  for (int i = 0; i < 3; ++i) {
    f.p(i) = t.translation()(i);
    for (int j = 0; j < 3; ++j) f.M(i, j) = t.linear()(i, j);
  }
  return f;
}

double distance(const Eigen::Isometry3d& a, const KDL::Frame& b) {
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    worst = std::max(worst, std::abs(a.translation()(i) - b.p(i)));
    for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(a.linear()(i, j) - b.M(i, j)));
  }
  return worst;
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
    if ((*it)->type != JointType::fixed) indices.push_back((*it)->index);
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

// The configuration every FK and Jacobian benchmark starts from (both sides): 0.3 rad, within limits.
template <class R>
JointVector<R> start_configuration(const RobotModel<R>& m) {
  return m.constant(0.3).cwiseMax(m.lower).cwiseMin(m.upper);
}

// The root link's world pose at the zero base (ours includes it; KDL's chains start at the root).
template <class R>
Eigen::Isometry3d root_pose(const RobotModel<R>& m) {
  return BasePose{}.transform(m.base.height);
}

// --- FK of one arm's end pose ---
template <class Robot>
void BM_Ours_FK_ArmEnd(benchmark::State& state) {
  using R = typename Robot::R;
  const auto& m = Robot::model();
  using Kinematics = EigenKinematics<R>;
  typename Kinematics::Data data(m);
  const int tip = arm_tip(m);
  std::vector<int> indices;
  const KDL::Chain chain = kdl_chain(m, tip, indices);
  JointVector<R> q = start_configuration(m);
  {  // the same pose as KDL's
    KDL::ChainFkSolverPos_recursive solver(chain);
    KDL::JntArray kq(chain.getNrOfJoints());
    for (unsigned i = 0; i < kq.rows(); ++i) kq(i) = q(indices[i]);
    KDL::Frame pose;
    solver.JntToCart(kq, pose);
    if (distance(root_pose(m).inverse() * Kinematics::pose(m, data, tip, q, BasePose{}), pose) > 1e-9)
      return bench::fail(state, std::string("FK of the arm's end differs from KDL's on ") + Robot::name);
  }
  const int moved = indices.at(1);
  for (auto _ : state) {
    auto pose = Kinematics::pose(m, data, tip, q, BasePose{});
    benchmark::DoNotOptimize(pose);
    q(moved) += 1e-9;
  }
}
template <class Robot>
void BM_KDL_FK_ArmEnd(benchmark::State& state) {
  const auto& m = Robot::model();
  std::vector<int> indices;
  const KDL::Chain chain = kdl_chain(m, arm_tip(m), indices);
  KDL::ChainFkSolverPos_recursive solver(chain);
  KDL::JntArray q(chain.getNrOfJoints());
  const auto start = start_configuration(m);
  for (unsigned i = 0; i < q.rows(); ++i) q(i) = start(indices[i]);
  KDL::Frame pose;
  for (auto _ : state) {
    solver.JntToCart(q, pose);
    benchmark::DoNotOptimize(pose);
    q(1) += 1e-9;
  }
}

// --- FK of every link frame ---
template <class Robot>
void BM_Ours_FK_AllFrames(benchmark::State& state) {
  using R = typename Robot::R;
  const auto& m = Robot::model();
  using Kinematics = EigenKinematics<R>;
  typename Kinematics::Data data(m);
  JointVector<R> q = start_configuration(m);
  const int moved = arm_tip(m) >= 0 ? m.chains[m.chains.at("rightarm")].joints.front() : 0;
  for (auto _ : state) {
    Kinematics::forward(m, data, q, BasePose{});
    benchmark::DoNotOptimize(data.link_pose.data());
    benchmark::ClobberMemory();
    q(moved) += 1e-9;
  }
  state.counters["frames"] = static_cast<double>(data.link_pose.size());
}

// KDL's tree solver gives one frame per call: it is asked for every link, at the same joint values as ours.
template <class Robot>
void BM_KDL_FK_AllFrames(benchmark::State& state) {
  using R = typename Robot::R;
  const auto& m = Robot::model();
  const KDL::Tree tree = kdl_tree(m);
  KDL::TreeFkSolverPos_recursive solver(tree);
  KDL::JntArray q(tree.getNrOfJoints());
  const auto start = start_configuration(m);
  // Which entry of KDL's joint array each joint reads: found by moving one entry at a time (the
  // q_nr the tree reports need not be the one its solver reads).
  const int moved_joint = m.chains[m.chains.at("rightarm")].joints.front();
  int moved = 0;
  {
    auto relative = [&](const KDL::JntArray& at, const JointDescription& joint) {
      KDL::Frame parent, child;
      if (joint.parent_link > 0)
        solver.JntToCart(at, parent, m.description.links[static_cast<std::size_t>(joint.parent_link)].name);
      solver.JntToCart(at, child, m.description.links[static_cast<std::size_t>(joint.child_link)].name);
      return parent.Inverse() * child;
    };
    KDL::JntArray zero(tree.getNrOfJoints());
    for (const auto& joint : m.description.joints) {
      if (joint.type == JointType::fixed) continue;
      const KDL::Frame rest = relative(zero, joint);
      for (unsigned k = 0; k < q.rows(); ++k) {
        KDL::JntArray one(tree.getNrOfJoints());
        one(k) = 0.5;
        if (KDL::Equal(relative(one, joint), rest, 1e-12)) continue;
        q(k) = start(joint.index);
        if (joint.index == moved_joint) moved = static_cast<int>(k);
        break;
      }
    }
  }
  std::vector<std::string> names;
  for (std::size_t l = 1; l < m.description.links.size(); ++l) names.push_back(m.description.links[l].name);
  {  // the same frames as ours
    KinematicsData<R> data(m);
    forward_kinematics(m, data, start, BasePose{});
    KDL::Frame pose;
    for (std::size_t l = 1; l < m.description.links.size(); ++l) {
      solver.JntToCart(q, pose, names[l - 1]);
      if (distance(root_pose(m).inverse() * data.link_pose[l], pose) > 1e-9)
        return bench::fail(state, "every-frame FK differs from KDL's at " + names[l - 1] + " by " +
                                      std::to_string(distance(root_pose(m).inverse() * data.link_pose[l], pose)));
    }
  }
  KDL::Frame pose;
  for (auto _ : state) {
    for (const auto& name : names) {
      solver.JntToCart(q, pose, name);
      benchmark::DoNotOptimize(pose);
    }
    q(static_cast<unsigned>(moved)) += 1e-9;
  }
  state.counters["frames"] = static_cast<double>(names.size() + 1);
}

// Simbody: set the joint positions, realize the Position stage, read every link's transform.
template <class Robot>
void BM_Simbody_FK_AllFrames(benchmark::State& state) {
  using R = typename Robot::R;
  const auto& m = Robot::model();
  simbody::DynamicModel<R> dynamic(m);
  JointVector<R> q = start_configuration(m);
  const int moved = m.chains[m.chains.at("rightarm")].joints.front();
  const int links = static_cast<int>(m.description.links.size());
  {  // the same frames as ours
    KinematicsData<R> data(m);
    forward_kinematics(m, data, q, BasePose{});
    dynamic.set_positions(q, BasePose{});
    for (int l = 0; l < links; ++l)
      if ((dynamic.link_pose(l).matrix() - data.link_pose[static_cast<std::size_t>(l)].matrix()).cwiseAbs().maxCoeff() >
          1e-9)
        return bench::fail(
            state, "every-frame FK differs from Simbody's at " + m.description.links[static_cast<std::size_t>(l)].name);
  }
  for (auto _ : state) {
    dynamic.set_positions(q, BasePose{});
    for (int l = 0; l < links; ++l) {
      auto pose = dynamic.link_pose(l);
      benchmark::DoNotOptimize(pose);
    }
    q(moved) += 1e-9;
  }
  state.counters["frames"] = static_cast<double>(links);
}

// --- Jacobian of the arm's end, forward kinematics included ---
template <class Robot>
void BM_Ours_Jacobian_ArmEnd(benchmark::State& state) {
  using R = typename Robot::R;
  const auto& m = Robot::model();
  using Kinematics = EigenKinematics<R>;
  typename Kinematics::Data data(m);
  LinkJacobian<R> jacobian(6, m.dof());
  const int tip = arm_tip(m);
  std::vector<int> indices;
  const KDL::Chain chain = kdl_chain(m, tip, indices);
  JointVector<R> q = start_configuration(m);
  const typename Kinematics::Point point = Kinematics::Point::Zero();
  {  // the same Jacobian as KDL's (the arm's columns; the others zero)
    KDL::ChainJntToJacSolver solver(chain);
    KDL::JntArray kq(chain.getNrOfJoints());
    for (unsigned i = 0; i < kq.rows(); ++i) kq(i) = q(indices[i]);
    KDL::Jacobian kj(chain.getNrOfJoints());
    solver.JntToJac(kq, kj);
    Kinematics::pose_and_jacobian(m, data, tip, point, q, BasePose{}, jacobian);
    LinkJacobian<R> expected = LinkJacobian<R>::Zero(6, m.dof());
    for (unsigned i = 0; i < kq.rows(); ++i) expected.col(indices[i]) = kj.data.col(i);
    if ((expected - jacobian).cwiseAbs().maxCoeff() > 1e-9)
      return bench::fail(state, std::string("the arm's Jacobian differs from KDL's on ") + Robot::name);
  }
  const int moved = indices.at(1);
  for (auto _ : state) {
    auto pose = Kinematics::pose_and_jacobian(m, data, tip, point, q, BasePose{}, jacobian);
    benchmark::DoNotOptimize(pose);
    benchmark::DoNotOptimize(jacobian.data());
    q(moved) += 1e-9;
  }
}
template <class Robot>
void BM_KDL_Jacobian_ArmEnd(benchmark::State& state) {
  const auto& m = Robot::model();
  std::vector<int> indices;
  const KDL::Chain chain = kdl_chain(m, arm_tip(m), indices);
  KDL::ChainJntToJacSolver solver(chain);
  KDL::JntArray q(chain.getNrOfJoints());
  const auto start = start_configuration(m);
  for (unsigned i = 0; i < q.rows(); ++i) q(i) = start(indices[i]);
  KDL::Jacobian jacobian(chain.getNrOfJoints());
  for (auto _ : state) {
    solver.JntToJac(q, jacobian);  // computes the chain's frames itself: FK included
    benchmark::DoNotOptimize(jacobian.data.data());
    q(1) += 1e-9;
  }
}

// --- IK, TRAC-IK protocol ---
constexpr double ik_tolerance = 1e-5;
constexpr double ik_budget = 0.005;
constexpr int ik_full_poses = 10000;
constexpr int ik_short_poses = 200;
int ik_poses = ik_full_poses;  // set by main from the flags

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
    for (int k = 0; k < ik_full_poses; ++k) {
      JointVector<R> q = seed;
      for (int joint : indices) q(joint) = std::uniform_real_distribution<double>(m.lower(joint), m.upper(joint))(rng);
      goals.push_back(link_pose(m, arm_tip(m), q, BasePose{}));
      local_goals.push_back(root.inverse() * goals.back());
    }
  }
};

template <class Robot>
const IkProblems<typename Robot::R>& ik_problems() {
  static const IkProblems<typename Robot::R> problems(Robot::model());
  return problems;
}

template <class Robot>
void BM_Ours_IK_Pose(benchmark::State& state) {
  using R = typename Robot::R;
  const auto& m = Robot::model();
  const auto& problems = ik_problems<Robot>();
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
  double worst_claimed = 0;
  for (auto _ : state) {
    const auto& target = problems.goals[k++ % problems.goals.size()];
    goal.position = target.translation();
    goal.orientation = target.linear();
    const auto started = std::chrono::steady_clock::now();
    const auto result = ik.solve(goal, problems.seed, BasePose{}, options);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    state.PauseTiming();
    // A converged answer must be one: the pose at it, by forward kinematics, and within the limits.
    if (result.converged) {
      const Eigen::Isometry3d reached = link_pose(m, goal.link, result.position, BasePose{});
      const double position_error = (reached.translation() - target.translation()).norm();
      const double angle_error = Eigen::AngleAxisd(target.linear() * reached.linear().transpose()).angle();
      worst_claimed = std::max({worst_claimed, position_error, angle_error});
      for (int joint : problems.indices)
        if (result.position(joint) < m.lower(joint) - 1e-12 || result.position(joint) > m.upper(joint) + 1e-12)
          worst_claimed = 1;
    }
    state.ResumeTiming();
    solved += result.converged && took <= ik_budget;
    ++tried;
  }
  if (worst_claimed > ik_tolerance * 1.0001)
    return bench::fail(state, std::string("an IK answer claimed converged is off the goal or the limits on ") +
                                  Robot::name + " by " + std::to_string(worst_claimed));
  state.counters["success"] = static_cast<double>(solved) / static_cast<double>(tried);
}

template <class Robot, bool Lma>
void BM_KDL_IK_Pose(benchmark::State& state) {
  const auto& m = Robot::model();
  const auto& problems = ik_problems<Robot>();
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
  // KDL has no clock: 2,000 iterations, and a solve counts only within the 5 ms budget.
  KDL::ChainIkSolverPos_NR_JL nr(chain, lower, upper, fk, velocity, 2000, ik_tolerance);
  // LMA weighs orientation 100x less by default; weigh it like position so 1e-5 means 1e-5 rad too.
  KDL::ChainIkSolverPos_LMA lma(chain, Eigen::Matrix<double, 6, 1>::Ones(), ik_tolerance, 2000);
  std::size_t k = 0, solved = 0, tried = 0, outside_limits = 0;
  KDL::Frame reached;
  for (auto _ : state) {
    const KDL::Frame target = to_kdl(problems.local_goals[k++ % problems.local_goals.size()]);
    const auto started = std::chrono::steady_clock::now();
    const int status = Lma ? lma.CartToJnt(seed, target, out) : nr.CartToJnt(seed, target, out);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    state.PauseTiming();
    fk.JntToCart(out, reached);
    const KDL::Twist error = KDL::diff(reached, target);
    bool within_limits = true;
    for (unsigned i = 0; i < n; ++i)
      within_limits = within_limits && out(i) >= lower(i) - 1e-9 && out(i) <= upper(i) + 1e-9;
    const bool reached_goal =
        status >= 0 && took <= ik_budget && error.vel.Norm() <= ik_tolerance && error.rot.Norm() <= ik_tolerance;
    state.ResumeTiming();
    solved += reached_goal && within_limits;
    outside_limits += reached_goal && !within_limits;  // LMA ignores joint limits
    ++tried;
  }
  state.counters["success"] = static_cast<double>(solved) / static_cast<double>(tried);
  state.counters["outside_limits"] = static_cast<double>(outside_limits) / static_cast<double>(tried);
}

template <class Robot>
void register_robot(bool arm_fk, bool all_frames) {
  const std::string r = std::string("<") + Robot::name + ">";
  if (arm_fk) {
    benchmark::RegisterBenchmark(("BM_Ours_FK_ArmEnd" + r).c_str(), BM_Ours_FK_ArmEnd<Robot>);
    benchmark::RegisterBenchmark(("BM_KDL_FK_ArmEnd" + r).c_str(), BM_KDL_FK_ArmEnd<Robot>);
  }
  if (all_frames) {
    benchmark::RegisterBenchmark(("BM_Ours_FK_AllFrames" + r).c_str(), BM_Ours_FK_AllFrames<Robot>);
    benchmark::RegisterBenchmark(("BM_Simbody_FK_AllFrames" + r).c_str(), BM_Simbody_FK_AllFrames<Robot>);
    benchmark::RegisterBenchmark(("BM_KDL_FK_AllFrames" + r).c_str(), BM_KDL_FK_AllFrames<Robot>);
  }
  if (!arm_fk) {
    benchmark::RegisterBenchmark(("BM_Ours_Jacobian_ArmEnd" + r).c_str(), BM_Ours_Jacobian_ArmEnd<Robot>);
    benchmark::RegisterBenchmark(("BM_KDL_Jacobian_ArmEnd" + r).c_str(), BM_KDL_Jacobian_ArmEnd<Robot>);
  }
}

template <class Robot>
void register_ik() {
  const std::string r = std::string("<") + Robot::name + ">";
  benchmark::RegisterBenchmark(("BM_Ours_IK_Pose" + r).c_str(), BM_Ours_IK_Pose<Robot>)
      ->Iterations(ik_poses)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("BM_KDL_NR_JL_IK_Pose" + r).c_str(), BM_KDL_IK_Pose<Robot, false>)
      ->Iterations(ik_poses)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("BM_KDL_LMA_IK_Pose" + r).c_str(), BM_KDL_IK_Pose<Robot, true>)
      ->Iterations(ik_poses)
      ->Unit(benchmark::kMicrosecond);
}

}  // namespace

int main(int argc, char** argv) {
  // A short run (ctest's --benchmark_min_time=0.01, the report's --quick) solves 200 IK poses, not 10,000.
  for (int i = 1; i < argc; ++i) {
    const char* flag = "--benchmark_min_time=";
    if (std::strncmp(argv[i], flag, std::strlen(flag)) == 0 && std::atof(argv[i] + std::strlen(flag)) < 0.5)
      ik_poses = ik_short_poses;
  }
  const bool h1 = present(h1_urdf());
  const bool g1 = present(g1_urdf());
  for (const auto& [there, file] : {std::pair{h1, h1_urdf()}, std::pair{g1, g1_urdf()}}) {
    if (!there)
      std::fprintf(stderr, "bench_kinematics: skipped, %s not found (set TASKMATRIX_SHARED_ROBOTS_DIR)\n",
                   file.c_str());
  }
  // FK of the arm's end, every frame, then Jacobians, then IK, robot by robot.
  register_robot<UseHumanoid26>(true, false);
  register_robot<UseDualArm>(true, false);
  if (h1) register_robot<UseUnitreeH1>(true, false);
  if (g1) register_robot<UseUnitreeG1>(true, false);
  register_robot<UseHumanoid26>(false, true);
  register_robot<UseDualArm>(false, true);
  if (h1) register_robot<UseUnitreeH1>(false, true);
  if (g1) register_robot<UseUnitreeG1>(false, true);
  register_ik<UseDualArm>();
  register_ik<UseHumanoid26>();
  if (h1) register_ik<UseUnitreeH1>();
  if (g1) register_ik<UseUnitreeG1>();
  return bench::run_main(argc, argv);
}
