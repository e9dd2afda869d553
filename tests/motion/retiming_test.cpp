// Retiming: after rescaling, random trajectories respect velocity, acceleration and effort limits
// (efforts from inverse dynamics on the robot's Simbody model), and no more slowing than needed.
#include "../test_robots.hpp"

#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/motion/retiming.hpp>
#include <taskmatrix/simbody/dynamic_model.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace taskmatrix;

namespace {
// The worst ratio of |value| to its limit over a dense grid offset from retiming's own samples.
template <class R>
struct Worst {
  double velocity = 0, acceleration = 0, effort = 0;
};

template <class R>
Worst<R> worst_ratios(const RobotModel<R>& m, const TrajectorySet<R>& motion, const JointVector<R>& context,
                      simbody::DynamicModel<R>& dynamics) {
  Worst<R> worst;
  JointVector<R> q = context, qd = m.constant(0), qdd = m.constant(0), tau = m.constant(0);
  const int samples = 3001;
  for (int k = 0; k <= samples; ++k) {
    const double t = motion.duration() * (k + 0.37) / (samples + 1);
    motion.evaluate(t, q, qd, qdd);
    dynamics.inverse_dynamics(q, qd, qdd, tau);
    for (const auto& trajectory : motion.trajectories())
      for (int j : trajectory.joints()) {
        worst.velocity = std::max(worst.velocity, std::abs(qd(j)) / m.max_velocity(j));
        worst.acceleration = std::max(worst.acceleration, std::abs(qdd(j)) / m.max_acceleration(j));
        worst.effort = std::max(worst.effort, std::abs(tau(j)) / m.max_effort(j));
      }
  }
  return worst;
}
}  // namespace

TEMPLATE_TEST_CASE("random trajectories respect all three limits after retiming", "[motion][retiming][simbody]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  simbody::DynamicModel<TestType> dynamics(m);
  std::mt19937 rng(99);
  const auto rest = test::posture<TestType>("rest.xml");
  JointVector<TestType> context = m.constant(0);
  rest.apply_to(context);
  int slowed = 0;
  for (int trial = 0; trial < 12; ++trial) {
    // Arm trajectories through random configurations, far too fast to be feasible.
    const ChainId arm = m.chains.at(trial % 2 ? "rightarm" : "leftarm");
    const auto& joints = m.chains[arm].joints;
    const int k = 4;
    std::vector<double> times{0};
    for (int i = 1; i < k; ++i) times.push_back(times.back() + 0.05 + 0.1 * (rng() % 10) / 10.0);
    typename JointTrajectory<TestType>::Matrix positions(static_cast<Eigen::Index>(joints.size()), k);
    // Way-points in the middle half of each range, so spline overshoot stays inside the limits.
    for (int c = 0; c < k; ++c) {
      const auto q = test::random_configuration(m, rng);
      for (std::size_t j = 0; j < joints.size(); ++j) {
        const int joint = joints[j];
        const double mid = 0.5 * (m.lower(joint) + m.upper(joint));
        positions(static_cast<Eigen::Index>(j), c) = mid + 0.5 * (q(joint) - mid);
      }
    }
    const Interpolation interpolation = trial % 3 ? Interpolation::cubic : Interpolation::quintic;
    const TrajectorySet<TestType> motion(
        "random", {JointTrajectory<TestType>(ChainSet::of(arm), joints, times, positions, interpolation)});

    const auto before = worst_ratios(m, motion, context, dynamics);
    const auto result = retime_to_limits(m, motion, context, dynamics.inverse_dynamics_function());
    const auto after = worst_ratios(m, result.motion, context, dynamics);
    INFO("trial " << trial << ": factor " << result.factor << " set by " << result.limiting << "; before v "
                  << before.velocity << " a " << before.acceleration << " tau " << before.effort << "; after v "
                  << after.velocity << " a " << after.acceleration << " tau " << after.effort);
    CHECK(result.factor >= 1.0);
    CHECK(after.velocity <= 1.0);
    CHECK(after.acceleration <= 1.0);
    CHECK(after.effort <= 1.0);
    // Not more conservative than it must be: the binding limit is close to tight.
    CHECK(std::max({after.velocity, after.acceleration, after.effort}) > 0.97);
    slowed += result.factor > 1.0;
  }
  CHECK(slowed == 12);
}

TEMPLATE_TEST_CASE("a motion already within its limits is not slowed down", "[motion][retiming]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  simbody::DynamicModel<TestType> dynamics(m);
  const auto wave =
      io::read_trajectory_set(m, io::robots_directory() + "/" + std::string(TestType::name) + "/motions/wave.xml");
  const auto slow = wave.with_duration(60.0);  // a wave a minute long is gentle
  const auto result = retime_to_limits(m, slow, m.constant(0), dynamics.inverse_dynamics_function());
  CHECK(result.factor == 1.0);
  CHECK(result.limiting.empty());
  CHECK(result.motion.duration() == Approx(60.0));
  // And the authored one-second wave is brought within limits, telling what limited it.
  const auto fast = retime_to_limits(m, wave.with_duration(0.2), m.constant(0), dynamics.inverse_dynamics_function());
  CHECK(fast.factor > 1.0);
  CHECK_FALSE(fast.limiting.empty());
}

TEST_CASE("inverse dynamics of a still arm is gravity, and matches a hand computation", "[simbody][retiming]") {
  using test::Humanoid26;
  const auto& m = test::model<Humanoid26>();
  simbody::DynamicModel<Humanoid26> dynamics(m);
  JointVector<Humanoid26> q = m.constant(0), zero = m.constant(0), tau = m.constant(0);
  // Arm straight out forward: the shoulder pitch carries the arm's weight times its lever.
  q(m.joint_index("r_shoulder_pitch")) = -M_PI / 2;
  q(m.joint_index("r_elbow")) = 0;
  dynamics.inverse_dynamics(q, zero, zero, tau);
  KinematicsData<Humanoid26> data(m);
  forward_kinematics(m, data, q, BasePose{});
  // Hand computation: sum over the links outboard of the shoulder of m_i g * horizontal lever.
  const int shoulder_link = m.description
                                .joints[static_cast<std::size_t>(
                                    m.joint_of_index[static_cast<std::size_t>(m.joint_index("r_shoulder_pitch"))])]
                                .child_link;
  const Eigen::Vector3d pivot = data.link_pose[static_cast<std::size_t>(shoulder_link)].translation();
  double expected = 0;
  for (std::size_t l = 0; l < m.description.links.size(); ++l) {
    // Outboard links: walk up to see whether the shoulder link is an ancestor.
    int k = static_cast<int>(l);
    bool outboard = false;
    while (k >= 0) {
      if (k == shoulder_link) {
        outboard = true;
        break;
      }
      const int j = m.description.links[static_cast<std::size_t>(k)].parent_joint;
      k = j < 0 ? -1 : m.description.joints[static_cast<std::size_t>(j)].parent_link;
    }
    if (!outboard) continue;
    const auto& link = m.description.links[l];
    const Eigen::Vector3d com = data.link_pose[l] * link.inertial.com;
    // Torque about +y of gravity (0, 0, -m g) at lever r: (r x F)_y = r_z F_x - r_x F_z = r_x m g.
    expected += (com - pivot).x() * link.inertial.mass * 9.81;
  }
  // The joint must supply the opposite of gravity's torque.
  CHECK(tau(m.joint_index("r_shoulder_pitch")) == Approx(-expected).epsilon(1e-9));
  CHECK(std::abs(expected) > 1.0);
}
