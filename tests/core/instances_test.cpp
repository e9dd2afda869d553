// The opt-in compiled instances (include/taskmatrix/instances/): this translation unit declares
// the core and io instances for Humanoid26 and RuntimeRobot (extern template), which the library
// taskmatrix_demo_instances defines (examples/common/taskmatrix_demo/instances_*.cpp, another
// translation unit, built with every layer's macros); it links, and forward kinematics, IK, the kinematic
// simulator and a canned task give the same results as the header-only path, taken here with
// traits types of the same robots that nobody declares (so they are instantiated in this TU).
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/runtime_robot.hpp>

#include <humanoid26/humanoid26.hpp>

#include <taskmatrix/instances/core.hpp>
#include <taskmatrix/instances/io.hpp>

TASKMATRIX_DECLARE_CORE_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DECLARE_IO_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DECLARE_CORE_INSTANCES(taskmatrix::RuntimeRobot)
TASKMATRIX_DECLARE_IO_INSTANCES(taskmatrix::RuntimeRobot)

#include <catch2/catch.hpp>

#include <memory>
#include <string>
#include <vector>

using namespace taskmatrix;

namespace {

/// Humanoid26 under another name: header-only, instantiated in this translation unit.
struct HeaderOnlyHumanoid26 {
  using scalar = double;
  static constexpr int dof = robots::Humanoid26::dof;
  static constexpr std::string_view name = robots::Humanoid26::name;
  static RobotResources resources() { return robots::Humanoid26::resources(); }
  static constexpr auto joint_names = robots::Humanoid26::joint_names;
  using kinematics_policy = EigenKinematics<HeaderOnlyHumanoid26>;
  using collision_policy = collision::CollisionModel<HeaderOnlyHumanoid26>;
  using dynamics_policy = simbody::DynamicModel<HeaderOnlyHumanoid26>;
};

/// RuntimeRobot under another name: header-only, instantiated in this translation unit.
struct HeaderOnlyRuntime {
  using scalar = double;
  static constexpr int dof = dynamic_dof;
  static constexpr std::string_view name = RuntimeRobot::name;
  using kinematics_policy = EigenKinematics<HeaderOnlyRuntime>;
  using collision_policy = collision::CollisionModel<HeaderOnlyRuntime>;
  using dynamics_policy = simbody::DynamicModel<HeaderOnlyRuntime>;
};

/// What the test compares between the two paths.
struct Outcome {
  std::vector<double> tip;      ///< FK: the right arm tip's position at the wave posture
  std::vector<double> ik;       ///< IK: the joints solved for a goal beside the tip
  double ik_error = -1;         ///< IK: the remaining position error
  std::vector<double> stepped;  ///< the simulator: the joints after 200 steps toward the wave posture
  double canned_end = -1;       ///< a canned task's end time in the simulator
  bool canned_completed = false;
};

template <class V>
std::vector<double> values(const V& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

/// Loads the humanoid's files as robot `R` and runs FK, IK, the simulator and a canned task.
template <class R>
Outcome exercise() {
  const std::string folder = io::robots_directory() + "/humanoid26";
  const RobotModel<R> model = io::load_robot_model<R>(folder + "/humanoid26.chains.xml");
  const Posture<R> wave = io::read_posture(model, folder + "/postures/wave-posture.xml");
  auto motion = std::make_shared<const TrajectorySet<R>>(io::read_trajectory_set(model, folder + "/motions/wave.xml"));
  JointVector<R> q = model.constant(0);
  wave.apply_to(q);
  Outcome out;
  KinematicsData<R> data(model);
  R::kinematics_policy::forward(model, data, q, BasePose{});
  const ChainId arm = model.chains.at("rightarm");
  const int tip = *model.description.find_link(model.chains[arm].tip_link);
  out.tip = values(data.link_pose[static_cast<std::size_t>(tip)].translation());
  InverseKinematics<R> ik(model, ChainSet::of(arm));
  IkGoal goal;
  goal.link = tip;
  goal.position = data.link_pose[static_cast<std::size_t>(tip)].translation() + Eigen::Vector3d(0.02, -0.03, 0.01);
  const IkResult<R> solved = ik.solve(goal, model.constant(0));
  out.ik = values(solved.position);
  out.ik_error = solved.position_error;
  KinematicSimulator<R> sim(model, 0.005, RobotState<R>(model));
  auto command = sim.hold();
  command.position = q;
  for (int i = 0; i < 200; ++i) sim.step(command);
  out.stepped = values(sim.state().position);
  KinematicSimulator<R> canned_sim(model, 0.005, RobotState<R>(model));
  WorldState scene;
  const CannedTask<R> task("wave", motion, false, "singlearm");
  Parameters given;
  given.set("duration", 2.0);
  const RunReport report = run_task(task, canned_sim, scene, given, 30.0);
  out.canned_end = report.ended;
  out.canned_completed = report.completed();
  return out;
}

void same(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i] == Approx(b[i]).margin(1e-12));
}

void same(const Outcome& compiled, const Outcome& header_only) {
  same(compiled.tip, header_only.tip);
  same(compiled.ik, header_only.ik);
  same(compiled.stepped, header_only.stepped);
  CHECK(compiled.ik_error == Approx(header_only.ik_error).margin(1e-12));
  CHECK(compiled.canned_end == Approx(header_only.canned_end).margin(1e-12));
  CHECK(compiled.canned_completed == header_only.canned_completed);
}

/// Not a vacuous comparison: the robot moved, the IK reached its goal, the task completed.
void meaningful(const Outcome& out) {
  REQUIRE(out.tip.size() == 3);
  CHECK(std::abs(out.tip[0]) + std::abs(out.tip[1]) + std::abs(out.tip[2]) > 0.1);
  CHECK(out.ik_error < 1e-4);
  double moved = 0;
  for (double v : out.stepped) moved += std::abs(v);
  CHECK(moved > 0.1);
  CHECK(out.canned_completed);
  CHECK(out.canned_end > 0);
}

}  // namespace

TEST_CASE("compiled instances of Humanoid26 give the header-only results", "[instances]") {
  const Outcome compiled = exercise<robots::Humanoid26>();
  meaningful(compiled);
  same(compiled, exercise<HeaderOnlyHumanoid26>());
}

TEST_CASE("compiled instances of RuntimeRobot give the header-only results", "[instances]") {
  const Outcome compiled = exercise<RuntimeRobot>();
  meaningful(compiled);
  same(compiled, exercise<HeaderOnlyRuntime>());
}
