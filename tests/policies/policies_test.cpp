// The robot policies plug in: a counting kinematics policy sees the calls of a task run (so the
// library reaches kinematics only through the robot's policy), swapping it for another changes
// nothing else, the Simbody policy runs the same task, and a robot that declares no collision and
// no dynamic model gets the matrix with the tasks needing them not applicable, the rest running.
#include "../test_robots.hpp"

#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/io/builtin_procedures.hpp>
#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/matrix/task_matrix.hpp>
#include <taskmatrix/planning/standard_skills.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/simbody/dynamic_model.hpp>
#include <taskmatrix/simbody/kinematics.hpp>
#include <taskmatrix/task/reach.hpp>
#include <taskmatrix/task/run_task.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <string>
#include <vector>

using namespace taskmatrix;

namespace {

/// Calls of the counting policy, by kind.
struct Calls {
  std::atomic<long> forward{0}, frame{0}, pose{0}, jacobian{0}, pose_and_jacobian{0};
  void reset() { forward = frame = pose = jacobian = pose_and_jacobian = 0; }
};
Calls calls;

/// A kinematics policy that counts its calls and hands them to the Eigen one.
template <class R>
struct CountingKinematics {
  using Inner = EigenKinematics<R>;
  using Data = typename Inner::Data;
  using Transform = typename Inner::Transform;
  using Point = typename Inner::Point;
  static void forward(const RobotModel<R>& m, Data& d, const JointVector<R>& q, const BasePose& b) {
    ++calls.forward;
    Inner::forward(m, d, q, b);
  }
  static const Transform& frame(const Data& d, int link) {
    ++calls.frame;
    return Inner::frame(d, link);
  }
  static Transform pose(const RobotModel<R>& m, Data& d, int link, const JointVector<R>& q, const BasePose& b) {
    ++calls.pose;
    return Inner::pose(m, d, link, q, b);
  }
  static void jacobian(const RobotModel<R>& m, const Data& d, int link, const Point& p, LinkJacobian<R>& out) {
    ++calls.jacobian;
    Inner::jacobian(m, d, link, p, out);
  }
  static Transform pose_and_jacobian(const RobotModel<R>& m, Data& d, int link, const Point& p, const JointVector<R>& q,
                                     const BasePose& b, LinkJacobian<R>& out) {
    ++calls.pose_and_jacobian;
    return Inner::pose_and_jacobian(m, d, link, p, q, b, out);
  }
};

/// The paper's humanoid with policy `K` for kinematics, `C` for collision and `D` for dynamics
/// (its files, joint order and name are Humanoid26's).
template <template <class> class K, class Collision = void, class Dynamics = void>
struct Humanoid {
  using scalar = double;
  static constexpr int dof = robots::Humanoid26::dof;
  static constexpr std::string_view name = robots::Humanoid26::name;
  static RobotResources resources() { return robots::Humanoid26::resources(); }
  static constexpr auto joint_names = robots::Humanoid26::joint_names;
  using kinematics_policy = K<Humanoid>;
  using collision_policy =
      std::conditional_t<std::is_void_v<Collision>, collision::CollisionModel<Humanoid>, Collision>;
  using dynamics_policy = std::conditional_t<std::is_void_v<Dynamics>, simbody::DynamicModel<Humanoid>, Dynamics>;
};
using Counted = Humanoid<CountingKinematics>;
using Plain = Humanoid<EigenKinematics>;
using BySimbody = Humanoid<simbody::SimbodyKinematics>;
using Bare = Humanoid<EigenKinematics, no_collision, no_dynamics>;

template <class R>
RobotState<R> resting(const RobotModel<R>& m) {
  RobotState<R> s(m);
  s.position = m.constant(0);
  io::read_posture(m, io::robots_directory() + "/humanoid26/postures/rest.xml").apply_to(s.position);
  return s;
}

// A point the right hand reaches at rest: 20 cm ahead of its tip, the same for every variant.
template <class R>
Eigen::Vector3d ahead_of_the_hand(const RobotModel<R>& m) {
  const int tip = *m.description.find_link(m.chains[m.chains.at("rightarm")].tip_link);
  return pose_of_link(m, tip, resting(m).position, BasePose{}).translation() + Eigen::Vector3d(0.12, 0.05, 0.1);
}

struct ReachOutcome {
  RunReport report;
  JointVector<robots::Humanoid26> position;
  BasePose base;
};

template <class R>
ReachOutcome reach_ahead() {
  const auto& m = test::model<R>();
  ReachTask<R> reach(std::make_shared<planning::PlanningSkill<R>>(m, taskmatrix::installed_robot(m.name)));
  KinematicSimulator<R> sim(m, 0.005, resting(m));
  WorldState world;
  Parameters target;
  target.set("target", ahead_of_the_hand(m));
  ReachOutcome out;
  out.report = run_task(reach, sim, world, target, 30.0);
  out.position = sim.state().position;
  out.base = sim.state().base;
  return out;
}

}  // namespace

TEST_CASE("a task run reaches kinematics only through the robot's policy, and swapping it changes nothing else",
          "[policies][kinematics]") {
  calls.reset();
  const ReachOutcome counted = reach_ahead<Counted>();
  INFO(counted.report.reason);
  REQUIRE(counted.report.completed());
  // The reach solved IK (Jacobians), planned (collision placed from forward kinematics) and
  // measured where the hand is (one link's pose): each went through the policy.
  CHECK(calls.forward > 0);
  CHECK(calls.frame > 0);
  CHECK(calls.pose > 0);
  CHECK(calls.jacobian + calls.pose_and_jacobian > 0);
  std::printf("counting policy, one reach: forward %ld, frame %ld, pose %ld, jacobian %ld, pose_and_jacobian %ld\n",
              calls.forward.load(), calls.frame.load(), calls.pose.load(), calls.jacobian.load(),
              calls.pose_and_jacobian.load());

  // The same robot with the Eigen policy itself: the same run, to the last bit.
  const long before = calls.forward;
  const ReachOutcome plain = reach_ahead<Plain>();
  REQUIRE(plain.report.completed());
  CHECK(calls.forward == before);  // nothing of the plain robot went through the counting policy
  CHECK(plain.position == counted.position);
  CHECK(plain.base.x == counted.base.x);
  CHECK(plain.base.y == counted.base.y);
  CHECK(plain.base.yaw == counted.base.yaw);
  CHECK(plain.report.ended == counted.report.ended);
}

TEST_CASE("the Simbody kinematics policy runs the same reach to the same point", "[policies][kinematics][simbody]") {
  const auto& m = test::model<BySimbody>();
  const ReachOutcome by_simbody = reach_ahead<BySimbody>();
  INFO(by_simbody.report.reason);
  REQUIRE(by_simbody.report.completed());
  const int tip = *m.description.find_link(m.chains[m.chains.at("rightarm")].tip_link);
  // Measured with the other policy: the hand is where it was sent.
  const auto& plain = test::model<Plain>();
  JointVector<Plain> q = by_simbody.position;
  const Eigen::Vector3d hand = pose_of_link(plain, tip, q, by_simbody.base).translation();
  CHECK((hand - ahead_of_the_hand(m)).norm() <= 0.01);
}

TEST_CASE("a robot with no collision and no dynamic model: the tasks needing them are not applicable, the rest run",
          "[policies][no_collision]") {
  static_assert(!has_collision_model<Bare> && !has_dynamic_model<Bare>);
  static_assert(has_collision_model<Plain> && has_dynamic_model<Plain>);
  const auto& m = test::model<Bare>();
  io::MatrixContext<Bare> context(m, taskmatrix::installed_robot(m.name));
  context.missing_parts = io::MissingParts::keep;
  io::add_builtin_procedures(context);
  planning::use_standard_skills(context);
  REQUIRE_FALSE(context.planner);
  REQUIRE_FALSE(context.grasping);
  TaskMatrix<Bare> matrix(m);
  io::load_matrix(matrix, io::robots_directory() + "/demos.matrix.xml", context);
  const auto s = matrix.snapshot();
  std::vector<std::string> not_applicable;
  for (const auto* e : s->inapplicable()) not_applicable.push_back(e->task->name());
  CHECK(not_applicable == std::vector<std::string>{"reach", "grasp", "arm-to-rest", "get-ready-to-wave",
                                                   "pick-and-place", "facing-and-waving", "greeting"});
  CHECK_THAT(s->task("reach")->why_not, Catch::Contains("declares no collision model"));
  CHECK_THAT(s->task("grasp")->why_not, Catch::Contains("declares no collision model"));

  // The wave, from the matrix, through the manager, from the wave-ready posture.
  RobotState<Bare> start = resting(m);
  io::read_posture(m, io::robots_directory() + "/humanoid26/postures/wave-posture.xml").apply_to(start.position);
  KinematicSimulator<Bare> sim(m, 0.005, start);
  WorldState world;
  ExecutionManager<Bare> manager(m, sim, world, ManagerOptions{64, 4096});
  Parameters p;
  p.set("duration", 2.0);
  p.set("period", 1.0);
  const Admission admission = manager.request(s->choose("wave", sim.state(), world).task, p);
  INFO(admission.reason);
  REQUIRE(admission);
  auto command = sim.hold();
  while (sim.time() < 10 && !ended(manager.status(admission.id))) {
    manager.service();
    manager.tick(sim.time(), command);
    sim.step(command);
  }
  manager.service();
  CHECK(manager.status(admission.id) == TaskStatus::completed);
  // And a refused request says why, rather than running.
  const Admission refused = manager.request(s->task("reach")->task, Parameters{});
  CHECK_FALSE(refused);
  CHECK_THAT(refused.reason, Catch::Contains("not applicable"));
}
