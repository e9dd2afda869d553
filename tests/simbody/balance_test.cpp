// Static balance (skill/balance.hpp): the centre of mass the condition computes agrees with the
// Simbody model's; humanoid26 standing at rest and in its bow is balanced, a bow too deep for its
// feet is not, with the reason; a robot without feet is refused; and as an incondition it ends a
// motion into the deep bow before it gets there, while the ordinary bow completes; and `<balance>`
// loads from a matrix file.
#include "../load_error.hpp"
#include "../temp_dir.hpp"
#include "../test_robots.hpp"

#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/simbody/dynamic_model.hpp>
#include <taskmatrix/skill/balance.hpp>
#include <taskmatrix/task/canned.hpp>

#include <catch2/catch.hpp>

#include <fstream>
#include <random>
#include <sstream>

using namespace taskmatrix;
using H = test::Humanoid26;

namespace {

// humanoid26 at rest with the legs in `bow` (hip pitch, knee, ankle pitch on both legs).
JointVector<H> bowing(double hip, double knee, double ankle) {
  const auto& m = test::model<H>();
  JointVector<H> q = test::posture_vector<H>("rest.xml");
  for (const char* side : {"r_", "l_"}) {
    q(m.joint_index(std::string(side) + "hip_pitch")) = hip;
    q(m.joint_index(std::string(side) + "knee")) = knee;
    q(m.joint_index(std::string(side) + "ankle_pitch")) = ankle;
  }
  return q;
}

ConditionReport balanced_at(const Condition<H>& condition, const JointVector<H>& q) {
  RobotState<H> state(test::model<H>());
  state.position = q;
  const WorldState world;
  return condition.explain({test::model<H>(), state, world});
}

}  // namespace

TEMPLATE_TEST_CASE("balance: the centre of mass agrees with the Simbody model's", "[balance]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  simbody::DynamicModel<TestType> dynamics(m);
  KinematicsData<TestType> data(m);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const auto q = test::random_configuration(m, rng);
    const BasePose base{0.3 * trial, -0.1, 0.2 * trial};
    forward_kinematics(m, data, q, base);
    dynamics.set_positions(q, base);
    const SimTK::Vec3 expected = dynamics.matter().calcSystemMassCenterLocationInGround(dynamics.state());
    const Eigen::Vector3d com = centre_of_mass(m, data);
    CHECK((com - Eigen::Vector3d(expected[0], expected[1], expected[2])).norm() < 1e-9);
  }
}

TEST_CASE("balance: standing and bowing are balanced, a bow too deep is not, and says why", "[balance]") {
  const auto& m = test::model<H>();
  const auto balanced = balance_condition<H>("balanced", m);
  CHECK(balanced_at(balanced, test::posture_vector<H>("rest.xml")).holds);
  JointVector<H> bow = test::posture_vector<H>("rest.xml");
  test::posture<H>("bow.xml").apply_to(bow);
  const auto bowed = balanced_at(balanced, bow);
  INFO(bowed.reason);
  CHECK(bowed.holds);
  const auto deep = balanced_at(balanced, bowing(-1.4, 0.0, 0.0));
  CHECK_FALSE(deep.holds);
  CHECK_THAT(deep.reason,
             Catch::Contains("'balanced': the centre of mass") && Catch::Contains("outside the support polygon"));
  // A margin wider than the feet: even standing is not balanced enough.
  BalanceOptions strict;
  strict.margin = 0.5;
  CHECK_THAT(balanced_at(balance_condition<H>("strict", m, strict), test::posture_vector<H>("rest.xml")).reason,
             Catch::Contains("less than the margin of 50.0 cm"));
}

TEST_CASE("balance: a robot without feet is refused, naming what to do", "[balance]") {
  CHECK_THROWS_WITH(balance_condition<test::DualArm>("balanced", test::model<test::DualArm>()),
                    Catch::Contains("has no feet") && Catch::Contains("BalanceOptions::feet"));
  BalanceOptions named;
  named.feet = {"no_such_foot"};
  CHECK_THROWS_WITH(balance_condition<H>("balanced", test::model<H>(), named),
                    Catch::Contains("no foot link 'no_such_foot'"));
}

TEST_CASE("balance: as an incondition it ends a motion that would tip the robot, before it falls", "[balance]") {
  const auto& m = test::model<H>();
  const auto balanced = balance_condition<H>("balanced", m);
  // A motion of both legs from rest to `to` in 2 s, played by a canned task that must stay balanced.
  auto run = [&](const JointVector<H>& to, TaskStatus& status, std::string& reason, JointVector<H>& end) {
    const JointVector<H> from = test::posture_vector<H>("rest.xml");
    std::ostringstream file;
    file
        << "<trajectory-set name=\"lean\" interpolation=\"cubic\">\n  <joint-trajectory chains=\"rightleg leftleg\">\n";
    for (const auto& [time, q] : {std::pair<double, const JointVector<H>*>{0.0, &from}, {2.0, &to}}) {
      file << "    <waypoint time=\"" << time << "\" positions=\"";
      for (const char* leg : {"rightleg", "leftleg"})
        for (int joint : m.chains[m.chains.at(leg)].joints) file << (*q)(joint) << ' ';
      file << "\"/>\n";
    }
    file << "  </joint-trajectory>\n</trajectory-set>\n";
    const std::string path = test::tmp_dir() + "/lean.xml";
    std::ofstream(path) << file.str();
    auto lean = std::make_shared<CannedTask<H>>(
        "lean", std::make_shared<const TrajectorySet<H>>(io::read_trajectory_set(m, path)), false);
    lean->maintain(balanced);
    RobotState<H> start(m);
    start.position = from;
    KinematicSimulator<H> sim(m, 0.005, start);
    WorldState world;
    ExecutionManager<H> manager(m, sim.state(), world, ManagerOptions{16, 4096, sim.step_size()});
    auto command = sim.hold();
    Parameters two_seconds;
    two_seconds.set("duration", 2.0);
    const auto admission = manager.request(lean, two_seconds);
    INFO(admission.reason);
    REQUIRE(admission);
    for (int i = 0; i < 1000 && !ended(manager.status(admission.id)); ++i) {
      manager.service();
      manager.tick(sim.time(), command);
      sim.step(command);
    }
    status = manager.status(admission.id);
    reason = manager.reason(admission.id);
    end = sim.state().position;
  };
  JointVector<H> bow = test::posture_vector<H>("rest.xml");
  test::posture<H>("bow.xml").apply_to(bow);
  TaskStatus status = TaskStatus::unknown;
  std::string reason;
  JointVector<H> end;
  run(bow, status, reason, end);
  INFO(reason);
  CHECK(status == TaskStatus::completed);

  const JointVector<H> deep = bowing(-1.4, 0.0, 0.0);
  run(deep, status, reason, end);
  CHECK(status == TaskStatus::failed);
  CHECK_THAT(reason, Catch::Contains("incondition 'balanced' no longer holds"));
  // Stopped on the way: the hips never got near the deep bow.
  const int hip = m.joint_index("r_hip_pitch");
  CHECK(end(hip) > -1.2);
  CHECK_FALSE(balanced_at(balanced, end).holds);
}

TEST_CASE("balance: <balance> in a matrix file, not applicable on a robot without legs", "[balance][io]") {
  const std::string text =
      "<task-matrix>\n<conditions>\n  <balance name=\"balanced\" margin=\"0.02\"/>\n</conditions>\n</task-matrix>\n";
  TaskMatrix<H> matrix(test::model<H>());
  io::MatrixContext<H> context(test::model<H>(), installed_robot("humanoid26"));
  io::load_matrix_string(matrix, "balance.matrix.xml", text, context);
  const auto* entry = matrix.snapshot()->condition("balanced");
  REQUIRE(entry);
  CHECK(entry->applicable);
  CHECK(balanced_at(entry->condition, test::posture_vector<H>("rest.xml")).holds);
  CHECK_FALSE(balanced_at(entry->condition, bowing(-1.4, 0.0, 0.0)).holds);
  const auto bad = test::load_error([&] {
    io::load_matrix_string(matrix, "bad.matrix.xml",
                           "<conditions>\n<balance name=\"wobbly\" margin=\"-1\"/>\n</conditions>\n", context);
  });
  CHECK(bad.line() == 2);
  CHECK_THAT(bad.what(), Catch::Contains("'margin' must be a distance"));

  using D = test::DualArm;
  TaskMatrix<D> legless(test::model<D>());
  io::MatrixContext<D> keep(test::model<D>(), installed_robot("dualarm"));
  keep.missing_parts = io::MissingParts::keep;
  io::load_matrix_string(legless, "balance.matrix.xml", text, keep);
  const auto* kept = legless.snapshot()->condition("balanced");
  REQUIRE(kept);
  CHECK_FALSE(kept->applicable);
  CHECK_THAT(kept->why_not, Catch::Contains("rightleg"));
}
