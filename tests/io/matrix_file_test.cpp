// Task matrix files on both robots: the paper's Figure 2 loads as printed, with the right classes,
// chains and parameters; robots/demos.matrix.xml gives the same machines as the C++ demos; every
// robots/*.matrix.xml survives load -> save -> load; each kind of error names file, line and
// element and leaves the matrix as it was; fragments are added online, all or nothing.
#include "../temp_dir.hpp"
#include "../test_robots.hpp"
#include <taskmatrix/scenario/scenario.hpp>

#include <taskmatrix/collision/grasp_skill.hpp>
#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/task/run_task.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>

using namespace taskmatrix;

namespace {

template <class R>
std::shared_ptr<planning::PlanningSkill<R>> planner() {
  static const auto skill =
      std::make_shared<planning::PlanningSkill<R>>(test::model<R>(), installed_robot(test::model<R>().name));
  return skill;
}
template <class R>
std::shared_ptr<collision::GraspSkill<R>> grasping() {
  static const auto skill =
      std::make_shared<collision::GraspSkill<R>>(test::model<R>(), installed_robot(test::model<R>().name));
  return skill;
}

// The context the tests load with: the robot's folders, the real skills, the built-ins.
template <class R>
io::MatrixContext<R> context(bool skills = true) {
  io::MatrixContext<R> c(test::model<R>(), installed_robot(test::model<R>().name));
  if (skills) {
    c.planner = planner<R>();
    c.grasping = grasping<R>();
  }
  io::add_builtin_procedures(c);
  return c;
}

std::string robots_file(const std::string& name) { return io::robots_directory() + "/" + name; }

template <class R>
void same_schema(const ParameterSchema& a, const ParameterSchema& b) {
  REQUIRE(a.specs().size() == b.specs().size());
  for (std::size_t i = 0; i < a.specs().size(); ++i) {
    const auto& x = a.specs()[i];
    const auto& y = b.specs()[i];
    CHECK(x.name == y.name);
    CHECK(x.type == y.type);
    REQUIRE(x.fallback.has_value() == y.fallback.has_value());
    if (x.fallback) {
      CHECK(x.fallback->index() == y.fallback->index());
      if (const double* d = std::get_if<double>(&*x.fallback)) {
        if (!std::isnan(*d)) CHECK(*d == std::get<double>(*y.fallback));
      }
      if (const std::string* s = std::get_if<std::string>(&*x.fallback))
        CHECK(*s == std::get<std::string>(*y.fallback));
    }
  }
}

template <class Conditions>
std::vector<std::string> names_of(const Conditions& conditions) {
  std::vector<std::string> out;
  for (const auto& c : conditions) out.push_back(c.name());
  return out;
}

// Same machine: states (name, task, wires, final, wait), transitions, guards, chains, parameters.
template <class R>
void same_machine(const MacroTask<R>& a, const MacroTask<R>& b) {
  INFO("macro task " << a.name());
  CHECK(a.name() == b.name());
  CHECK(a.chains() == b.chains());
  same_schema<R>(a.schema(), b.schema());
  REQUIRE(a.states().size() == b.states().size());
  for (std::size_t i = 0; i < a.states().size(); ++i) {
    const auto& x = a.states()[i];
    const auto& y = b.states()[i];
    INFO("state " << x.name);
    CHECK(x.name == y.name);
    CHECK(x.task->name() == y.task->name());
    CHECK(x.task->task_class() == y.task->task_class());
    CHECK(x.task->chains() == y.task->chains());
    same_schema<R>(x.task->schema(), y.task->schema());
    CHECK(names_of(x.task->preconditions()) == names_of(y.task->preconditions()));
    CHECK(x.final == y.final);
    CHECK(x.outcome == y.outcome);
    CHECK(x.wait == y.wait);
    REQUIRE(x.wires.size() == y.wires.size());
    for (std::size_t w = 0; w < x.wires.size(); ++w) {
      CHECK(x.wires[w].target == y.wires[w].target);
      CHECK(x.wires[w].source == y.wires[w].source);
      CHECK(x.wires[w].name == y.wires[w].name);
      CHECK(x.wires[w].state == y.wires[w].state);
      CHECK(x.wires[w].value.index() == y.wires[w].value.index());
      if (const double* d = std::get_if<double>(&x.wires[w].value)) CHECK(*d == std::get<double>(y.wires[w].value));
    }
  }
  REQUIRE(a.transitions().size() == b.transitions().size());
  for (std::size_t i = 0; i < a.transitions().size(); ++i) {
    const auto& x = a.transitions()[i];
    const auto& y = b.transitions()[i];
    INFO("transition " << i << " from " << x.from);
    CHECK(x.from == y.from);
    CHECK(x.message.text() == y.message.text());
    CHECK(x.execute == y.execute);
    CHECK(x.target == y.target);
    CHECK(x.guard == y.guard);
    CHECK(x.from_index == y.from_index);
    CHECK(x.target_index == y.target_index);
  }
  CHECK(a.variable_names() == b.variable_names());
}

// The tasks of `s`, in the order added.
template <class R>
std::vector<const TaskEntry<R>*> in_order(const MatrixSnapshot<R>& s) {
  std::vector<const TaskEntry<R>*> out;
  for (const auto& entry : s.tasks()) out.push_back(&entry);
  return out;
}

// Same matrix: entries, kinds, definitions, chains, schemas, conditions, machines.
template <class R>
void same_matrix(const MatrixSnapshot<R>& a, const MatrixSnapshot<R>& b) {
  REQUIRE(a.conditions().size() == b.conditions().size());
  for (const auto& [name, entry] : a.conditions()) {
    INFO("condition " << name);
    const auto* other = b.condition(name);
    REQUIRE(other);
    REQUIRE(entry.info.definition);
    REQUIRE(other->info.definition);
    CHECK(*entry.info.definition == *other->info.definition);
  }
  std::vector<std::string> pa, pb, ma, mb;
  for (const auto& [name, entry] : a.postures()) pa.push_back(name);
  for (const auto& [name, entry] : b.postures()) pb.push_back(name);
  for (const auto& [name, entry] : a.motions()) ma.push_back(name);
  for (const auto& [name, entry] : b.motions()) mb.push_back(name);
  CHECK(pa == pb);
  CHECK(ma == mb);
  REQUIRE(a.tasks().size() == b.tasks().size());
  const std::vector<const TaskEntry<R>*> as = in_order(a), bs = in_order(b);
  for (std::size_t i = 0; i < as.size(); ++i) {
    const auto& x = *as[i];
    const auto& y = *bs[i];
    INFO("task " << x.task->name());
    CHECK(x.task->name() == y.task->name());
    CHECK(x.kind == y.kind);
    CHECK(x.task->task_class() == y.task->task_class());
    CHECK(x.task->chains() == y.task->chains());
    CHECK(x.task->tags() == y.task->tags());
    CHECK(names_of(x.task->preconditions()) == names_of(y.task->preconditions()));
    CHECK(names_of(x.task->inconditions()) == names_of(y.task->inconditions()));
    same_schema<R>(x.task->schema(), y.task->schema());
    REQUIRE(x.info.definition);
    REQUIRE(y.info.definition);
    CHECK(*x.info.definition == *y.info.definition);
    const auto* mx = dynamic_cast<const MacroTask<R>*>(x.task.get());
    const auto* my = dynamic_cast<const MacroTask<R>*>(y.task.get());
    REQUIRE((mx != nullptr) == (my != nullptr));
    if (mx) same_machine(*mx, *my);
  }
}

template <class R>
std::string saved(const MatrixSnapshot<R>& snapshot) {
  std::ostringstream out;
  io::save_matrix(snapshot, out);
  return out.str();
}

// Loads `text` as `name` into `matrix`, which must refuse it with a LoadError at `line` and
// `element`, and stay as it was. Returns the message.
template <class R>
std::string refused(TaskMatrix<R>& matrix, const io::MatrixContext<R>& c, const std::string& text, int line,
                    const std::string& element, const std::string& name = "fragment.matrix.xml") {
  const auto before = matrix.snapshot();
  const std::string before_text = saved(*before);
  try {
    io::load_matrix_string(matrix, name, text, c);
  } catch (const LoadError& error) {
    const std::string what = error.what();
    INFO(what);
    CHECK(error.file() == name);
    CHECK(error.line() == line);
    CHECK(error.element() == element);
    CHECK_THAT(what, Catch::Contains(name + ":" + std::to_string(line)));
    if (!element.empty()) CHECK_THAT(what, Catch::Contains("<" + element + ">"));
    // Unchanged: the same published version, the same entries.
    CHECK(matrix.snapshot() == before);
    CHECK(matrix.version() == before->version());
    CHECK(matrix.snapshot()->tasks().size() == before->tasks().size());
    CHECK(matrix.snapshot()->conditions().size() == before->conditions().size());
    CHECK(matrix.snapshot()->postures().size() == before->postures().size());
    CHECK(saved(*matrix.snapshot()) == before_text);
    return what;
  }
  FAIL("the fragment was accepted:\n" << text);
  return {};
}

template <class R>
RobotState<R> at(const std::string& posture) {
  RobotState<R> state(test::model<R>());
  state.position = test::posture_vector<R>("rest.xml");
  if (posture != "rest.xml") test::posture<R>(posture).apply_to(state.position);
  return state;
}

}  // namespace

TEMPLATE_TEST_CASE("the paper's Figure 2 loads as printed", "[io][matrix]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const auto c = context<TestType>();
  TaskMatrix<TestType> matrix(m);
  const std::string path = robots_file("paper-figure2.matrix.xml");
  io::load_matrix(matrix, path, c);
  const auto s = matrix.snapshot();
  CHECK(s->version() == 1);

  // Conditions.
  REQUIRE(s->conditions().size() == 2);
  const auto* ready = s->condition("ready-to-wave");
  REQUIRE(ready);
  CHECK(ready->info.origin.file == path);
  CHECK(ready->info.origin.line == 2);
  REQUIRE(ready->info.definition);
  CHECK(ready->info.definition->element == "postural");
  CHECK(ready->info.definition->attributes ==
        std::vector<std::pair<std::string, std::string>>{{"name", "ready-to-wave"}, {"posture", "wave-posture.xml"}});
  REQUIRE(ready->info.uses.size() == 1);
  CHECK(ready->info.uses[0].kind == Reference::Kind::posture);
  CHECK(ready->info.uses[0].name == "wave-posture.xml");
  WorldState world;
  CHECK(ready->condition.holds({m, at<TestType>("wave-posture.xml"), world}));
  CHECK_FALSE(ready->condition.holds({m, at<TestType>("rest.xml"), world}));
  REQUIRE(s->condition("ready-to-grasp"));
  CHECK(s->condition("ready-to-grasp")->info.origin.line == 3);

  // The postures and the motion, by file name, each loaded once.
  for (const char* file : {"wave-posture.xml", "hand-pregrasp.xml", "ungrasp-posture.xml", "grasp-posture.xml"})
    CHECK(s->posture(file));
  CHECK(s->postures().size() == 4);
  REQUIRE(s->motion("wave.xml"));
  CHECK(s->motions().size() == 1);
  CHECK(s->posture("wave-posture.xml")->posture->name == "wave-ready");

  // Tasks, in the order written.
  REQUIRE(s->tasks().size() == 5);
  std::vector<std::string> names;
  for (const auto& entry : s->tasks()) names.push_back(entry.task->name());
  CHECK(names == std::vector<std::string>{"get-ready-to-wave", "wave", "ungrasp", "grasp", "reach"});
  for (const auto& entry : s->tasks()) CHECK(entry.kind == entry.task->name());

  const auto& get_ready = s->at("get-ready-to-wave");
  REQUIRE(dynamic_cast<const PosturalTask<TestType>*>(get_ready.task.get()));
  CHECK(get_ready.task->task_class() == TaskClass::postural);
  CHECK(get_ready.task->chains() == "singlearm");
  CHECK(dynamic_cast<const PosturalTask<TestType>&>(*get_ready.task).posture().name == "wave-ready");
  CHECK(get_ready.info.origin.line == 7);

  const auto& wave = s->at("wave");
  const auto* canned = dynamic_cast<const CannedTask<TestType>*>(wave.task.get());
  REQUIRE(canned);
  CHECK(wave.task->task_class() == TaskClass::canned_periodic);
  CHECK(wave.task->chains() == "rightarm");
  CHECK(&canned->motion() == s->motion("wave.xml")->motion.get());
  REQUIRE(wave.task->schema().specs().size() == 2);
  CHECK(wave.task->schema().find("duration")->type == ParameterType::floating);
  CHECK(wave.task->schema().find("period")->type == ParameterType::floating);
  CHECK(names_of(wave.task->preconditions()) == std::vector<std::string>{"ready-to-wave"});
  CHECK(wave.info.origin.line == 9);
  bool uses_condition = false, uses_motion = false;
  for (const auto& r : wave.info.uses) {
    uses_condition = uses_condition || (r.kind == Reference::Kind::condition && r.name == "ready-to-wave");
    uses_motion = uses_motion || (r.kind == Reference::Kind::motion && r.name == "wave.xml");
  }
  CHECK(uses_condition);
  CHECK(uses_motion);

  const auto& ungrasp = s->at("ungrasp");
  REQUIRE(dynamic_cast<const PosturalTask<TestType>*>(ungrasp.task.get()));
  CHECK(ungrasp.task->chains() == "singlehand");

  const auto& grasp = s->at("grasp");
  const auto* grasp_task = dynamic_cast<const GraspTask<TestType>*>(grasp.task.get());
  REQUIRE(grasp_task);
  CHECK(grasp.task->task_class() == TaskClass::procedural);
  CHECK(grasp.task->chains() == "singlehand");
  CHECK(grasp.task->schema().find("duration")->type == ParameterType::floating);
  CHECK(grasp.task->schema().find("object"));
  REQUIRE(grasp_task->closed());
  CHECK(grasp_task->closed()->name == "grasp");
  CHECK(grasp_task->closed()->chains == ChainSet::of(m.chains.at("righthand")));
  REQUIRE(grasp.info.definition);
  CHECK(*grasp.info.definition->attribute("procedural-parameters") == "posture=grasp-posture.xml");

  const auto& reach = s->at("reach");
  REQUIRE(dynamic_cast<const ReachTask<TestType>*>(reach.task.get()));
  CHECK(reach.task->chains() == "singlearm base?");
  CHECK(reach.task->schema().find("target"));

  // Queried like any other entries.
  CHECK(s->select(TaskQuery().on("rightarm")).size() == 3);  // get-ready-to-wave, wave, reach
  CHECK(s->select(TaskQuery().of_class(TaskClass::procedural)).size() == 2);
}

TEMPLATE_TEST_CASE("Figure 2's grasp refuses an object thinner than its closed posture", "[io][matrix][grasp]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  TaskMatrix<TestType> matrix(m);
  io::load_matrix(matrix, robots_file("paper-figure2.matrix.xml"), context<TestType>());
  const auto& grasp = *matrix.snapshot()->at("grasp").task;
  const ChainId hand = m.chains.at("righthand");
  const int joint = m.chains[hand].joints.front();
  const double closed = test::posture<TestType>("grasp-posture.xml").position(joint);

  // A cylinder of `radius` in the open hand, where the grasp skill wants it for the palm as it is.
  auto try_grasp = [&](double radius) {
    KinematicSimulator<TestType> sim(m, 0.002, at<TestType>("rest.xml"));
    const Eigen::Isometry3d palm_now = link_pose(m, palm_link(m, hand), sim.state().position, sim.state().base);
    collision::GraspPlanner<TestType> fingers_of(m, hand);
    const Eigen::Vector3d fingers = palm_now.linear() * fingers_of.finger_direction();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), -fingers).toRotationMatrix();
    pose.translation() = palm_now.translation() + 0.12 * fingers;
    WorldState world;
    world.objects.push_back({"stick", pose, Shape::cylinder(radius, 0.08), {}});
    const auto plan = grasping<TestType>()->configure(hand, world.objects[0], palm_now);
    REQUIRE(plan.success);
    world.objects[0].pose.translation() += palm_now.translation() - plan.palm_pose.translation();
    Parameters stick;
    stick.set("object", std::string("stick"));
    return std::make_pair(plan.gripper_position, run_task(grasp, sim, world, stick, 10.0));
  };
  const auto [fits_at, fits] = try_grasp(0.012);
  INFO("a 12 mm radius touches at " << fits_at << ", closed is " << closed << ": " << fits.reason);
  CHECK(fits.completed());
  const auto [thin_at, thin] = try_grasp(0.001);
  INFO("a 1 mm radius touches at " << thin_at << ", closed is " << closed);
  REQUIRE(std::abs(thin_at) < std::abs(closed));  // the premise: open is away from zero on both hands here
  CHECK(thin.state == RunState::failed);
  CHECK_THAT(thin.reason, Catch::Contains("too thin") && Catch::Contains("closed posture 'grasp'"));
}

TEMPLATE_TEST_CASE("demos.matrix.xml gives the machines of the C++ demos", "[io][matrix][demo]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  TaskMatrix<TestType> matrix(m);
  io::load_matrix(matrix, robots_file("demos.matrix.xml"), context<TestType>());
  const auto s = matrix.snapshot();
  const scenario::Library<TestType> lib(m, installed_robot(m.name));
  const auto pick = scenario::pick_and_place(lib);
  const auto wave = scenario::facing_and_waving(lib);
  const auto* loaded_pick = dynamic_cast<const MacroTask<TestType>*>(s->at("pick-and-place").task.get());
  const auto* loaded_wave = dynamic_cast<const MacroTask<TestType>*>(s->at("facing-and-waving").task.get());
  REQUIRE(loaded_pick);
  REQUIRE(loaded_wave);
  same_machine(*pick, *loaded_pick);
  CHECK(loaded_pick->states()[static_cast<std::size_t>(loaded_pick->state_index("retreat"))].outcome ==
        FinalOutcome::recovered);
  same_machine(*wave, *loaded_wave);
  CHECK(loaded_pick->task_class() == TaskClass::macro);

  // The states run the matrix's own tasks, and the arm goes to the arm part of rest.
  CHECK(loaded_pick->states()[1].task == s->at("reach").task);
  const auto& rest_arm = dynamic_cast<const PosturalTask<TestType>&>(*s->at("arm-to-rest").task);
  CHECK(rest_arm.posture().chains == lib.rest_arm->posture().chains);
  CHECK(rest_arm.posture().joints == lib.rest_arm->posture().joints);
  for (int joint : rest_arm.posture().joints)
    CHECK(rest_arm.posture().position(joint) == lib.rest_arm->posture().position(joint));
  // The matrix records that the machines use the tasks, so they cannot be removed under them.
  CHECK_THROWS_WITH(matrix.edit([](MatrixEdit<TestType>& e) { e.remove(Reference::Kind::task, "grasp"); }),
                    Catch::Contains("pick-and-place") && Catch::Contains("grasp"));
}

TEMPLATE_TEST_CASE("every robots/*.matrix.xml survives load, save, load", "[io][matrix][roundtrip]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  const auto c = context<TestType>();
  int files = 0;
  for (const auto& file : std::filesystem::directory_iterator(io::robots_directory())) {
    const std::string path = file.path().string();
    if (path.size() < 11 || path.substr(path.size() - 11) != ".matrix.xml") continue;
    ++files;
    INFO(path);
    TaskMatrix<TestType> first(m);
    io::load_matrix(first, path, c);
    const std::string text = saved(*first.snapshot());
    CHECK_THAT(text, Catch::StartsWith("<?xml") && Catch::Contains("<task-matrix>") &&
                         Catch::Contains("<conditions>") && Catch::Contains("<tasks>"));
    TaskMatrix<TestType> second(m);
    io::load_matrix_string(second, "saved.matrix.xml", text, c);
    same_matrix(*first.snapshot(), *second.snapshot());
    CHECK(saved(*second.snapshot()) == text);
    // Through a file, too.
    const std::string out = taskmatrix::test::tmp_dir() + "/roundtrip-" + std::string(TestType::name) + "-" +
                            file.path().filename().string();
    io::save_matrix_file(*first.snapshot(), out);
    TaskMatrix<TestType> third(m);
    io::load_matrix(third, out, c);
    same_matrix(*first.snapshot(), *third.snapshot());
  }
  CHECK(files >= 2);
}

TEST_CASE("entries made in C++ are not written, and are listed in a comment", "[io][matrix][roundtrip]") {
  using R = test::Humanoid26;
  const auto& m = test::model<R>();
  TaskMatrix<R> matrix(m);
  io::load_matrix(matrix, robots_file("paper-figure2.matrix.xml"), context<R>());
  matrix.edit([&](MatrixEdit<R>& e) {
    e.add_task(std::make_shared<FacingTask<R>>("face-in-cpp"));
    e.add_condition(chains_free(m, "base"));
  });
  const std::string text = saved(*matrix.snapshot());
  CHECK_THAT(text, Catch::Contains("<!-- Not written (made in C++, without a definition): condition "
                                   "'chains-free(base)', task 'face-in-cpp' -->"));
  CHECK_THAT(text, !Catch::Contains("name=\"face-in-cpp\""));
  TaskMatrix<R> again(m);
  io::load_matrix_string(again, "saved.matrix.xml", text, context<R>());
  CHECK(again.snapshot()->tasks().size() == 5);
}

TEST_CASE("conditions and tasks may be written in any order; composites resolve in dependency order", "[io][matrix]") {
  using R = test::Humanoid26;
  const auto& m = test::model<R>();
  TaskMatrix<R> matrix(m);
  io::load_matrix_string(matrix, "order.matrix.xml", R"(<task-matrix>
  <tasks>
    <macro name="outer" kind="greeting"><state name="g" task="greet" final="true"/><transition from="start" execute="g"/></macro>
    <macro name="greet" tags="social gesture" kind="greeting" preconditions="arm-ready">
      <parameter name="waves" type="float" default="2"/>
      <state name="ready" task="get-ready" wait="2.5"/>
      <state name="wave" task="wave" final="true">
        <wire parameter="duration" from-parameter="waves"/>
        <set parameter="period" value="1"/>
      </state>
      <transition from="start" execute="ready"/>
      <transition from="ready" on="task-complete" execute="wave"/>
    </macro>
    <pcanned name="wave" trajectory-set="wave.xml" kinematic-chain="singlearm" preconditions="ready-to-wave"/>
    <postural name="get-ready" kinematic-chain="singlearm" posture="wave-posture.xml" position-tolerance="0.02"/>
  </tasks>
  <conditions>
    <all name="arm-ready" of="arm-free not-waving"/>
    <not name="not-waving" of="ready-to-wave"/>
    <any name="either" of="ready-to-wave arm-free"/>
    <chains-free name="arm-free" chains="singlearm"/>
    <postural name="ready-to-wave" posture="wave-posture.xml" velocity-tolerance="0.02"/>
  </conditions>
</task-matrix>)",
                         context<R>());
  const auto s = matrix.snapshot();
  REQUIRE(s->tasks().size() == 4);
  const auto order = in_order(*s);
  CHECK(order[0]->task->name() == "outer");  // in the order written, though built last
  CHECK(order[1]->task->name() == "greet");
  CHECK(dynamic_cast<const MacroTask<R>&>(*s->at("outer").task).states()[0].task ==
        s->at("greet").task);  // a macro in a macro
  const auto& greet = s->at("greet");
  CHECK(greet.kind == "greeting");
  CHECK(greet.task->tags() == std::vector<std::string>{"social", "gesture"});
  CHECK(names_of(greet.task->preconditions()) == std::vector<std::string>{"arm-ready"});
  const auto& machine = dynamic_cast<const MacroTask<R>&>(*greet.task);
  CHECK(machine.states()[0].wait == 2.5);
  CHECK(machine.states()[0].task == s->at("get-ready").task);
  CHECK(std::get<double>(*machine.schema().find("waves")->fallback) == 2.0);
  CHECK(std::get<double>(machine.states()[1].wires[1].value) == 1.0);
  CHECK(s->select(TaskQuery().of_kind("greeting").tagged("social")).size() == 1);
  CHECK(s->select(TaskQuery().of_kind("greeting")).size() == 2);  // variants of one kind
  // The composites evaluate as written: at rest, nothing running, the arm is free and not waving.
  WorldState world;
  const ConditionContext<R> rest{m, at<R>("rest.xml"), world};
  CHECK(s->condition("arm-ready")->condition.holds(rest));
  CHECK(s->condition("either")->condition.holds(rest));
  CHECK_FALSE(s->condition("arm-ready")->condition.holds({m, at<R>("wave-posture.xml"), world}));
  CHECK_FALSE(s->condition("arm-ready")
                  ->condition.holds({m, at<R>("rest.xml"), world,
                                     ChainSet::of(m.chains.at("rightarm")) | ChainSet::of(m.chains.at("leftarm"))}));
  CHECK(s->condition("arm-ready")->condition.name() == "arm-ready");
  // Each records what it uses.
  const auto& uses = s->condition("arm-ready")->info.uses;
  REQUIRE(uses.size() == 2);
  CHECK(uses[0].name == "arm-free");
  CHECK(uses[1].name == "not-waving");
}

TEMPLATE_TEST_CASE("a chain this robot lacks is an error on that robot only", "[io][matrix][errors]",
                   TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  TaskMatrix<TestType> matrix(m);
  const auto c = context<TestType>();
  const std::string text =
      "<tasks>\n<acanned name=\"kick\" trajectory-set=\"bow.xml\" kinematic-chain=\"leftleg\"/>\n</tasks>\n";
  if (m.chains.find("leftleg")) {
    io::load_matrix_string(matrix, "legs.matrix.xml", text, c);
    CHECK(matrix.snapshot()->at("kick").task->task_class() == TaskClass::canned_aperiodic);
  } else {
    CHECK_THAT(refused(matrix, c, text, 2, "acanned", "legs.matrix.xml"),
               Catch::Contains("leftleg") && Catch::Contains("use chains this robot has"));
  }
}

TEST_CASE("each kind of error names file, line and element, and changes nothing", "[io][matrix][errors]") {
  using R = test::Humanoid26;
  const auto& m = test::model<R>();
  const auto c = context<R>();
  TaskMatrix<R> matrix(m);
  io::load_matrix(matrix, robots_file("paper-figure2.matrix.xml"), c);
  REQUIRE(matrix.version() == 1);

  SECTION("bad XML") {
    const auto before = matrix.snapshot();
    try {
      io::load_matrix_string(matrix, "broken.matrix.xml", "<tasks>\n<pcanned name=\"w\"\n</tasks>\n", c);
      FAIL("accepted");
    } catch (const LoadError& error) {
      CHECK(error.file() == "broken.matrix.xml");
      CHECK(error.line() >= 2);
      CHECK_THAT(error.what(), Catch::Contains("malformed XML"));
    }
    CHECK(matrix.snapshot() == before);
    CHECK_THROWS_AS(io::load_matrix(matrix, "/nonexistent/x.matrix.xml", c), LoadError);
    CHECK(matrix.snapshot() == before);
  }
  SECTION("unknown element") {
    CHECK_THAT(
        refused(matrix, c, "<tasks>\n<pcanned name=\"a\" trajectory-set=\"wave.xml\"/>\n<juggle name=\"j\"/>\n</tasks>",
                3, "juggle"),
        Catch::Contains("unknown task element") && Catch::Contains("pcanned"));
    CHECK_THAT(refused(matrix, c, "<stuff/>", 1, "stuff"), Catch::Contains("unknown element"));
    CHECK_THAT(refused(matrix, c, "<task-matrix>\n</task-matrix>\n<tasks/>", 1, "task-matrix"),
               Catch::Contains("nothing else at the top level"));
    CHECK_THAT(refused(matrix, c, "<task-matrix>\n<tasks>\n<task-matrix/>\n</tasks>\n</task-matrix>", 3, "task-matrix"),
               Catch::Contains("unknown task element"));
    CHECK_THAT(refused(matrix, c, "<conditions>\n<sometimes name=\"s\"/>\n</conditions>", 2, "sometimes"),
               Catch::Contains("unknown condition element"));
    CHECK_THAT(refused(matrix, c, "<tasks>\n<macro name=\"m\">\n<stat name=\"s\" task=\"wave\"/>\n</macro>\n</tasks>",
                       3, "stat"),
               Catch::Contains("allowed: parameter, state, transition"));
  }
  SECTION("unknown attribute") {
    CHECK_THAT(refused(matrix, c, "<tasks>\n<pcanned name=\"w2\" trajectory-set=\"wave.xml\"\n speed=\"2\"/>\n</tasks>",
                       2, "pcanned"),
               Catch::Contains("unknown attribute 'speed'") && Catch::Contains("kinematic-chain"));
    CHECK_THAT(refused(matrix, c, "<task-matrix version=\"2\">\n</task-matrix>", 1, "task-matrix"),
               Catch::Contains("it takes none"));
    CHECK_THAT(
        refused(matrix, c,
                "<tasks>\n<macro name=\"m\">\n<state name=\"s\" task=\"wave\" final=\"yes\"/>\n</macro>\n</tasks>", 3,
                "state"),
        Catch::Contains("final must be true or false"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<macro name=\"m\">\n<state name=\"s\" task=\"wave\" final=\"true\" "
                       "outcome=\"fine\"/>\n</macro>\n</tasks>",
                       3, "state"),
               Catch::Contains("outcome must be completed, failed or recovered, not 'fine'"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<macro name=\"m\">\n<state name=\"s\" task=\"wave\" final=\"true\"/>\n"
                       "<state name=\"t\" task=\"wave\" outcome=\"recovered\"/>\n</macro>\n</tasks>",
                       4, "state"),
               Catch::Contains("outcome says how a final state ends the machine: add final=\"true\""));
    CHECK_THAT(
        refused(matrix, c, "<tasks>\n<pcanned name=\"w2\" trajectory-set=\"wave.xml\" priority=\"1.5\"/>\n</tasks>", 2,
                "pcanned"),
        Catch::Contains("priority must be a whole number from -1000 to 1000"));
  }
  SECTION("priorities: an entry's default and a state's") {
    io::load_matrix_string(
        matrix, "priorities.matrix.xml",
        "<tasks>\n<pcanned name=\"urgent-wave\" kinematic-chain=\"rightarm\" trajectory-set=\"wave.xml\" "
        "priority=\"7\"/>\n"
        "<macro name=\"careful\" priority=\"2\">\n<state name=\"w\" task=\"urgent-wave\" "
        "final=\"true\" priority=\"9\">\n<set parameter=\"duration\" value=\"2\"/>\n<set parameter=\"period\" "
        "value=\"1\"/>\n</state>\n<transition from=\"start\" on=\"task-complete\" "
        "execute=\"w\"/>\n</macro>\n</tasks>",
        c);
    const auto s = matrix.snapshot();
    CHECK(s->at("urgent-wave").task->priority() == 7);
    CHECK(s->at("wave").task->priority() == 0);
    const auto* careful = dynamic_cast<const MacroTask<R>*>(s->at("careful").task.get());
    REQUIRE(careful);
    CHECK(careful->priority() == 2);
    CHECK(careful->states()[0].priority == std::optional<int>(9));
  }
  SECTION("missing attribute") {
    CHECK_THAT(refused(matrix, c, "<tasks>\n<pcanned name=\"w2\"/>\n</tasks>", 2, "pcanned"),
               Catch::Contains("missing attribute 'trajectory-set'"));
    CHECK_THAT(refused(matrix, c, "<conditions>\n<postural posture=\"rest.xml\"/>\n</conditions>", 2, "postural"),
               Catch::Contains("missing attribute 'name'"));
  }
  SECTION("wrong parameter type or value") {
    CHECK_THAT(
        refused(matrix, c,
                "<tasks>\n<pcanned name=\"w2\" trajectory-set=\"wave.xml\" parameters=\"duration=int\"/>\n</tasks>", 2,
                "pcanned"),
        Catch::Contains("'duration' is declared int but the task takes it as float"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<acanned name=\"b\" trajectory-set=\"bow.xml\" parameters=\"duration=float "
                       "period=float\"/>\n</tasks>",
                       2, "acanned"),
               Catch::Contains("no parameter 'period'") && Catch::Contains("it takes duration=float"));
    CHECK_THAT(
        refused(matrix, c,
                "<tasks>\n<pcanned name=\"w2\" trajectory-set=\"wave.xml\" parameters=\"duration=number\"/>\n</tasks>",
                2, "pcanned"),
        Catch::Contains("unknown parameter type 'number'"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<macro name=\"m\">\n<state name=\"w\" task=\"wave\" final=\"true\">\n<set "
                       "parameter=\"duration\" value=\"2\"/>\n"
                       "<set parameter=\"period\" value=\"fast\"/>\n</state>\n<transition from=\"start\" "
                       "execute=\"w\"/>\n</macro>\n</tasks>",
                       5, "set"),
               Catch::Contains("'fast' is not a valid float"));
    CHECK_THAT(
        refused(matrix, c,
                "<tasks>\n<macro name=\"m\">\n<parameter name=\"n\" type=\"int\" default=\"2.5\"/>\n</macro>\n</tasks>",
                3, "parameter"),
        Catch::Contains("'2.5' is not a valid int"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<macro name=\"m\">\n<state name=\"g\" task=\"grasp\" final=\"true\">\n<set "
                       "parameter=\"colour\" value=\"red\"/>\n"
                       "</state>\n</macro>\n</tasks>",
                       4, "set"),
               Catch::Contains("task 'grasp' has no parameter 'colour'"));
  }
  SECTION("dangling references") {
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<pcanned name=\"w2\" trajectory-set=\"wave.xml\" preconditions=\"ready-to-wave "
                       "no-such\"/>\n</tasks>",
                       2, "pcanned"),
               Catch::Contains("no condition 'no-such'"));
    CHECK_THAT(
        refused(matrix, c, "<conditions>\n\n<postural name=\"p\" posture=\"no-such-posture.xml\"/>\n</conditions>", 3,
                "postural"),
        Catch::Contains("posture 'no-such-posture.xml' cannot be read") && Catch::Contains("add the file to"));
    CHECK_THAT(
        refused(matrix, c, "<tasks>\n<pcanned name=\"w2\" trajectory-set=\"no-such.xml\"/>\n</tasks>", 2, "pcanned"),
        Catch::Contains("trajectory set 'no-such.xml' cannot be read"));
    CHECK_THAT(
        refused(matrix, c,
                "<tasks>\n<macro name=\"m\">\n<state name=\"s\" task=\"juggle\" final=\"true\"/>\n</macro>\n</tasks>",
                3, "state"),
        Catch::Contains("no task 'juggle'"));
    CHECK_THAT(
        refused(matrix, c, "<conditions>\n<all name=\"both\" of=\"ready-to-wave missing\"/>\n</conditions>", 2, "all"),
        Catch::Contains("no condition 'missing'"));
  }
  SECTION("unknown chain") {
    CHECK_THAT(
        refused(matrix, c, "<tasks>\n<postural name=\"p\" kinematic-chain=\"tail\" posture=\"rest.xml\"/>\n</tasks>", 2,
                "postural"),
        Catch::Contains("kinematic-chain") && Catch::Contains("tail"));
    CHECK_THAT(refused(matrix, c, "<conditions>\n<chains-free name=\"f\" chains=\"singlearm wings\"/>\n</conditions>",
                       2, "chains-free"),
               Catch::Contains("wings"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<procedural name=\"r\" library=\"reach.so\" kinematic-chain=\"singlearm\"/>\n</tasks>",
                       2, "procedural"),
               Catch::Contains("makes a task on 'singlearm base?'"));
  }
  SECTION("duplicate names") {
    CHECK_THAT(
        refused(matrix, c, "<tasks>\n<pcanned name=\"wave\" trajectory-set=\"wave.xml\"/>\n</tasks>", 2, "pcanned"),
        Catch::Contains("task 'wave' is already in the matrix") && Catch::Contains("paper-figure2.matrix.xml:9"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<pcanned name=\"w2\" trajectory-set=\"wave.xml\"/>\n\n<acanned name=\"w2\" "
                       "trajectory-set=\"bow.xml\"/>\n</tasks>",
                       4, "acanned"),
               Catch::Contains("defined twice (first at line 2)"));
    CHECK_THAT(
        refused(matrix, c, "<conditions>\n<postural name=\"ready-to-grasp\" posture=\"rest.xml\"/>\n</conditions>", 2,
                "postural"),
        Catch::Contains("condition 'ready-to-grasp' is already in the matrix"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<macro name=\"m\">\n<state name=\"s\" task=\"wave\"/>\n<state name=\"s\" "
                       "task=\"wave\"/>\n</macro>\n</tasks>",
                       4, "state"),
               Catch::Contains("declared twice"));
  }
  SECTION("a guard that does not compile") {
    CHECK_THAT(
        refused(matrix, c,
                "<tasks>\n<macro name=\"m\">\n<state name=\"r\" task=\"ungrasp\" final=\"true\"/>\n<transition "
                "from=\"start\" execute=\"r\"/>\n"
                "<transition from=\"r\" on=\"task-failed\" execute=\"r\" when=\"failures &lt;\"/>\n</macro>\n</tasks>",
                5, "transition"),
        Catch::Contains("guard 'failures <' is not valid"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<macro name=\"m\">\n<state name=\"r\" task=\"ungrasp\" final=\"true\"/>\n<transition "
                       "from=\"start\" execute=\"r\" when=\"speed > 1\"/>\n"
                       "</macro>\n</tasks>",
                       4, "transition"),
               Catch::Contains("speed") && Catch::Contains("guards may use"));
  }
  SECTION("a machine that is wrong otherwise") {
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<macro name=\"m\">\n<state name=\"r\" task=\"ungrasp\"/>\n<transition from=\"start\" "
                       "execute=\"r\"/>\n</macro>\n</tasks>",
                       2, "macro"),
               Catch::Contains("no final state"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<macro name=\"m\">\n<state name=\"g\" task=\"grasp\" final=\"true\"/>\n<transition "
                       "from=\"start\" execute=\"g\"/>\n</macro>\n</tasks>",
                       3, "state"),
               Catch::Contains("needs parameter 'object'"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<macro name=\"m\">\n<state name=\"r\" task=\"ungrasp\" final=\"true\"/>\n<transition "
                       "from=\"start\" execute=\"x\"/>\n</macro>\n</tasks>",
                       4, "transition"),
               Catch::Contains("there is no state 'x'"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<macro name=\"m\">\n<state name=\"g\" task=\"grasp\" final=\"true\">\n<wire "
                       "parameter=\"object\" from-parameter=\"thing\"/>\n"
                       "</state>\n</macro>\n</tasks>",
                       4, "wire"),
               Catch::Contains("'thing' is not a parameter of macro task 'm'"));
  }
  SECTION("cycles") {
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<macro name=\"a\">\n<state name=\"s\" task=\"b\" final=\"true\"/>\n<transition "
                       "from=\"start\" execute=\"s\"/>\n</macro>\n"
                       "<macro name=\"b\">\n<state name=\"s\" task=\"a\" final=\"true\"/>\n<transition from=\"start\" "
                       "execute=\"s\"/>\n</macro>\n</tasks>",
                       7, "state"),
               Catch::Contains("macro tasks contain themselves: a -> b -> a"));
    CHECK_THAT(refused(matrix, c, "<conditions>\n<all name=\"x\" of=\"y\"/>\n<not name=\"y\" of=\"x\"/>\n</conditions>",
                       3, "not"),
               Catch::Contains("conditions refer to themselves: x -> y -> x"));
  }
  SECTION("missing skills and unknown libraries") {
    const auto bare = context<R>(false);
    CHECK_THAT(refused(matrix, bare,
                       "<tasks>\n<postural name=\"p\" kinematic-chain=\"singlearm\" posture=\"rest.xml\" "
                       "posture-chains=\"rightarm\"/>\n</tasks>",
                       2, "postural"),
               Catch::Contains("needs a motion-planning skill") && Catch::Contains("MatrixContext::planner"));
    CHECK_THAT(
        refused(matrix, bare, "<tasks>\n<procedural name=\"g\" library=\"grasp.so\"/>\n</tasks>", 2, "procedural"),
        Catch::Contains("needs a grasping skill"));
    CHECK_THAT(refused(matrix, c, "<tasks>\n<procedural name=\"j\" library=\"juggle.so\"/>\n</tasks>", 2, "procedural"),
               Catch::Contains("'juggle.so' is not built in") && Catch::Contains("reach.so"));
    CHECK_THAT(refused(matrix, c,
                       "<tasks>\n<procedural name=\"g\" library=\"grasp.so\" "
                       "procedural-parameters=\"posture=rest.xml\"/>\n</tasks>",
                       2, "procedural"),
               Catch::Contains("must cover a single hand chain"));
    CHECK_THAT(
        refused(matrix, c,
                "<tasks>\n<procedural name=\"g\" library=\"grasp.so\" procedural-parameters=\"force=3\"/>\n</tasks>", 2,
                "procedural"),
        Catch::Contains("no procedural parameter 'force'") && Catch::Contains("it takes posture"));
  }
}

TEST_CASE("a fragment added online adds its task; a bad fragment changes nothing", "[io][matrix][online]") {
  using R = test::Humanoid26;
  const auto& m = test::model<R>();
  const auto c = context<R>();
  TaskMatrix<R> matrix(m);
  io::load_matrix(matrix, robots_file("paper-figure2.matrix.xml"), c);
  const auto before = matrix.snapshot();
  // A reader holding the old version keeps it.
  io::load_matrix_string(matrix, "greeting.matrix.xml", R"(<tasks>
  <acanned name="bow" trajectory-set="bow.xml" parameters="duration=float" tags="social"/>
  <macro name="greet">
    <state name="ready" task="get-ready-to-wave"/>
    <state name="wave" task="wave" final="true"><set parameter="duration" value="3"/><set parameter="period" value="1"/></state>
    <transition from="start" execute="ready"/>
    <transition from="ready" on="task-complete" execute="wave"/>
  </macro>
</tasks>)",
                         c);
  const auto after = matrix.snapshot();
  CHECK(after->version() == before->version() + 1);
  CHECK(after->tasks().size() == before->tasks().size() + 2);
  CHECK(before->tasks().size() == 5);
  REQUIRE(after->task("bow"));
  CHECK(after->task("bow")->info.origin.file == "greeting.matrix.xml");
  CHECK(after->task("bow")->info.origin.line == 2);
  const auto& greet = dynamic_cast<const MacroTask<R>&>(*after->at("greet").task);
  CHECK(greet.states()[1].task == after->at("wave").task);  // the task already in the matrix
  CHECK(after->posture("wave-posture.xml")->posture ==
        before->posture("wave-posture.xml")->posture);  // shared, not read again
  REQUIRE(after->motion("bow.xml"));

  // A bad fragment: its first task is fine, its second is not; neither is added.
  const std::string bad =
      "<tasks>\n<acanned name=\"bow-again\" trajectory-set=\"bow.xml\"/>\n<postural name=\"x\" "
      "kinematic-chain=\"singlearm\"/>\n</tasks>";
  CHECK_THAT(refused(matrix, c, bad, 3, "postural"), Catch::Contains("missing attribute 'posture'"));
  CHECK_FALSE(matrix.snapshot()->task("bow-again"));
  CHECK(matrix.snapshot() == after);
}

TEST_CASE("a library that is not built in is loaded as a plugin, relative to the matrix file", "[io][matrix][plugin]") {
  using R = test::Humanoid26;
  const auto& m = test::model<R>();
  const auto c = context<R>();
  TaskMatrix<R> matrix(m);
  const std::filesystem::path plugin(TASKMATRIX_FACING_PLUGIN);
  const std::string fragment = plugin.parent_path().string() + "/plugin.matrix.xml";
  io::load_matrix_string(matrix, fragment,
                         "<tasks>\n<procedural name=\"facing\" library=\"" + plugin.filename().string() +
                             "\" kinematic-chain=\"base\" parameters=\"person=person\"/>\n"
                             "<procedural name=\"turn-to\" task=\"facing\" library=\"" +
                             plugin.string() + "\" tags=\"social\"/>\n</tasks>",
                         c);
  const auto s = matrix.snapshot();
  REQUIRE(s->task("facing"));
  CHECK(dynamic_cast<const PluginTask<R>*>(s->at("facing").task.get()));
  CHECK(s->at("facing").task->chains() == "base");
  const auto& turn = *s->at("turn-to").task;
  CHECK(turn.name() == "turn-to");
  CHECK(turn.task_class() == TaskClass::procedural);
  CHECK(turn.schema().find("person"));
  CHECK(turn.tags() == std::vector<std::string>{"social"});
  // It runs like the plugin's own task.
  KinematicSimulator<R> sim(m, 0.005);
  WorldState world;
  world.people.push_back({"alice", Eigen::Vector3d(-1, 1, 1.7)});  // behind and to the left
  Parameters p;
  p.set("person", std::string("alice"));
  p.set("duration", 6.0);
  const auto result = run_task(turn, sim, world, p, 10.0);
  INFO(result.reason);
  CHECK(result.completed());
  CHECK(result.sent(MessageKind::goal_achieved));
  CHECK_THAT(refused(matrix, c, "<tasks>\n<procedural name=\"juggle\" library=\"" + plugin.string() + "\"/>\n</tasks>",
                     2, "procedural"),
             Catch::Contains("has no task 'juggle'") && Catch::Contains("task=\""));
}
