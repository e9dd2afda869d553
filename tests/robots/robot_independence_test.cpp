// One matrix file, three robots (paper VI-D, robot independence): robots/demos.matrix.xml and
// robots/paper-figure2.matrix.xml load unchanged on the humanoid (robots/humanoid26), the dual-arm
// manipulator (robots/dualarm) and the Unitree H1 (../shared/robots/unitree_h1, never copied into
// the project; its chain map, postures and motions are the project's, in tests/data/). Each
// robot's folder supplies postures and trajectory sets; the matrix does not change. The same
// queries and the same demos run on each, and a table says, per robot, which tasks cannot apply
// and why (the H1 has no hands, so nothing that grasps; no head). Loaded with
// io::MissingParts::keep: the rule is in docs/matrix-format.md, "One matrix, several robots".
//
// Without the shared folder the H1 parts are skipped, saying why, and the program still exits 0
// when the two project robots pass: a test covering two robots of three should run in CI.
#define CATCH_CONFIG_RUNNER
#include <taskmatrix_demo/instances.hpp>  // first: the compiled instances (declared extern)

#include <catch2/catch.hpp>

#include <taskmatrix/scenario/scenario.hpp>

#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/runtime_robot.hpp>

#include <dualarm/dualarm.hpp>
#include <humanoid26/humanoid26.hpp>

#include "../temp_dir.hpp"
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

using namespace taskmatrix;

namespace {

// --- the robots -------------------------------------------------------------------------------

std::string h1_urdf() { return std::string(TASKMATRIX_SHARED_ROBOTS_DIR) + "/unitree_h1/h1.urdf"; }
bool h1_present() { return static_cast<bool>(std::ifstream(h1_urdf())); }
std::string h1_skipped() {
  return "the Unitree H1 model is not at " + h1_urdf() +
         " (it lives in the shared folder beside the project, never in it): its column is left out";
}

// A robot as this test uses it: its model, where its postures and motions are, and the collision
// exclusions its skills and the demos' FCL checks use.
template <class R>
struct Robot {
  std::string label;
  const RobotModel<R>* model = nullptr;
  std::string postures, motions;
  collision::AllowedCollisions allowed;
};

template <class R>
const Robot<R>& project_robot() {
  static const RobotModel<R> model = io::load_robot_model<R>();
  static const Robot<R> robot{std::string(R::name), &model,
                              io::robots_directory() + "/" + std::string(R::name) + "/postures",
                              io::robots_directory() + "/" + std::string(R::name) + "/motions",
                              collision::read_collision_exclusions(model, taskmatrix::installed_robot(model.name))};
  return robot;
}

// The H1: URDF from ../shared, chain map, postures and motions from tests/data; no exclusions
// file in the project, so a set is sampled here (as tests/robots/unitree_h1_test.cpp does).
const Robot<RuntimeRobot>& h1() {
  static const RobotModel<RuntimeRobot> model =
      io::load_robot_model<RuntimeRobot>(h1_urdf(), std::string(TASKMATRIX_TEST_DATA_DIR) + "/unitree_h1.chains.xml");
  static const Robot<RuntimeRobot> robot{
      "unitree_h1", &model, std::string(TASKMATRIX_TEST_DATA_DIR) + "/unitree_h1/postures",
      std::string(TASKMATRIX_TEST_DATA_DIR) + "/unitree_h1/motions", collision::compute_allowed_pairs(model, 3000, 1)};
  return robot;
}

// The G1 with Dex3 hands: URDF and STL meshes from ../shared, as published; chain map, postures,
// motions and the sampled exclusions (`taskmatrix exclusions`) from tests/data.
std::string g1_urdf() {
  return std::string(TASKMATRIX_SHARED_ROBOTS_DIR) + "/unitree_g1/g1_29dof_with_hand_rev_1_0.urdf";
}
bool g1_present() { return static_cast<bool>(std::ifstream(g1_urdf())); }
const Robot<RuntimeRobot>& g1() {
  static const RobotModel<RuntimeRobot> model =
      io::load_robot_model<RuntimeRobot>(g1_urdf(), std::string(TASKMATRIX_TEST_DATA_DIR) + "/unitree_g1.chains.xml");
  static const Robot<RuntimeRobot> robot{
      "unitree_g1", &model, std::string(TASKMATRIX_TEST_DATA_DIR) + "/unitree_g1/postures",
      std::string(TASKMATRIX_TEST_DATA_DIR) + "/unitree_g1/motions",
      collision::read_collision_exclusions(model,
                                           std::string(TASKMATRIX_TEST_DATA_DIR) + "/unitree_g1.exclusions.xml")};
  return robot;
}

// An arm bolted to the floor (tests/data/bolted_arm, the project's): no base chain, so no mobile
// base; its exclusions written by `taskmatrix exclusions`.
std::string bolted_folder() { return std::string(TASKMATRIX_TEST_DATA_DIR) + "/bolted_arm"; }
const Robot<RuntimeRobot>& bolted_arm() {
  static const RobotModel<RuntimeRobot> model =
      io::load_robot_model<RuntimeRobot>(bolted_folder() + "/bolted_arm.chains.xml");
  static const Robot<RuntimeRobot> robot{
      "bolted_arm", &model, bolted_folder() + "/postures", bolted_folder() + "/motions",
      collision::read_collision_exclusions(model, bolted_folder() + "/bolted_arm.collision.xml")};
  return robot;
}

// The context the matrix files are loaded with: the robot's folders, its skills (when its
// collision geometry allows them), the built-in libraries, and tasks needing a part it lacks kept.
template <class R>
io::MatrixContext<R> context_for(const Robot<R>& robot) {
  io::MatrixContext<R> c(*robot.model, robot.postures, robot.motions);
  c.missing_parts = io::MissingParts::keep;
  c.try_planner([&] { return std::make_shared<planning::PlanningSkill<R>>(*robot.model, robot.allowed); });
  c.try_grasping([&] { return std::make_shared<collision::GraspSkill<R>>(*robot.model, robot.allowed); });
  io::add_builtin_procedures(c);
  return c;
}

std::string robots_file(const std::string& name) { return io::robots_directory() + "/" + name; }

// A robot-independent fragment with what the two files lack: a task for the head, and a
// condition on a hand being free.
const char* const head_fragment = R"(<task-matrix>
  <conditions>
    <chains-free name="a-hand-free" chains="singlehand"/>
  </conditions>
  <tasks>
    <postural name="look-ahead" kinematic-chain="head" posture="rest.xml" posture-chains="head"/>
  </tasks>
</task-matrix>)";

// --- what applies where -----------------------------------------------------------------------

// One matrix file on one robot, as the table shows it.
struct FileReport {
  std::vector<std::string> tasks;                                           // in the order of the file
  std::map<std::string, std::string> why_not;                               // task -> why it is not applicable
  std::map<std::string, std::string> conditions;                            // condition -> why it is not applicable
  std::map<std::string, std::vector<std::string>> applies, not_applicable;  // query -> tasks
};

struct Query {
  std::string label;
  TaskQuery query;
};
std::vector<Query> queries() {
  return {{"tasks on singlearm", TaskQuery{}.on("singlearm")},
          {"tasks taking an object", TaskQuery{}.taking(ParameterType::object)}};
}

template <class R>
std::vector<std::string> names(const std::vector<const TaskEntry<R>*>& entries) {
  std::vector<std::string> out;
  for (const auto* e : entries) out.push_back(e->task->name());
  return out;
}

template <class R>
FileReport report_of(const MatrixSnapshot<R>& s) {
  FileReport r;
  for (const auto& entry : s.tasks()) {
    r.tasks.push_back(entry.task->name());
    if (!entry.applicable) r.why_not[entry.task->name()] = entry.why_not;
  }
  for (const auto* c : s.inapplicable_conditions()) r.conditions[c->condition.name()] = c->why_not;
  for (const auto& q : queries()) {
    const auto applies = s.select(q.query);
    TaskQuery all = q.query;
    all.including_inapplicable();
    const auto every = s.select(all);
    // The posting lists and the scan agree, with and without the inapplicable tasks.
    CHECK(names<R>(applies) == names<R>(s.select_by_scan(q.query)));
    CHECK(names<R>(every) == names<R>(s.select_by_scan(all)));
    r.applies[q.label] = names<R>(applies);
    for (const auto* e : every)
      if (!e->applicable) r.not_applicable[q.label].push_back(e->task->name());
  }
  return r;
}

std::string joined(const std::vector<std::string>& words, const char* none = "-") {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out.empty() ? std::string(none) : out;
}

// The per-robot table of one file: a column per robot, a row per task; then, per robot, why the
// tasks (and conditions) that do not apply do not, and the answers to the queries.
void print_table(const std::string& file, const std::vector<std::pair<std::string, FileReport>>& robots) {
  std::printf("\n%s\n", file.c_str());
  std::printf("  %-20s", "task");
  for (const auto& [label, r] : robots) std::printf(" %-14s", label.c_str());
  std::printf("\n");
  for (const auto& task : robots.front().second.tasks) {
    std::printf("  %-20s", task.c_str());
    for (const auto& [label, r] : robots) std::printf(" %-14s", r.why_not.count(task) ? "NOT APPLICABLE" : "applies");
    std::printf("\n");
  }
  for (const auto& [label, r] : robots) {
    if (r.why_not.empty() && r.conditions.empty()) {
      std::printf("  on %s: everything applies\n", label.c_str());
      continue;
    }
    std::printf("  on %s, not applicable:\n", label.c_str());
    for (const auto& task : r.tasks)
      if (r.why_not.count(task)) std::printf("    task %s: %s\n", task.c_str(), r.why_not.at(task).c_str());
    for (const auto& [name, why] : r.conditions) std::printf("    condition %s: %s\n", name.c_str(), why.c_str());
  }
  for (const auto& q : queries()) {
    std::printf("  query \"%s\":\n", q.label.c_str());
    for (const auto& [label, r] : robots) {
      const auto it = r.not_applicable.find(q.label);
      std::printf("    %-12s %s%s%s\n", label.c_str(), joined(r.applies.at(q.label)).c_str(),
                  it == r.not_applicable.end() ? "" : "   (not applicable here: ",
                  it == r.not_applicable.end() ? "" : (joined(it->second) + ")").c_str());
    }
  }
}

// Both files (and the head fragment) on one robot.
template <class R>
std::map<std::string, FileReport> load_all(const Robot<R>& robot) {
  const auto c = context_for(robot);
  std::map<std::string, FileReport> out;
  for (const char* file : {"demos.matrix.xml", "paper-figure2.matrix.xml"}) {
    TaskMatrix<R> matrix(*robot.model);
    io::load_matrix(matrix, robots_file(file), c);
    out[file] = report_of(*matrix.snapshot());
  }
  TaskMatrix<R> matrix(*robot.model);
  io::load_matrix_string(matrix, "head-and-hand.matrix.xml (in this test)", head_fragment, c);
  out["head-and-hand"] = report_of(*matrix.snapshot());
  return out;
}

// --- the demos --------------------------------------------------------------------------------

const LogEntry* find_entry(const ExecutionLog& log, LogEvent event, const std::string& name) {
  for (std::size_t i = 0; i < log.size(); ++i)
    if (log[i].event == event && log[i].name == name) return &log[i];
  return nullptr;
}

// The robot standing at its rest posture (other joints at zero).
template <class R>
RobotState<R> at_rest(const Robot<R>& robot) {
  RobotState<R> start(*robot.model);
  start.position = robot.model->constant(0);
  io::read_posture(*robot.model, robot.postures + "/rest.xml").apply_to(start.position);
  return start;
}

std::map<std::string, std::map<std::string, std::string>> demo_results;  // demo -> robot -> outcome

// Facing-and-waving from demos.matrix.xml: face Alice, who walks past; get ready to wave while
// facing goes on; wave; stop facing when the wave completes (checks as examples/facing_and_waving.cpp).
template <class R>
void facing_and_waving(const Robot<R>& robot) {
  INFO("facing-and-waving on " << robot.label);
  const auto c = context_for(robot);
  TaskMatrix<R> matrix(*robot.model);
  io::load_matrix(matrix, robots_file("demos.matrix.xml"), c);
  const auto snapshot = matrix.snapshot();
  const auto& entry = snapshot->at("facing-and-waving");
  REQUIRE(entry.applicable);
  KinematicSimulator<R> sim(*robot.model, 0.005, at_rest(robot));
  REQUIRE(c.planner);
  std::string why;
  const bool rest_is_free = c.planner->valid(sim.state().position, sim.state().base, WorldState{}, &why);
  INFO("at rest: " << why);
  REQUIRE(rest_is_free);  // the rest posture touches nothing
  WorldState world;
  world.people.push_back({"alice", Eigen::Vector3d(2.0, 2.5, 1.7)});
  ExecutionManager<R> manager(*robot.model, sim, world, ManagerOptions{64, 16384});
  std::vector<std::pair<double, double>> errors;
  const auto walk = [&](double t) {
    world.people[0].position = Eigen::Vector3d(2.0, 2.5 - 0.25 * t, 1.7);
    errors.emplace_back(t, std::abs(facing_error(sim.state().base, world.people[0].position.head<2>())));
  };
  Parameters parameters;
  parameters.set("person", std::string("alice"));
  scenario::RunSetup<R> setup;  // the robot's exclusions passed in: the H1 has no robots/<name>/ folder
  setup.allowed = &robot.allowed;
  setup.each = walk;
  const auto outcome = scenario::run(manager, sim, world, entry.task, parameters, 60.0, setup);
  INFO(outcome.reason << " " << outcome.first_collision);
  CHECK(outcome.status == TaskStatus::completed);
  const auto& log = manager.log();
  const LogEntry* facing_start = find_entry(log, LogEvent::admitted, "facing-and-waving/facing");
  const LogEntry* facing_end = find_entry(log, LogEvent::ended, "facing-and-waving/facing");
  const LogEntry* ready = find_entry(log, LogEvent::admitted, "facing-and-waving/get-ready-to-wave");
  const LogEntry* wave_start = find_entry(log, LogEvent::admitted, "facing-and-waving/wave");
  const LogEntry* wave_end = find_entry(log, LogEvent::ended, "facing-and-waving/wave");
  REQUIRE((facing_start && ready && wave_start && wave_end && facing_end));
  CHECK(ready->time > facing_start->time);
  CHECK(wave_start->time < facing_end->time);  // the arm tasks ran while facing went on
  CHECK(wave_end->status == TaskStatus::completed);
  CHECK(facing_end->status == TaskStatus::force_quit);
  CHECK_FALSE(facing_start->chains.intersects(wave_start->chains));
  double worst = 0;
  for (const auto& [t, e] : errors)
    if (t >= wave_start->time && t <= wave_end->time) worst = std::max(worst, e);
  CHECK(worst < 0.1);  // it kept facing the walking person while waving
  CHECK(outcome.collisions == 0);
  CHECK(manager.chains_in_use().empty());
  char line[160];
  std::snprintf(line, sizeof line, "%s after %.2f s, worst facing error %.3f rad, %d collisions",
                status_name(outcome.status), outcome.time, worst, outcome.collisions);
  demo_results["facing-and-waving"][robot.label] = line;
}

// Pick-and-place from demos.matrix.xml in scenario::table_world (the cup within reach, a vase behind
// it): reach, grasp, carry to the place, release (checks as examples/pick_and_place.cpp, near).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool under_address_sanitizer = true;
#else
constexpr bool under_address_sanitizer = false;
#endif

template <class R>
void pick_and_place(const Robot<R>& robot) {
  INFO("pick-and-place on " << robot.label);
  const auto c = context_for(robot);
  TaskMatrix<R> matrix(*robot.model);
  io::load_matrix(matrix, robots_file("demos.matrix.xml"), c);
  const auto snapshot = matrix.snapshot();
  const auto& entry = snapshot->at("pick-and-place");
  KinematicSimulator<R> sim(*robot.model, 0.005, at_rest(robot));
  // The table where the robot's arm can take the cup (the G1's is raised: its arm is short).
  double raised = 0;
  WorldState world = scenario::table_world_in_reach(*robot.model, at_rest(robot).position, 0.0, *c.grasping, *c.planner,
                                                    0.014, &raised);
  INFO("the table raised " << raised << " m");
  ExecutionManager<R> manager(*robot.model, sim, world, ManagerOptions{64, 16384});
  Parameters parameters;
  parameters.set("object", std::string("cup"));
  const Eigen::Vector3d place = scenario::place_for(world);
  parameters.set("place", place);
  scenario::RunSetup<R> setup;
  setup.allowed = &robot.allowed;
  setup.support = "table";
  const auto outcome = scenario::run(manager, sim, world, entry.task, parameters, 120.0, setup);
  INFO(outcome.reason << " " << outcome.first_collision);
  // Under AddressSanitizer everything runs several times slower, and the G1's reach (OMPL among its
  // meshes) can use up the planner's 2 s of wall time; the run must still end recovered and clean.
  if (under_address_sanitizer && outcome.status == TaskStatus::recovered &&
      outcome.reason.find("no path found within") != std::string::npos) {
    CHECK(outcome.collisions == 0);
    CHECK(manager.chains_in_use().empty());
    demo_results["pick-and-place"][robot.label] = "planner out of time under AddressSanitizer: " + outcome.reason;
    return;
  }
  CHECK(outcome.status == TaskStatus::completed);
  auto ended_as = [&](const char* state) {
    const LogEntry* e = find_entry(manager.log(), LogEvent::ended, std::string("pick-and-place/") + state);
    return e ? e->status : TaskStatus::unknown;
  };
  CHECK(ended_as("let-go-first") == TaskStatus::unknown);  // nothing was held at the start
  CHECK(ended_as("reach-object") == TaskStatus::completed);
  CHECK(ended_as("grasp") == TaskStatus::completed);
  CHECK(ended_as("reach-place") == TaskStatus::completed);
  CHECK(ended_as("release") == TaskStatus::completed);
  const WorldObject& cup = *world.find_object("cup");
  const double off = (cup.pose.translation() - place).norm();
  CHECK(off < 0.03);
  CHECK_FALSE(cup.held_by);
  CHECK(outcome.collisions == 0);  // table, vase, itself, and the carried cup against the vase
  CHECK(manager.chains_in_use().empty());
  if (!robot.model->chains.has_base()) {  // bolted down: the arm alone did it, from where it stands
    CHECK(sim.state().base.x == 0.0);
    CHECK(sim.state().base.y == 0.0);
    CHECK(sim.state().base.yaw == 0.0);
  }
  char line[160];
  std::snprintf(line, sizeof line, "%s after %.2f s, cup %.3f m from the place, %d collisions (table raised %.2f m)",
                status_name(outcome.status), outcome.time, off, outcome.collisions, raised);
  demo_results["pick-and-place"][robot.label] = line;
}

}  // namespace

TEST_CASE("one matrix, several robots: the same files load on each, and each says what does not apply and why",
          "[robots][applicability]") {
  std::vector<std::pair<std::string, std::map<std::string, FileReport>>> all;
  all.emplace_back("humanoid26", load_all(project_robot<robots::Humanoid26>()));
  all.emplace_back("dualarm", load_all(project_robot<robots::DualArm>()));
  if (h1_present()) all.emplace_back("unitree_h1", load_all(h1()));
  for (const char* file : {"demos.matrix.xml", "paper-figure2.matrix.xml", "head-and-hand"}) {
    std::vector<std::pair<std::string, FileReport>> column;
    for (const auto& [label, files] : all) column.emplace_back(label, files.at(file));
    print_table(std::string(file) == "head-and-hand" ? "a head task and a hand condition (a fragment in this test)"
                                                     : "robots/" + std::string(file),
                column);
  }
  if (!h1_present()) std::printf("\nunitree_h1 SKIPPED: %s\n", h1_skipped().c_str());

  // The project's robots have what every task of the two files needs.
  for (std::size_t r = 0; r < 2; ++r)
    for (const auto& [file, report] : all[r].second) {
      INFO(all[r].first << ", " << file);
      CHECK(report.why_not.empty());
      CHECK(report.conditions.empty());
    }
  const auto& demos = all[0].second.at("demos.matrix.xml");
  CHECK(demos.applies.at("tasks on singlearm") == std::vector<std::string>{"reach", "arm-to-rest", "get-ready-to-wave",
                                                                           "wave", "pick-and-place",
                                                                           "facing-and-waving", "greeting"});
  CHECK(demos.applies.at("tasks taking an object") == std::vector<std::string>{"reach", "grasp", "pick-and-place"});
  // The same answers on the dual-arm robot, but for its bow, which moves both arms (the humanoid's, its legs).
  auto dual_arm_answers = demos.applies;
  auto& on_arm = dual_arm_answers.at("tasks on singlearm");
  on_arm.insert(std::find(on_arm.begin(), on_arm.end(), "wave") + 1, "bow");
  CHECK(all[1].second.at("demos.matrix.xml").applies == dual_arm_answers);
  if (!h1_present()) return;

  // The H1: no hand, so nothing that grasps or lets go; no head. Everything else applies.
  const auto& h = all[2].second;
  const auto& hd = h.at("demos.matrix.xml");
  CHECK(hd.tasks == demos.tasks);  // kept, all of them
  REQUIRE(hd.why_not.size() == 3);
  for (const char* task : {"grasp", "release", "pick-and-place"}) {
    INFO(task);
    REQUIRE(hd.why_not.count(task));
    CHECK_THAT(hd.why_not.at(task), Catch::Contains("needs 'singlehand', and h1_description has no hand"));
  }
  CHECK_THAT(hd.why_not.at("release"),
             Catch::Contains("needs posture 'ungrasp-posture.xml', which h1_description does not supply"));
  // The machine says which of its states cannot run here.
  CHECK_THAT(hd.why_not.at("pick-and-place"), Catch::Contains("states let-go-first, release, let-go run 'release'") &&
                                                  Catch::Contains("state grasp runs 'grasp'"));
  CHECK(hd.applies.at("tasks on singlearm") ==
        std::vector<std::string>{"reach", "arm-to-rest", "get-ready-to-wave", "wave", "facing-and-waving", "greeting"});
  CHECK(hd.not_applicable.at("tasks on singlearm") == std::vector<std::string>{"pick-and-place"});
  CHECK(hd.applies.at("tasks taking an object") == std::vector<std::string>{"reach"});
  CHECK(hd.not_applicable.at("tasks taking an object") == std::vector<std::string>{"grasp", "pick-and-place"});
  const auto& hf = h.at("paper-figure2.matrix.xml");
  REQUIRE(hf.why_not.size() == 2);
  CHECK_THAT(hf.why_not.at("ungrasp"), Catch::Contains("has no hand") && Catch::Contains("'ungrasp-posture.xml'"));
  CHECK_THAT(hf.why_not.at("grasp"), Catch::Contains("has no hand") && Catch::Contains("'grasp-posture.xml'"));
  // ready-to-grasp names a hand posture the H1 does not supply, and no task here uses it.
  REQUIRE(hf.conditions.size() == 1);
  CHECK_THAT(hf.conditions.at("ready-to-grasp"),
             Catch::Contains("'hand-pregrasp.xml', which h1_description does not supply") &&
                 Catch::Contains("no task that applies"));
  const auto& hh = h.at("head-and-hand");
  CHECK_THAT(hh.why_not.at("look-ahead"), Catch::Contains("needs 'head', and h1_description has no head"));
  CHECK_THAT(hh.conditions.at("a-hand-free"), Catch::Contains("needs 'singlehand', and h1_description has no hand"));
}

TEST_CASE("on the H1, what does not apply is refused with the reason, by the matrix and by the manager",
          "[robots][applicability][h1]") {
  if (!h1_present()) {
    WARN("SKIPPED: " << h1_skipped());
    return;
  }
  using R = RuntimeRobot;
  const auto& robot = h1();
  const auto c = context_for(robot);
  TaskMatrix<R> matrix(*robot.model);
  io::load_matrix(matrix, robots_file("demos.matrix.xml"), c);
  const auto s = matrix.snapshot();
  REQUIRE(s->task("grasp"));
  CHECK_FALSE(s->task("grasp")->applicable);
  CHECK_THROWS_WITH(s->at("grasp"), Catch::Contains("task 'grasp' is not applicable on robot 'h1_description'") &&
                                        Catch::Contains("has no hand"));
  CHECK(names<R>(s->inapplicable()) == std::vector<std::string>{"grasp", "release", "pick-and-place"});
  const RobotState<R> state = at_rest(robot);
  const WorldState world;
  CHECK_THROWS_WITH(s->choose("grasp", state, world),
                    Catch::Contains("'grasp': it is not applicable on this robot: needs 'singlehand'"));
  CHECK_THAT(s->can_start(*s->task("pick-and-place"), state, world).reason, Catch::Contains("not applicable"));
  // Queries leave them out unless asked.
  CHECK(names<R>(s->select(TaskQuery{}.taking(ParameterType::object))) == std::vector<std::string>{"reach"});
  CHECK(names<R>(s->select(TaskQuery{}.of_kind("grasp"))).empty());
  CHECK(names<R>(s->select(TaskQuery{}.of_kind("grasp").including_inapplicable())) ==
        std::vector<std::string>{"grasp"});
  // What a task shows is kept: its class, chains, parameters, and the machine's states.
  const auto& grasp = *s->task("grasp")->task;
  CHECK(grasp.task_class() == TaskClass::procedural);
  CHECK(grasp.chains() == "singlehand");
  CHECK(grasp.schema().find("object"));
  const auto* machine = dynamic_cast<const NotApplicableTask<R>*>(s->task("pick-and-place")->task.get());
  REQUIRE(machine);
  REQUIRE(dynamic_cast<const MacroTask<R>*>(machine->inner()));
  CHECK(dynamic_cast<const MacroTask<R>*>(machine->inner())->states().size() == 7);
  // The manager refuses it before anything moves.
  WorldState cup;
  cup.objects.push_back({"cup", Eigen::Isometry3d::Identity(), Shape::cylinder(0.02, 0.1), {}});
  ExecutionManager<R> manager(*robot.model, state, cup, ManagerOptions{16, 1024, 0.005});
  Parameters p;
  p.set("object", std::string("cup"));
  const Admission refused = manager.request(s->task("grasp")->task, p);
  CHECK_FALSE(refused);
  CHECK_THAT(refused.reason,
             Catch::Contains("not applicable on robot 'h1_description'") && Catch::Contains("has no hand"));
}

TEST_CASE("the rule: a part the robot lacks is not an error, a typo still is", "[robots][applicability][rule]") {
  // On the dual-arm robot, which has no legs (so this runs without the shared folder too).
  using R = robots::DualArm;
  const auto& robot = project_robot<R>();
  const auto keep = context_for(robot);
  auto load = [&](const io::MatrixContext<R>& c, const std::string& text) {
    TaskMatrix<R> matrix(*robot.model);
    io::load_matrix_string(matrix, "rule.matrix.xml", text, c);
    return matrix.snapshot();
  };
  auto refusal = [&](const io::MatrixContext<R>& c, const std::string& text) {
    try {
      load(c, text);
    } catch (const LoadError& error) {
      return std::string(error.what());
    }
    return std::string("loaded");
  };
  // A leg task whose motion dualarm does not supply: not applicable, both reasons given.
  const auto kick = load(
      keep, "<tasks>\n<acanned name=\"kick\" kinematic-chain=\"singleleg\" trajectory-set=\"kick.xml\"/>\n</tasks>");
  REQUIRE(kick->task("kick"));
  CHECK_THAT(kick->task("kick")->why_not,
             Catch::Contains("needs 'singleleg', and dualarm has no leg") &&
                 Catch::Contains("needs trajectory set 'kick.xml', which dualarm does not supply (motions in"));
  CHECK(kick->task("kick")->task->task_class() == TaskClass::canned_aperiodic);
  // Refused by default (MissingParts::refuse), as before.
  io::MatrixContext<R> refuse = keep;
  refuse.missing_parts = io::MissingParts::refuse;
  CHECK_THAT(
      refusal(refuse,
              "<tasks>\n<acanned name=\"kick\" kinematic-chain=\"singleleg\" trajectory-set=\"bow.xml\"/>\n</tasks>"),
      Catch::Contains("'singleleg' is absent on this robot"));
  // A file missing for chains the robot has is a typo: an error.
  CHECK_THAT(
      refusal(keep,
              "<tasks>\n<acanned name=\"bow\" kinematic-chain=\"singlearm\" trajectory-set=\"bw.xml\"/>\n</tasks>"),
      Catch::Contains("rule.matrix.xml:2") && Catch::Contains("trajectory set 'bw.xml' cannot be read"));
  CHECK_THAT(
      refusal(keep,
              "<tasks>\n<postural name=\"p\" kinematic-chain=\"singlearm\" posture=\"wave-postur.xml\"/>\n</tasks>"),
      Catch::Contains("posture 'wave-postur.xml' cannot be read"));
  // So is a chain that is no standard chain.
  CHECK_THAT(
      refusal(keep, "<tasks>\n<acanned name=\"wag\" kinematic-chain=\"tail\" trajectory-set=\"bow.xml\"/>\n</tasks>"),
      Catch::Contains("unknown chain 'tail'"));
  // A condition whose posture is not supplied: kept when nothing that applies uses it or when
  // only a leg task does; an error as soon as a task that applies here uses it.
  const std::string condition =
      "<conditions>\n<postural name=\"feet-together\" posture=\"feet.xml\"/>\n</conditions>\n";
  CHECK_FALSE(load(keep, condition)->condition("feet-together")->applicable);
  const auto legs = load(keep, condition +
                                   "<tasks>\n<acanned name=\"kick\" kinematic-chain=\"singleleg\" "
                                   "trajectory-set=\"kick.xml\" preconditions=\"feet-together\"/>\n</tasks>");
  CHECK_FALSE(legs->task("kick")->applicable);
  CHECK_THAT(
      refusal(
          keep,
          condition +
              "<tasks>\n<acanned name=\"b\" trajectory-set=\"bow.xml\" preconditions=\"feet-together\"/>\n</tasks>"),
      Catch::Contains("rule.matrix.xml:2") && Catch::Contains("posture 'feet.xml' cannot be read") &&
          Catch::Contains("task 'b'"));
  // A file that is there but for chains the robot lacks (written here, in the build folder) makes
  // the task not applicable; any other fault in a file stays an error.
  io::MatrixContext<R> elsewhere = keep;
  elsewhere.posture_directory = taskmatrix::test::tmp_dir() + "/robot_independence_postures";
  std::filesystem::create_directories(elsewhere.posture_directory);
  std::ofstream(elsewhere.posture_directory + "/kick-ready.xml")
      << "<posture name=\"kick-ready\" chains=\"rightleg\"><joint name=\"r_knee\" position=\"0.3\"/></posture>\n";
  std::ofstream(elsewhere.posture_directory + "/broken.xml") << "<posture name=\"broken\" chains=\"arm_r\">\n";
  const auto ready = load(elsewhere,
                          "<tasks>\n<postural name=\"get-ready-to-kick\" kinematic-chain=\"singlearm\" "
                          "posture=\"kick-ready.xml\"/>\n</tasks>");
  CHECK_THAT(ready->task("get-ready-to-kick")->why_not,
             Catch::Equals("needs posture 'kick-ready.xml', which is for rightleg, and dualarm has no right leg"));
  CHECK_THAT(refusal(elsewhere,
                     "<tasks>\n<postural name=\"p\" kinematic-chain=\"singlearm\" posture=\"broken.xml\"/>\n</tasks>"),
             Catch::Contains("posture 'broken.xml' cannot be read"));
  // A skill left unset is still a mistake; one the robot cannot have is a reason.
  io::MatrixContext<R> bare(*robot.model, robot.postures, robot.motions);
  bare.missing_parts = io::MissingParts::keep;
  io::add_builtin_procedures(bare);
  CHECK_THAT(refusal(bare, "<tasks>\n<procedural name=\"reach\" library=\"reach.so\"/>\n</tasks>"),
             Catch::Contains("set MatrixContext::planner"));
  bare.planner_unavailable = "(a test: no planner)";
  CHECK_THAT(load(bare, "<tasks>\n<procedural name=\"reach\" library=\"reach.so\"/>\n</tasks>")->task("reach")->why_not,
             Catch::Contains("needs a motion-planning skill, and dualarm can have none: (a test: no planner)"));
}

TEST_CASE("a robot whose collision geometry the planner cannot use: no planner, and the tasks needing one do not apply",
          "[robots][applicability][meshes]") {
  // The humanoid with one link described by an empty mesh file, which the FCL adapter
  // refuses: written here, in the build folder, from robots/humanoid26/humanoid26.urdf.
  using R = RuntimeRobot;
  std::ifstream in(robots_file("humanoid26/humanoid26.urdf"));
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  const std::string box = "<geometry><box size=\"0.25 0.32 0.45\"/></geometry>";  // the torso: visual, then collision
  const auto collision = urdf.find(box, urdf.find("<collision>", urdf.find(box)));
  REQUIRE(collision != std::string::npos);
  urdf.replace(collision, box.size(), "<geometry><mesh filename=\"meshes/torso.stl\"/></geometry>");
  urdf.replace(urdf.find("<robot name=\"humanoid26\">"), 25, "<robot name=\"humanoid26_meshes\">");
  const std::string path = taskmatrix::test::tmp_dir() + "/humanoid26_meshes.urdf";
  std::ofstream(path) << urdf;
  // The loader resolves every mesh the URDF names (a missing one is refused): give it the file.
  std::filesystem::create_directories(taskmatrix::test::tmp_dir() + "/meshes");
  std::ofstream(taskmatrix::test::tmp_dir() + "/meshes/torso.stl") << "solid torso\nendsolid torso\n";
  static const RobotModel<R> model = io::load_robot_model<R>(path, robots_file("humanoid26/humanoid26.chains.xml"));
  const Robot<R> robot{"humanoid26_meshes", &model, robots_file("humanoid26/postures"),
                       robots_file("humanoid26/motions"), collision::adjacent_link_pairs(model.description)};
  const auto c = context_for(robot);
  REQUIRE_FALSE(c.planner);
  REQUIRE_FALSE(c.grasping);
  CHECK_THAT(c.planner_unavailable, Catch::Contains("link 'torso': collision mesh '") &&
                                        Catch::Contains("meshes/torso.stl': the file has no triangles"));
  TaskMatrix<R> matrix(model);
  io::load_matrix(matrix, robots_file("demos.matrix.xml"), c);
  const auto s = matrix.snapshot();
  const FileReport report = report_of(*s);
  print_table("robots/demos.matrix.xml on a humanoid26 whose torso is a mesh (made by this test)",
              {{"humanoid26_meshes", report}});
  std::vector<std::string> not_applicable;
  for (const auto* e : s->inapplicable()) not_applicable.push_back(e->task->name());
  CHECK(not_applicable == std::vector<std::string>{"reach", "grasp", "arm-to-rest", "get-ready-to-wave",
                                                   "pick-and-place", "facing-and-waving", "greeting"});
  CHECK_THAT(s->task("get-ready-to-wave")->why_not,
             Catch::Contains("needs a motion-planning skill, and humanoid26_meshes can have none") &&
                 Catch::Contains("the file has no triangles"));
  CHECK_THAT(s->task("grasp")->why_not, Catch::Contains("needs a grasping skill"));
  CHECK_THAT(s->task("facing-and-waving")->why_not,
             Catch::Contains("state get-ready-to-wave runs 'get-ready-to-wave'"));

  // The motion part still runs: the wave alone, from the matrix, from the wave-ready posture.
  RobotState<R> start = [&] {
    RobotState<R> st(model);
    st.position = model.constant(0);
    io::read_posture(model, robot.postures + "/rest.xml").apply_to(st.position);
    io::read_posture(model, robot.postures + "/wave-posture.xml").apply_to(st.position);
    return st;
  }();
  KinematicSimulator<R> sim(model, 0.005, start);
  WorldState world;
  ExecutionManager<R> manager(model, sim, world, ManagerOptions{64, 4096});
  const auto& wave = s->choose("wave", sim.state(), world);
  Parameters p;
  p.set("duration", 2.0);
  p.set("period", 1.0);
  const Admission admission = manager.request(wave.task, p);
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
  std::printf("  the wave alone on humanoid26_meshes: %s after %.2f s\n", status_name(manager.status(admission.id)),
              sim.time());
}

TEST_CASE("the same demos from the matrix on each robot", "[robots][demos]") {
  const auto started = std::chrono::steady_clock::now();
  facing_and_waving(project_robot<robots::Humanoid26>());
  facing_and_waving(project_robot<robots::DualArm>());
  pick_and_place(project_robot<robots::Humanoid26>());
  pick_and_place(project_robot<robots::DualArm>());
  std::vector<std::string> labels{"humanoid26", "dualarm", "bolted_arm"};
  pick_and_place(bolted_arm());
  {
    // Facing-and-waving is not applicable on the bolted arm: the manager refuses it, saying why.
    const auto c = context_for(bolted_arm());
    TaskMatrix<RuntimeRobot> matrix(*bolted_arm().model);
    io::load_matrix(matrix, robots_file("demos.matrix.xml"), c);
    const RobotState<RuntimeRobot> state = at_rest(bolted_arm());
    WorldState world;
    ExecutionManager<RuntimeRobot> manager(*bolted_arm().model, state, world, ManagerOptions{64, 4096, 0.005});
    Parameters parameters;
    parameters.set("person", std::string("alice"));
    const Admission refused = manager.request(matrix.snapshot()->task("facing-and-waving")->task, parameters);
    CHECK_FALSE(refused);
    CHECK_THAT(refused.reason, Catch::Contains("has no mobile base"));
    demo_results["facing-and-waving"]["bolted_arm"] = "refused: " + refused.reason;
  }
  if (h1_present()) {
    labels.push_back("unitree_h1");
    facing_and_waving(h1());
    // Pick-and-place is not applicable on the H1: the manager refuses it, saying why.
    const auto c = context_for(h1());
    TaskMatrix<RuntimeRobot> matrix(*h1().model);
    io::load_matrix(matrix, robots_file("demos.matrix.xml"), c);
    const auto s = matrix.snapshot();
    KinematicSimulator<RuntimeRobot> sim(*h1().model, 0.005, at_rest(h1()));
    WorldState world =
        scenario::table_world(*h1().model, io::read_posture(*h1().model, h1().postures + "/rest.xml"), 0.0);
    ExecutionManager<RuntimeRobot> manager(*h1().model, sim, world, ManagerOptions{64, 4096});
    Parameters parameters;
    parameters.set("object", std::string("cup"));
    parameters.set("place", scenario::place_for(world));
    const Admission refused = manager.request(s->task("pick-and-place")->task, parameters);
    CHECK_FALSE(refused);
    CHECK_THAT(refused.reason,
               Catch::Contains("not applicable on robot 'h1_description'") && Catch::Contains("has no hand"));
    demo_results["pick-and-place"]["unitree_h1"] = "refused: " + refused.reason;
  }
  if (g1_present()) {
    // The G1's collision geometry is 38 STL meshes (convex hulls in FCL): planned and checked with them.
    labels.push_back("unitree_g1");
    facing_and_waving(g1());
    // Its Dex3 hands grasp through the chain map's <hand> elements (collision/hand_grasp.hpp);
    // its table is raised to where its arm takes the cup from the side.
    pick_and_place(g1());
  }
  std::printf("\nthe demos from robots/demos.matrix.xml (kinematic simulator, FCL-checked every period)\n");
  for (const auto& [demo_name, by_robot] : demo_results) {
    std::printf("  %s\n", demo_name.c_str());
    for (const auto& label : labels)
      std::printf("    %-12s %s\n", label.c_str(), by_robot.count(label) ? by_robot.at(label).c_str() : "-");
  }
  if (!h1_present()) std::printf("  unitree_h1 SKIPPED: %s\n", h1_skipped().c_str());
  if (!g1_present()) std::printf("  unitree_g1 SKIPPED: the G1 is not at %s\n", g1_urdf().c_str());
  std::printf("  (%.1f s of wall time)\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
}

TEST_CASE(
    "an arm bolted down: reach runs on the arm alone and says so when a target is out of its reach; facing is "
    "not applicable",
    "[robots][applicability][fixed-base]") {
  using R = RuntimeRobot;
  const auto& robot = bolted_arm();
  const auto& m = *robot.model;
  REQUIRE_FALSE(m.chains.has_base());
  // The demos' matrix loads unchanged: what needs the base to turn does not apply, and says why;
  // reach and pick-and-place (on `singlearm base?`) do.
  const auto files = load_all(robot);
  const auto& demos = files.at("demos.matrix.xml");
  for (const char* task : {"facing", "facing-and-waving"}) {
    INFO(task);
    REQUIRE(demos.why_not.count(task));
    CHECK_THAT(demos.why_not.at(task), Catch::Contains("needs 'base', and bolted_arm has no mobile base"));
  }
  for (const char* task : {"reach", "grasp", "release", "pick-and-place", "wave"}) {
    INFO(task << ": " << (demos.why_not.count(task) ? demos.why_not.at(task) : ""));
    CHECK_FALSE(demos.why_not.count(task));
  }
  const auto c = context_for(robot);
  TaskMatrix<R> matrix(m);
  io::load_matrix(matrix, robots_file("demos.matrix.xml"), c);
  const auto s = matrix.snapshot();
  CHECK(s->at("reach").task->chains() == "singlearm base?");
  // Within reach: the arm alone takes its tip there, and the base never moves. Out of reach: it
  // fails at once, saying how near the arm came and that there is no base to move closer.
  auto reach = [&](const Eigen::Vector3d& point) {
    KinematicSimulator<R> sim(m, 0.005, at_rest(robot));
    WorldState world;
    ExecutionManager<R> manager(m, sim, world, ManagerOptions{64, 4096});
    Parameters target;
    target.set("target", ParameterValue(point));
    const Admission admitted = manager.request(s->at("reach").task, target);
    REQUIRE(admitted);
    const LogEntry* admitted_entry = find_entry(manager.log(), LogEvent::admitted, "reach");
    REQUIRE(admitted_entry);
    CHECK(admitted_entry->chains == ChainSet::of(m.chains.at("arm")));  // the arm, nothing else
    RobotCommand<R> command = sim.hold();
    bool base_still = true;
    for (int k = 0; k < 6000 && manager.status(admitted.id) == TaskStatus::running; ++k) {
      manager.service();
      manager.tick(sim.time(), command);
      base_still = base_still && command.base_velocity.forward == 0 && command.base_velocity.left == 0 &&
                   command.base_velocity.turn == 0;
      sim.step(command);
    }
    CHECK(base_still);
    const int palm = *m.description.find_link("palm");
    return std::make_tuple(manager.status(admitted.id), manager.reason(admitted.id),
                           (link_pose(m, palm, sim.state().position, sim.state().base).translation() - point).norm());
  };
  const auto [near_status, near_reason, near_off] = reach(Eigen::Vector3d(0.45, -0.2, 0.55));
  INFO(near_reason);
  CHECK(near_status == TaskStatus::completed);
  CHECK(near_off <= 0.01);
  const auto [far_status, far_reason, far_off] = reach(Eigen::Vector3d(1.6, 0.0, 0.5));
  CHECK(far_status == TaskStatus::failed);
  CHECK_THAT(far_reason, Catch::Contains("out of reach: arm 'arm' cannot take its tip 'palm' to the target") &&
                             Catch::Contains("the nearest it came was") &&
                             Catch::Contains("bolted_arm has no mobile base to move closer"));
  CHECK(far_off > 0.5);
}

int main(int argc, char** argv) {
  const int result = Catch::Session().run(argc, argv);
  if (!h1_present())
    std::printf(
        "\nNOTE: %s. The two project robots ran; exiting %d on their result, not 77, so that CI still runs them.\n",
        h1_skipped().c_str(), result);
  return result;
}
