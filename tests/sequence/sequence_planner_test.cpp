// The sequence planner (include/taskmatrix/sequence/): effects declared in matrix files and in C++,
// the effects a postural task implies, plans from goals over robots/demos.matrix.xml (wave from
// rest runs get-ready-to-wave first, and the plan runs to completion in the simulator), a goal no
// task can reach refused with the condition named, and the plan written as a `<macro>` that loads
// back to the same machine.
#include "../exec/rig.hpp"
#include "../exec/scripted_task.hpp"
#include "../load_error.hpp"
#include "../test_robots.hpp"

#include <taskmatrix/collision/grasp_skill.hpp>
#include <taskmatrix/io/builtin_procedures.hpp>
#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/io/matrix_writer.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/sequence/sequence_planner.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <sstream>

using namespace taskmatrix;
using R = test::Humanoid26;

namespace {

// The demos' matrix on humanoid26, with the real planning and grasp skills and the built-in procedures.
io::MatrixContext<R> context() {
  static const auto planner =
      std::make_shared<planning::PlanningSkill<R>>(test::model<R>(), installed_robot("humanoid26"));
  static const auto grasping =
      std::make_shared<collision::GraspSkill<R>>(test::model<R>(), installed_robot("humanoid26"));
  io::MatrixContext<R> c(test::model<R>(), installed_robot("humanoid26"));
  c.planner = planner;
  c.grasping = grasping;
  io::add_builtin_procedures(c);
  return c;
}

TaskMatrix<R>& demos() {
  static TaskMatrix<R> matrix(test::model<R>());
  if (matrix.version() == 0) io::load_matrix(matrix, io::robots_directory() + "/demos.matrix.xml", context());
  return matrix;
}

RobotState<R> at(const std::string& posture_file) {
  RobotState<R> state(test::model<R>());
  state.position = test::posture_vector<R>("rest.xml");
  test::posture<R>(posture_file).apply_to(state.position);
  return state;
}

Parameters wave_parameters() {
  Parameters p;
  p.set("duration", 1.0);
  p.set("period", 1.0);
  return p;
}

}  // namespace

TEST_CASE("a postural task makes its posture's condition true, and moving those joints elsewhere makes it false",
          "[sequence]") {
  const auto snapshot = demos().snapshot();
  const auto& m = test::model<R>();
  const auto& ready = snapshot->condition("ready-to-wave")->condition;
  CHECK(sequence::effect_on(m, *snapshot->at("get-ready-to-wave").task, ready) == sequence::Change::makes_true);
  CHECK(sequence::effect_on(m, *snapshot->at("arm-to-rest").task, ready) == sequence::Change::makes_false);
  CHECK(sequence::effect_on(m, *snapshot->at("wave").task, ready) == sequence::Change::makes_false);
  CHECK(sequence::effect_on(m, *snapshot->at("facing").task, ready) == sequence::Change::none);  // the base only
}

TEST_CASE("wave from rest: the plan gets ready to wave first, and runs to completion", "[sequence]") {
  const auto snapshot = demos().snapshot();
  const RobotState<R> rest = at("rest.xml");
  const WorldState world;
  const ConditionContext<R> now{test::model<R>(), rest, world};
  const auto wave = snapshot->at("wave").task;
  REQUIRE_FALSE(snapshot->can_start(snapshot->at("wave"), rest, world).can_start);

  const auto plan = sequence::plan(*snapshot, now, sequence::Goal<R>::run(wave, wave_parameters()), "wave-from-rest");
  INFO(plan.reason);
  REQUIRE(plan);
  CHECK(plan.describe() == "get-ready-to-wave -> wave");
  REQUIRE(plan.macro);
  CHECK(plan.macro->name() == "wave-from-rest");
  REQUIRE(plan.macro->states().size() == 2);
  CHECK(plan.macro->states()[1].final);

  // The plan runs: the arm gets to the wave posture, waves for its second, and the machine completes.
  test::Rig<R> rig(0.005);
  const auto admission = rig.manager.request(plan.macro);
  REQUIRE(admission);
  REQUIRE(rig.run_until([&] { return ended(rig.manager.status(admission.id)); }, 6000));
  INFO(rig.manager.reason(admission.id));
  CHECK(rig.manager.status(admission.id) == TaskStatus::completed);
  bool waved = false;
  rig.manager.log().for_each([&](const LogEntry& e) {
    waved =
        waved || (e.name == "wave-from-rest/wave" && e.event == LogEvent::ended && e.status == TaskStatus::completed);
  });
  CHECK(waved);
}

TEST_CASE("a goal that holds needs no step; a goal reached by one task needs that one", "[sequence]") {
  const auto snapshot = demos().snapshot();
  const WorldState world;
  const auto& ready = snapshot->condition("ready-to-wave")->condition;
  const RobotState<R> waving = at("wave-posture.xml");
  const auto already = sequence::plan(*snapshot, {test::model<R>(), waving, world}, sequence::Goal<R>::holds(ready));
  REQUIRE(already);
  CHECK(already.steps.empty());
  CHECK_FALSE(already.macro);
  CHECK_THAT(already.reason, Catch::Contains("holds already"));

  // From the wave posture, "not ready to wave" is one postural task that moves the arm away.
  const auto away =
      sequence::plan(*snapshot, {test::model<R>(), waving, world}, sequence::Goal<R>::holds(ready, false));
  REQUIRE(away);
  REQUIRE(away.steps.size() == 1);
  CHECK(away.steps[0]->name() != "get-ready-to-wave");
  CHECK(sequence::effect_on(test::model<R>(), *away.steps[0], ready) == sequence::Change::makes_false);
}

TEST_CASE("a goal no task can reach is refused naming the condition and why it is false now", "[sequence]") {
  TaskMatrix<R> matrix(test::model<R>());
  io::load_matrix(matrix, io::robots_directory() + "/demos.matrix.xml", context());
  io::load_matrix_string(matrix, "bow.matrix.xml", R"(<task-matrix><conditions>
      <postural name="bowed" posture="bow.xml"/>
    </conditions><tasks>
      <pcanned name="bowing-wave" kinematic-chain="singlearm" trajectory-set="wave.xml"
               parameters="duration=float period=float" preconditions="bowed"/>
    </tasks></task-matrix>)",
                         context());
  const RobotState<R> rest = at("rest.xml");
  const WorldState world;
  const auto plan_now = [&] {
    const auto snapshot = matrix.snapshot();
    return sequence::plan(*snapshot, {test::model<R>(), rest, world},
                          sequence::Goal<R>::run(snapshot->at("bowing-wave").task, wave_parameters()));
  };
  const auto plan = plan_now();
  CHECK_FALSE(plan);
  CHECK_FALSE(plan.macro);
  CHECK_THAT(plan.reason,
             Catch::Contains("no task makes condition 'bowed' true") && Catch::Contains("false now: 'bowed': joint"));
  // A postural task to the bow added online, and the same goal plans.
  io::load_matrix_string(
      matrix, "bow-down.matrix.xml",
      R"(<tasks><postural name="bow-down" kinematic-chain="rightleg leftleg head" posture="bow.xml"/></tasks>)",
      context());
  const auto again = plan_now();
  INFO(again.reason);
  CHECK(again.describe() == "bow-down -> bowing-wave");
}

TEST_CASE("effects declared in C++ plan a task that no posture explains", "[sequence]") {
  const auto& m = test::model<R>();
  auto lights = std::make_shared<std::atomic<bool>>(false);
  const auto lit = make_condition<R>("lights-on", [lights](const ConditionContext<R>&) { return lights->load(); });
  auto switch_on = test::scripted<R>("switch-on", "head");
  switch_on->effect(lit);
  auto look = test::scripted<R>("look-around", "head");
  look->require(lit);
  TaskMatrix<R> matrix(m);
  matrix.edit([&](MatrixEdit<R>& edit) {
    edit.add_condition(lit);
    edit.put_task(switch_on);
    edit.put_task(look);
  });
  const auto snapshot = matrix.snapshot();
  const RobotState<R> rest = at("rest.xml");
  const WorldState world;
  const auto plan = sequence::plan(*snapshot, {m, rest, world}, sequence::Goal<R>::run(look));
  INFO(plan.reason);
  REQUIRE(plan);
  CHECK(plan.describe() == "switch-on -> look-around");

  // With the step bound at zero tasks, the same goal is out of reach, and the reason says so.
  const auto bounded = sequence::plan(*snapshot, {m, rest, world}, sequence::Goal<R>::run(look), "plan", {0, 1000});
  CHECK_FALSE(bounded);
  CHECK_THAT(bounded.reason, Catch::Contains("no sequence of at most 0 tasks"));
}

TEST_CASE("steps on chains apart and conditions apart run at once; the goal's task waits for both", "[sequence]") {
  const auto& m = test::model<R>();
  auto left_flag = std::make_shared<std::atomic<bool>>(false), right_flag = std::make_shared<std::atomic<bool>>(false);
  const auto left_up =
      make_condition<R>("left-up", [left_flag](const ConditionContext<R>&) { return left_flag->load(); });
  const auto right_up =
      make_condition<R>("right-up", [right_flag](const ConditionContext<R>&) { return right_flag->load(); });
  auto raise_left = test::scripted<R>("raise-left", "leftarm");
  raise_left->effect(left_up);
  auto raise_right = test::scripted<R>("raise-right", "rightarm");
  raise_right->effect(right_up);
  auto cheer = test::scripted<R>("cheer", "head");
  cheer->require(left_up);
  cheer->require(right_up);
  TaskMatrix<R> matrix(m);
  matrix.edit([&](MatrixEdit<R>& edit) {
    edit.add_condition(left_up);
    edit.add_condition(right_up);
    for (const auto& task : {raise_left, raise_right, cheer}) edit.put_task(task);
  });
  const RobotState<R> rest = at("rest.xml");
  const WorldState world;
  const auto plan = sequence::plan(*matrix.snapshot(), {m, rest, world}, sequence::Goal<R>::run(cheer), "both-arms");
  INFO(plan.reason);
  REQUIRE(plan);
  REQUIRE(plan.steps.size() == 3);
  CHECK(plan.steps[2]->name() == "cheer");
  REQUIRE(plan.after.size() == 3);
  CHECK(plan.after[0].empty());  // both raises start with the machine
  CHECK(plan.after[1].empty());
  CHECK(plan.after[2] == std::vector<int>{0, 1});  // cheer once both are done
  const std::string first = plan.steps[0]->name(), second = plan.steps[1]->name();
  CHECK(plan.describe() == first + " + " + second + " -> cheer");
  // The machine: the second raise's completion starts cheer when the first is done, and so on.
  bool guarded = false;
  for (const auto& t : plan.macro->transitions()) guarded = guarded || t.guard.find("_done > 0") != std::string::npos;
  CHECK(guarded);

  // It runs: both arms rise in the same tick, cheer is admitted after both have ended.
  left_flag->store(true);
  right_flag->store(true);
  test::Rig<R> rig(0.005);
  const auto admission = rig.manager.request(plan.macro);
  REQUIRE(admission);
  REQUIRE(rig.run_until([&] { return ended(rig.manager.status(admission.id)); }, 2000));
  INFO(rig.manager.reason(admission.id));
  CHECK(rig.manager.status(admission.id) == TaskStatus::completed);
  std::map<std::string, double> admitted, finished;
  rig.manager.log().for_each([&](const LogEntry& e) {
    if (e.event == LogEvent::admitted) admitted.emplace(e.name.str(), e.time);
    if (e.event == LogEvent::ended) finished.emplace(e.name.str(), e.time);
  });
  REQUIRE(admitted.count("both-arms/raise-left"));
  REQUIRE(admitted.count("both-arms/raise-right"));
  REQUIRE(admitted.count("both-arms/cheer"));
  CHECK(admitted["both-arms/raise-left"] == admitted["both-arms/raise-right"]);
  CHECK(admitted["both-arms/cheer"] >= std::max(finished["both-arms/raise-left"], finished["both-arms/raise-right"]));

  // Two steps that may claim the same arm (an abstract chain counts as each arm it may be) keep
  // their order.
  auto raise_any = test::scripted<R>("raise-any", "singlearm");
  raise_any->effect(left_up);
  matrix.edit([&](MatrixEdit<R>& edit) {
    edit.remove(Reference::Kind::task, "raise-left");
    edit.put_task(raise_any);
  });
  left_flag->store(false);
  right_flag->store(false);
  const auto shared = sequence::plan(*matrix.snapshot(), {m, rest, world}, sequence::Goal<R>::run(cheer));
  INFO(shared.reason);
  REQUIRE(shared);
  REQUIRE(shared.after.size() == 3);
  CHECK(shared.after[0].empty());
  CHECK(shared.after[1] == std::vector<int>{0});
  CHECK(shared.after[2] == std::vector<int>{1});  // after 0 through 1: not listed again
  CHECK_THAT(shared.describe(), Catch::EndsWith(" -> cheer") && !Catch::Contains(" + "));
}

TEST_CASE("<effect> in a matrix file: loaded, refused with the line when wrong, written back", "[sequence][io]") {
  TaskMatrix<R> matrix(test::model<R>());
  const auto c = context();
  io::load_matrix_string(matrix, "effects.matrix.xml", R"(<task-matrix>
  <conditions>
    <postural name="ready-to-wave" posture="wave-posture.xml"/>
  </conditions>
  <tasks>
    <procedural name="look" library="facing.so" kinematic-chain="base">
      <effect condition="ready-to-wave" value="false"/>
    </procedural>
  </tasks>
</task-matrix>)",
                         c);
  const auto snapshot = matrix.snapshot();
  const auto& effects = snapshot->at("look").task->effects();
  REQUIRE(effects.size() == 1);
  CHECK(effects[0].condition.name() == "ready-to-wave");
  CHECK_FALSE(effects[0].value);
  // Declared beats implied: facing moves only the base, but says it spoils the wave posture.
  CHECK(sequence::effect_on(test::model<R>(), *snapshot->at("look").task, effects[0].condition) ==
        sequence::Change::makes_false);
  std::ostringstream saved;
  io::save_matrix(*snapshot, saved);
  CHECK_THAT(saved.str(), Catch::Contains("<effect condition=\"ready-to-wave\" value=\"false\""));
  // The condition an effect names cannot be removed while the task uses it.
  CHECK_THROWS_WITH(matrix.edit([](MatrixEdit<R>& edit) { edit.remove(Reference::Kind::condition, "ready-to-wave"); }),
                    Catch::Contains("look"));

  const auto version = matrix.version();
  auto refused = [&](const std::string& effect) {
    return test::load_error([&] {
      io::load_matrix_string(matrix, "bad.matrix.xml",
                             "<tasks>\n<procedural name=\"peek\" library=\"facing.so\" kinematic-chain=\"base\">\n" +
                                 effect + "\n</procedural>\n</tasks>\n",
                             c);
    });
  };
  const auto unknown = refused("<effect condition=\"sunny\"/>");
  CHECK(unknown.line() == 3);
  CHECK_THAT(unknown.what(), Catch::Contains("no condition 'sunny'"));
  const auto value = refused("<effect condition=\"ready-to-wave\" value=\"maybe\"/>");
  CHECK(value.line() == 3);
  CHECK_THAT(value.what(), Catch::Contains("neither true nor false"));
  const auto stray = refused("<effect condition=\"ready-to-wave\" when=\"now\"/>");
  CHECK(stray.line() == 3);
  CHECK_THAT(refused("<effect/>").what(), Catch::Contains("missing attribute 'condition'"));
  CHECK(matrix.version() == version);  // every refused load left the matrix as it was
}

TEST_CASE("a plan written as <macro> loads back to the same machine", "[sequence][io]") {
  TaskMatrix<R> matrix(test::model<R>());
  io::load_matrix(matrix, io::robots_directory() + "/demos.matrix.xml", context());
  const auto snapshot = matrix.snapshot();
  const RobotState<R> rest = at("rest.xml");
  const WorldState world;
  const auto plan =
      sequence::plan(*snapshot, {test::model<R>(), rest, world},
                     sequence::Goal<R>::run(snapshot->at("wave").task, wave_parameters()), "planned-wave");
  REQUIRE(plan);
  REQUIRE(plan.definition);
  const std::string xml = io::definition_xml(*plan.definition);
  CHECK_THAT(xml, Catch::Contains("<macro name=\"planned-wave\"") &&
                      Catch::Contains("<set parameter=\"duration\" value=\"1\"") &&
                      Catch::Contains("<transition from=\"start\" on=\"task-complete\" execute=\"get-ready-to-wave\""));
  io::load_matrix_string(matrix, "plan.matrix.xml", "<tasks>" + xml + "</tasks>", context());
  const auto* loaded = dynamic_cast<const MacroTask<R>*>(matrix.snapshot()->at("planned-wave").task.get());
  REQUIRE(loaded);
  REQUIRE(loaded->states().size() == plan.macro->states().size());
  for (std::size_t s = 0; s < loaded->states().size(); ++s) {
    CHECK(loaded->states()[s].name == plan.macro->states()[s].name);
    CHECK(loaded->states()[s].task->name() == plan.macro->states()[s].task->name());
    CHECK(loaded->states()[s].final == plan.macro->states()[s].final);
    CHECK(loaded->states()[s].wires.size() == plan.macro->states()[s].wires.size());
  }
  REQUIRE(loaded->transitions().size() == plan.macro->transitions().size());
  for (std::size_t t = 0; t < loaded->transitions().size(); ++t) {
    CHECK(loaded->transitions()[t].from == plan.macro->transitions()[t].from);
    CHECK(loaded->transitions()[t].target == plan.macro->transitions()[t].target);
  }
  CHECK(loaded->chains() == plan.macro->chains());
}
