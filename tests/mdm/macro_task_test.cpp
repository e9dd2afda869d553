// Macro tasks (Message-Driven Machines) under the execution manager: concurrent states, execute
// and terminate transitions, muParser guards, parameter wiring, caught and uncaught failures,
// machines nested in machines, and the builder's errors.
// The allocation check of C++ guards counts with tests/exec/counting_allocator.cpp, linked in.
#include "../exec/counting_allocator.hpp"
#include "../exec/rig.hpp"
#include "../exec/scripted_task.hpp"

#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/runtime_robot.hpp>
#include <taskmatrix/task/run_task.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <tuple>

using namespace taskmatrix;
using R = test::Humanoid26;
using test::params;
using test::Rig;
using test::scripted;

namespace {
// What building (or making) a machine with `make` refuses with, or "(no error)".
template <class Make>
std::string error_of(Make&& make) {
  try {
    make();
  } catch (const ModelError& e) {
    return std::string(e.what());
  }
  return std::string("(no error)");
}
// The status of the last run of state `state` (`machine/state` in the log).
TaskStatus ended_as(const ExecutionLog& log, const std::string& name) {
  TaskStatus status = TaskStatus::unknown;
  log.for_each([&](const LogEntry& e) {
    if (e.event == LogEvent::ended && e.name == name) status = e.status;
  });
  return status;
}
double admitted_at(const ExecutionLog& log, const std::string& name) {
  double time = -1;
  log.for_each([&](const LogEntry& e) {
    if (e.event == LogEvent::admitted && e.name == name && time < 0) time = e.time;
  });
  return time;
}
}  // namespace

TEST_CASE("states run concurrently; goal-achieved starts one while another runs; terminate stops it", "[mdm]") {
  Rig<R> rig;
  // Facing-and-waving in miniature: `face` is recurrent; its goal-achieved starts `ready`, whose
  // completion starts `wave`; when the wave completes, `face` is terminated and the machine ends.
  auto machine = MacroBuilder<R>("face-and-wave")
                     .state("face", scripted<R>("facing", "base"))
                     .set("ticks", 0L)
                     .set("goal-at", 10L)
                     .state("ready", scripted<R>("get-ready", "rightarm"))
                     .set("ticks", 20L)
                     .state("wave", scripted<R>("wave", "rightarm"))
                     .set("ticks", 30L)
                     .final()
                     .on_start()
                     .execute("face")
                     .on("face", "goal-achieved")
                     .execute("ready")
                     .on("ready", "task-complete")
                     .execute("wave")
                     .on("wave", "task-complete")
                     .terminate("face")
                     .build();
  CHECK(machine->chains() == "base rightarm");
  const auto a = rig.manager.request(machine);
  REQUIRE(a);
  CHECK(a.granted == (ChainSet::of(rig.chain("base")) | ChainSet::of(rig.chain("rightarm"))));
  // While it runs, the base and the arm are each held by one state, never by an outside task.
  CHECK_FALSE(rig.manager.request(scripted<R>("intruder", "base")));
  REQUIRE(rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 500));
  CHECK(rig.manager.status(a.id) == TaskStatus::completed);
  const auto& log = rig.manager.log();
  CHECK(ended_as(log, "face-and-wave/face") == TaskStatus::force_quit);
  CHECK(ended_as(log, "face-and-wave/ready") == TaskStatus::completed);
  CHECK(ended_as(log, "face-and-wave/wave") == TaskStatus::completed);
  // Ready started on the face's goal-achieved, while the face ran on.
  CHECK(admitted_at(log, "face-and-wave/ready") > admitted_at(log, "face-and-wave/face"));
  CHECK(rig.manager.chains_in_use().empty());
}

TEST_CASE("guards read the world and the machine's parameters", "[mdm][guard]") {
  Rig<R> rig;
  auto build = [] {
    return MacroBuilder<R>("choose")
        .parameter("speed", ParameterType::floating, ParameterValue(1.0))
        .state("let-go", scripted<R>("release", "singlehand"))
        .final()
        .state("slow", scripted<R>("slow", "head"))
        .final()
        .state("fast", scripted<R>("fast", "head"))
        .final()
        .on_start()
        .execute("let-go")
        .when("holding > 0")
        .on_start()
        .execute("slow")
        .when("holding == 0 && speed <= 1")
        .on_start()
        .execute("fast")
        .when("not(holding) && speed > 1")
        .build();
  };
  auto machine = build();
  SECTION("nothing held, slow") {
    const auto a = rig.manager.request(machine);
    rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 100);
    CHECK(ended_as(rig.manager.log(), "choose/slow") == TaskStatus::completed);
    CHECK(ended_as(rig.manager.log(), "choose/fast") == TaskStatus::unknown);
  }
  SECTION("nothing held, fast") {
    const auto a = rig.manager.request(machine, params({{"speed", 2.5}}));
    rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 100);
    CHECK(ended_as(rig.manager.log(), "choose/fast") == TaskStatus::completed);
  }
  SECTION("something in the right hand: release first") {
    rig.world.objects.push_back({"cup", Eigen::Isometry3d::Identity(), Shape::sphere(0.03), rig.chain("righthand")});
    const auto a = rig.manager.request(machine);
    rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 100);
    CHECK(ended_as(rig.manager.log(), "choose/let-go") == TaskStatus::completed);
    CHECK(ended_as(rig.manager.log(), "choose/slow") == TaskStatus::unknown);
  }
}

TEST_CASE("guards read whether a state runs and how often it completed", "[mdm][guard]") {
  Rig<R> rig;
  // `again` runs three times, then `last` ends the machine.
  auto machine = MacroBuilder<R>("loop")
                     .state("again", scripted<R>("again", "head"))
                     .set("ticks", 2L)
                     .state("last", scripted<R>("last", "head"))
                     .final()
                     .on_start()
                     .execute("again")
                     .on("again", "task-complete")
                     .execute("again")
                     .when("again_done < 3 && not(again_active)")
                     .on("again", "task-complete")
                     .execute("last")
                     .when("again_done == 3")
                     .build();
  const auto a = rig.manager.request(machine);
  rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 100);
  CHECK(rig.manager.status(a.id) == TaskStatus::completed);
  int runs = 0;
  rig.manager.log().for_each(
      [&](const LogEntry& e) { runs += e.event == LogEvent::ended && e.name == "loop/again" ? 1 : 0; });
  CHECK(runs == 3);
}

TEST_CASE("parameters are wired from the machine and from finished states' outputs", "[mdm][wiring]") {
  Rig<R> rig;
  auto machine = MacroBuilder<R>("chain")
                     .parameter("start-value", ParameterType::floating)
                     .parameter("thing", ParameterType::object)
                     .state("first", scripted<R>("first", "head"))
                     .wire("value", from_parameter("start-value"))
                     .wire("object", from_parameter("thing"))
                     .state("second", scripted<R>("second", "head"))
                     .wire("value", from_output("first", "value"))
                     .wire("object", from_output("first", "object"))
                     .final()
                     .on_start()
                     .execute("first")
                     .on("first", "task-complete")
                     .execute("second")
                     .build();
  const auto a = rig.manager.request(machine, params({{"start-value", 40.0}, {"thing", std::string("cup")}}));
  REQUIRE(a);
  rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 100);
  REQUIRE(rig.manager.status(a.id) == TaskStatus::completed);
  // first: 40 + 1; second: 41 + 1; the machine's outputs are its states'.
  CHECK(rig.manager.outputs(a.id).number("value") == 42.0);
  CHECK(rig.manager.outputs(a.id).get<std::string>("object") == "cup");
  // A required machine parameter missing is refused at the door.
  CHECK_THAT(rig.manager.request(machine).reason, Catch::Contains("needs parameter 'start-value'"));
}

TEST_CASE("a caught task-failed runs the recovery path; an uncaught one fails the machine and frees everything",
          "[mdm][failure]") {
  Rig<R> rig;
  SECTION("caught") {
    auto machine = MacroBuilder<R>("pick")
                       .state("grasp", scripted<R>("grasp", "singlehand"))
                       .set("fail", true)
                       .state("recover", scripted<R>("release", "singlehand"))
                       .final()
                       .state("done", scripted<R>("done", "singlehand"))
                       .final()
                       .on_start()
                       .execute("grasp")
                       .on("grasp", "task-failed")
                       .execute("recover")
                       .when("failures == 1")
                       .on("grasp", "task-complete")
                       .execute("done")
                       .build();
    const auto a = rig.manager.request(machine);
    rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 100);
    CHECK(rig.manager.status(a.id) == TaskStatus::completed);
    CHECK(ended_as(rig.manager.log(), "pick/grasp") == TaskStatus::failed);
    CHECK(ended_as(rig.manager.log(), "pick/recover") == TaskStatus::completed);
  }
  SECTION("uncaught, with another state running") {
    auto machine = MacroBuilder<R>("pick")
                       .state("look", scripted<R>("look", "head"))
                       .set("ticks", 0L)
                       .state("grasp", scripted<R>("grasp", "singlehand"))
                       .set("fail", true)
                       .final()
                       .on_start()
                       .execute("look")
                       .on_start()
                       .execute("grasp")
                       .build();
    const auto a = rig.manager.request(machine);
    rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 100);
    CHECK(rig.manager.status(a.id) == TaskStatus::failed);
    CHECK_THAT(rig.manager.reason(a.id), Catch::Contains("'grasp' failed") && Catch::Contains("scripted failure"));
    CHECK(ended_as(rig.manager.log(), "pick/look") == TaskStatus::force_quit);
    CHECK(rig.manager.chains_in_use().empty());
    for (ChainId c = 0; c < test::model<R>().chains.size(); ++c) CHECK(rig.manager.holder(c) == 0);
  }
  SECTION("force-quit from outside ends the machine and its states") {
    auto machine = MacroBuilder<R>("forever")
                       .state("look", scripted<R>("look", "head"))
                       .set("ticks", 0L)
                       .final()
                       .on_start()
                       .execute("look")
                       .build();
    const auto a = rig.manager.request(machine);
    rig.run(3);
    REQUIRE(rig.manager.force_quit(a.id));
    rig.run(1);
    CHECK(rig.manager.status(a.id) == TaskStatus::force_quit);
    CHECK(ended_as(rig.manager.log(), "forever/look") == TaskStatus::force_quit);
    CHECK(rig.manager.chains_in_use().empty());
  }
  SECTION("a state the machine cannot start is a failure of that state") {
    auto machine = MacroBuilder<R>("greedy")
                       .chains("head")
                       .state("walk", scripted<R>("walk", "base"))
                       .final()
                       .on_start()
                       .execute("walk")
                       .build();
    const auto a = rig.manager.request(machine);
    rig.run(2);
    CHECK(rig.manager.status(a.id) == TaskStatus::failed);
    CHECK_THAT(rig.manager.reason(a.id), Catch::Contains("outside its macro task's 'head'"));
  }
}

TEST_CASE("final states carry an outcome: completed, recovered (naming the failure) or failed", "[mdm][outcome]") {
  Rig<R> rig;
  // grasp fails when asked to; its recovery path ends at `retreat`, whose outcome is `how`.
  auto pick = [](FinalOutcome how) {
    return MacroBuilder<R>("pick")
        .parameter("fail", ParameterType::boolean, ParameterValue(false))
        .state("grasp", scripted<R>("grasp", "singlehand"))
        .wire("fail", from_parameter("fail"))
        .state("place", scripted<R>("place", "singlehand"))
        .final()
        .state("retreat", scripted<R>("retreat", "singlehand"))
        .final(how)
        .on_start()
        .execute("grasp")
        .on("grasp", "task-complete")
        .execute("place")
        .on("grasp", "task-failed")
        .execute("retreat")
        .build();
  };
  auto run = [&](const std::shared_ptr<const MacroTask<R>>& machine, bool fail) {
    const auto a = rig.manager.request(machine, params({{"fail", fail}}));
    REQUIRE(a);
    REQUIRE(rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 200));
    return a.id;
  };
  SECTION("the normal path completes, whatever the recovery state's outcome") {
    const TaskId id = run(pick(FinalOutcome::recovered), false);
    CHECK(rig.manager.status(id) == TaskStatus::completed);
    CHECK(rig.manager.reason(id).empty());
  }
  SECTION("a recovery path ends recovered, not completed, and says what it recovered from") {
    const TaskId id = run(pick(FinalOutcome::recovered), true);
    CHECK(rig.manager.status(id) == TaskStatus::recovered);
    CHECK_THAT(rig.manager.reason(id), Catch::StartsWith("recovered at 'retreat' from: state 'grasp' failed: ") &&
                                           Catch::Contains("scripted failure"));
    CHECK(ended_as(rig.manager.log(), "pick/retreat") == TaskStatus::completed);
    const LogEntry* end = nullptr;
    rig.manager.log().for_each([&](const LogEntry& e) {
      if (e.event == LogEvent::ended && e.name == "pick") end = &e;
    });
    REQUIRE(end);
    CHECK(end->status == TaskStatus::recovered);
    CHECK(std::string(status_name(end->status)) == "recovered");
    CHECK(end->detail.view() == rig.manager.reason(id));
  }
  SECTION("a final state marked failed ends the machine failed, after the failure it caught") {
    const TaskId id = run(pick(FinalOutcome::failed), true);
    CHECK(rig.manager.status(id) == TaskStatus::failed);
    CHECK_THAT(rig.manager.reason(id),
               Catch::StartsWith("final state 'retreat' ends the machine failed after: state 'grasp' failed"));
  }
  SECTION("a machine whose completed final state recovered is recovered too; a non-final one is caught") {
    auto outer = MacroBuilder<R>("outer")
                     .parameter("fail", ParameterType::boolean, ParameterValue(false))
                     .state("pick", pick(FinalOutcome::recovered))
                     .wire("fail", from_parameter("fail"))
                     .final()
                     .on_start()
                     .execute("pick")
                     .build();
    const TaskId id = run(outer, true);
    CHECK(ended_as(rig.manager.log(), "outer/pick") == TaskStatus::recovered);
    CHECK(rig.manager.status(id) == TaskStatus::recovered);
    CHECK_THAT(rig.manager.reason(id), Catch::StartsWith("final state 'pick' recovered: recovered at 'retreat'"));
    const TaskId fine = run(outer, false);
    CHECK(rig.manager.status(fine) == TaskStatus::completed);
  }
  CHECK(rig.manager.chains_in_use().empty());
}

TEST_CASE("user messages trigger transitions, and machines nest", "[mdm][nested]") {
  Rig<R> rig;
  auto inner = MacroBuilder<R>("inner")
                   .parameter("fail-inner", ParameterType::boolean, ParameterValue(false))
                   .state("talk", scripted<R>("talk", "head"))
                   .set("ticks", 0L)
                   .set("say", std::string("ping"))
                   .set("say-at", 5L)
                   .state("answer", scripted<R>("answer", "rightarm"))
                   .final()
                   .state("sulk", scripted<R>("sulk", "rightarm"))
                   .set("fail", true)
                   .final()
                   .on_start()
                   .execute("talk")
                   .on("talk", "ping")
                   .execute("answer")
                   .when("not(fail_inner)")
                   .on("talk", "ping")
                   .execute("sulk")
                   .when("fail_inner")
                   .on("answer", "task-complete")
                   .terminate("talk")
                   .build();
  auto outer = MacroBuilder<R>("outer")
                   .parameter("fail-inner", ParameterType::boolean, ParameterValue(false))
                   .state("inner", inner)
                   .wire("fail-inner", from_parameter("fail-inner"))
                   .state("after", scripted<R>("after", "base"))
                   .final()
                   .state("mend", scripted<R>("mend", "base"))
                   .set("value", 7.0)
                   .final()
                   .on_start()
                   .execute("inner")
                   .on("inner", "task-complete")
                   .execute("after")
                   .on("inner", "task-failed")
                   .execute("mend")
                   .build();
  CHECK(outer->chains() == "head rightarm base");
  SECTION("the inner machine completes, then the outer goes on") {
    const auto a = rig.manager.request(outer);
    REQUIRE(a);
    rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 200);
    CHECK(rig.manager.status(a.id) == TaskStatus::completed);
    CHECK(ended_as(rig.manager.log(), "outer/inner/answer") == TaskStatus::completed);
    CHECK(ended_as(rig.manager.log(), "outer/inner/talk") == TaskStatus::force_quit);
    CHECK(ended_as(rig.manager.log(), "outer/after") == TaskStatus::completed);
  }
  SECTION("the inner machine fails, and the outer catches it") {
    const auto a = rig.manager.request(outer, params({{"fail-inner", true}}));
    rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 200);
    CHECK(rig.manager.status(a.id) == TaskStatus::completed);
    CHECK(ended_as(rig.manager.log(), "outer/inner") == TaskStatus::failed);
    CHECK(ended_as(rig.manager.log(), "outer/mend") == TaskStatus::completed);
    CHECK(rig.manager.outputs(a.id).number("value") == 8.0);
  }
  CHECK(rig.manager.chains_in_use().empty());
}

TEST_CASE("the builder refuses machines that cannot work, saying what to do", "[mdm][builder]") {
  auto nod = scripted<R>("nod", "head");
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).on_start().execute("b").build(); }),
             Catch::Contains("no final state"));
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).final().on_start().execute("b").build(); }),
             Catch::Contains("there is no state 'b' to execute"));
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).final().build(); }),
             Catch::Contains("never starts a state"));
  CHECK_THAT(error_of([&] {
               MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when("holding >> 1").build();
             }),
             Catch::Contains("guard 'holding >> 1' is not valid") && Catch::Contains("at character"));
  // A guard reads and never writes: muParser's assignments are refused, and so is a list of values.
  CHECK_THAT(
      error_of(
          [&] { MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when("holding = 0").build(); }),
      Catch::Contains("guard 'holding = 0' assigns (the '=' at character 9)") && Catch::Contains("compare with =="));
  CHECK_THAT(
      error_of([&] {
        MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when("t >= 0 && (t += 1) > 0").build();
      }),
      Catch::Contains("assigns (the '=' at character 15)"));
  CHECK_THAT(error_of([&] {
               MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when("holding, t > 1").build();
             }),
             Catch::Contains("gives 2 values"));
  CHECK(MacroBuilder<R>("m")
            .state("a", nod)
            .final()
            .on_start()
            .execute("a")
            .when("holding == 0 && t >= 0 && failures <= 1 && holding != 2 && min(t, 1) < 2")
            .build());
  CHECK_THAT(error_of([&] {
               MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when("weight > 1").build();
             }),
             Catch::Contains("guards may use t, holding, failures"));
  CHECK_THAT(
      error_of([&] {
        MacroBuilder<R>("m").state("a", nod).wire("valu", from_parameter("x")).final().on_start().execute("a").build();
      }),
      Catch::Contains("task 'nod' has no parameter 'valu'"));
  CHECK_THAT(
      error_of([&] {
        MacroBuilder<R>("m").state("a", nod).wire("value", from_parameter("x")).final().on_start().execute("a").build();
      }),
      Catch::Contains("not a parameter of the machine"));
  CHECK_THAT(
      error_of([&] { MacroBuilder<R>("m").state("a", nod).state("a", nod).final().on_start().execute("a").build(); }),
      Catch::Contains("declared twice"));
  // Any state name works with guards: its variables are spelt with underscores.
  CHECK(MacroBuilder<R>("m")
            .state("say \"hi\" 2", nod)
            .final()
            .on_start()
            .execute("say \"hi\" 2")
            .when("say__hi__2_done == 0")
            .build());
  CHECK_THAT(error_of([&] {
               MacroBuilder<R>("m").state("a-b", nod).state("a_b", nod).final().on_start().execute("a-b").build();
             }),
             Catch::Contains("guard variable 'a_b_active' stands for two things"));
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).final().on("a", "task-complete").build(); }),
             Catch::Contains("no execute() or terminate()"));
  // A macro task cannot be run without the manager.
  Rig<R> rig;
  auto machine = MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").build();
  CHECK_THAT(run_task(*machine, rig.sim, rig.world, Parameters{}, 1.0).reason,
             Catch::Contains("runs under an ExecutionManager"));
}

namespace {
// Every entry of the log as (event, name, status, time): two runs that did the same are equal.
std::vector<std::tuple<int, std::string, int, double>> trace_of(const ExecutionLog& log) {
  std::vector<std::tuple<int, std::string, int, double>> trace;
  log.for_each([&](const LogEntry& e) {
    trace.emplace_back(static_cast<int>(e.event), e.name.str(), static_cast<int>(e.status), e.time);
  });
  return trace;
}

// Drives a run by hand, without a manager: every state it starts completes at once, in the order
// started; terminated states end as force-quit. The states started go to `started` (reserve it:
// nothing else allocates, so the whole drive can be counted).
template <class Robot>
MacroOutcome drive(MacroRun<Robot>& run, std::vector<int>& started, int limit = 32) {
  const WorldState world;
  std::array<int, 64> queue{};
  std::size_t head = 0, tail = 0;
  MacroView<Robot> view{world, ChainSet{}, 0.0, 0};
  run.begin(0.0, view);
  for (int step = 1; step <= limit && run.outcome() == MacroOutcome::running; ++step) {
    MacroAction action;
    while (run.next_action(action)) {
      if (action.execute && !run.active(action.state)) {
        run.on_started(action.state);
        queue[tail++ % queue.size()] = action.state;
        started.push_back(action.state);
      } else if (!action.execute && run.active(action.state)) {
        Message quit;
        quit.kind = MessageKind::force_quit;
        run.on_ended(action.state, quit, view);
      }
    }
    if (head == tail) break;
    const int state = queue[head++ % queue.size()];
    if (!run.active(state)) continue;
    view.elapsed = 0.1 * step;
    Message done;
    done.kind = MessageKind::task_complete;
    done.time = view.elapsed;
    run.on_ended(state, done, view);
  }
  return run.outcome();
}

// The loop of "guards read whether a state runs and how often it completed", with a parameter
// and dashed names, its guards as strings or as C++.
template <class Robot>
std::shared_ptr<const MacroTask<Robot>> loop_machine(bool callable) {
  MacroBuilder<Robot> b("loop");
  b.parameter("max-runs", ParameterType::integer, ParameterValue(3L))
      .state("go-again", scripted<Robot>("again", "head"))
      .set("ticks", 2L)
      .state("last", scripted<Robot>("last", "head"))
      .final()
      .on_start()
      .execute("go-again")
      .on("go-again", messages::task_complete)
      .execute("go-again");
  if (callable)
    b.when(
        [](const GuardVariables& v) { return v.done("go-again") < v.parameter("max-runs") && !v.active("go-again"); });
  else
    b.when("go_again_done < max_runs && not(go_again_active)");
  b.on("go-again", messages::task_complete).execute("last");
  if (callable)
    b.when([](const GuardVariables& v) { return v["go_again_done"] == v.parameter("max_runs"); });
  else
    b.when("go_again_done == max_runs");
  return b.build();
}
}  // namespace

TEST_CASE("a C++ guard behaves like the equivalent string guard", "[mdm][guard][callable]") {
  const auto strings = loop_machine<R>(false);
  const auto callables = loop_machine<R>(true);
  CHECK_FALSE(strings->has_callable_guard());
  CHECK(callables->has_callable_guard());
  CHECK(callables->transitions()[1].guard_is_callable());
  CHECK(callables->transitions()[1].guard.empty());
  CHECK_FALSE(callables->transitions()[0].has_guard());
  CHECK(callables->variable_names() == strings->variable_names());
  for (const long runs : {3L, 2L}) {
    INFO("max-runs " << runs);
    Rig<R> with_strings, with_callables;
    const auto a = with_strings.manager.request(strings, params({{"max-runs", runs}}));
    const auto b = with_callables.manager.request(callables, params({{"max-runs", runs}}));
    REQUIRE(a);
    REQUIRE(b);
    with_strings.run_until([&] { return ended(with_strings.manager.status(a.id)); }, 200);
    with_callables.run_until([&] { return ended(with_callables.manager.status(b.id)); }, 200);
    CHECK(with_callables.manager.status(b.id) == TaskStatus::completed);
    int again = 0;
    with_callables.manager.log().for_each(
        [&](const LogEntry& e) { again += e.event == LogEvent::ended && e.name == "loop/go-again" ? 1 : 0; });
    CHECK(again == runs);
    CHECK(trace_of(with_callables.manager.log()) == trace_of(with_strings.manager.log()));
  }
}

TEST_CASE("a C++ guard reads the guard variables by name, as string guards spell them or as declared",
          "[mdm][guard][callable]") {
  auto nod = scripted<R>("nod", "head");
  std::vector<double> seen;
  auto machine = MacroBuilder<R>("m")
                     .parameter("top-speed", ParameterType::floating, ParameterValue(0.5))
                     .parameter("loud", ParameterType::boolean, ParameterValue(true))
                     .parameter("who", ParameterType::person, ParameterValue(std::string("alice")))
                     .variable("distance", [](const MacroView<R>& view) { return 2.0 + view.elapsed; })
                     .state("say \"hi\" 2", nod)
                     .final()
                     .state("2go", nod)
                     .on_start()
                     .execute("say \"hi\" 2")
                     .when([&](const GuardVariables& v) {
                       seen = {v.t(),
                               v.holding(),
                               v.failures(),
                               v.parameter("top-speed"),
                               v.parameter("top_speed"),
                               v["loud"],
                               v.active("say \"hi\" 2"),
                               v.done("say__hi__2"),
                               v.active("2go"),
                               v["_2go_done"],
                               v["distance"]};
                       return v.find("who") == nullptr && v.find("nothing") == nullptr &&
                              v.names() == std::vector<std::string>{
                                               "t",         "holding",           "failures",        "top_speed",
                                               "loud",      "say__hi__2_active", "say__hi__2_done", "_2go_active",
                                               "_2go_done", "distance"};
                     })
                     .build();
  const GuardLayout& layout = machine->guard_layout();
  CHECK(layout.parameters == 2);
  CHECK(layout.states == 2);
  CHECK(layout.variables == 1);
  CHECK(layout.size() == machine->variable_names().size());
  CHECK(machine->variable_names()[layout.done(1)] == "_2go_done");
  CHECK(machine->variable_names()[layout.variable(0)] == "distance");
  MacroRun<R> run(*machine, machine->schema().bind(machine->name(), params({{"top-speed", 1.5}})));
  const WorldState world;
  run.begin(0.25, MacroView<R>{world, ChainSet{}, 0.25, 0});
  CHECK(run.guard_errors() == 0);
  CHECK(seen == std::vector<double>{0.25, 0, 0, 1.5, 1.5, 1, 0, 0, 0, 0, 2.25});
  MacroAction action;
  REQUIRE(run.next_action(action));  // the guard held
  CHECK(action.state == 0);
}

TEST_CASE("a throwing C++ guard is contained like a guard that cannot be evaluated",
          "[mdm][guard][callable][failure]") {
  // Under the manager: the transition does not fire, the machine goes on, like with a false guard.
  auto make = [](auto guard) {
    return MacroBuilder<R>("careful")
        .state("risky", scripted<R>("risky", "head"))
        .final()
        .state("safe", scripted<R>("safe", "rightarm"))
        .final()
        .on_start()
        .execute("risky")
        .when(guard)
        .on_start()
        .execute("safe")
        .build();
  };
  const std::string never = "0";
  for (const auto& machine : {make(never), make([](const GuardVariables&) -> bool { throw std::runtime_error("no"); }),
                              make([](const GuardVariables&) -> bool { throw 7; }),
                              make([](const GuardVariables& v) { return v["no_such_variable"] > 0; }),
                              make([](const GuardVariables& v) { return v.done("no-such-state") > 0; })}) {
    Rig<R> rig;
    const auto a = rig.manager.request(machine);
    REQUIRE(a);
    rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 200);
    CHECK(rig.manager.status(a.id) == TaskStatus::completed);
    CHECK(ended_as(rig.manager.log(), "careful/safe") == TaskStatus::completed);
    CHECK(ended_as(rig.manager.log(), "careful/risky") == TaskStatus::unknown);
    // By hand: the run counts the throw as a guard error.
    MacroRun<R> run(*machine, Parameters{});
    std::vector<int> started;
    started.reserve(8);
    CHECK(drive(run, started) == MacroOutcome::completed);
    CHECK(started == std::vector<int>{1});
    CHECK(run.guard_errors() == (machine->has_callable_guard() ? 1 : 0));
  }
  // A machine whose only start throws is stuck, as with a false string guard.
  auto stuck = MacroBuilder<R>("stuck")
                   .state("a", scripted<R>("a", "head"))
                   .final()
                   .on_start()
                   .execute("a")
                   .when([](const GuardVariables&) -> bool { throw std::logic_error("no"); })
                   .build();
  Rig<R> rig;
  const auto s = rig.manager.request(stuck);
  REQUIRE(s);
  rig.run_until([&] { return ended(rig.manager.status(s.id)); }, 50);
  CHECK(rig.manager.status(s.id) == TaskStatus::failed);
  CHECK_THAT(rig.manager.reason(s.id), Catch::Contains("stuck"));
}

TEST_CASE("C++ guards are evaluated without heap allocation", "[mdm][guard][callable][realtime]") {
  test::reset_allocations();
  test::count_allocations(true);
  ::operator delete(::operator new(16));  // the counter counts: the check can fail
  test::count_allocations(false);
  REQUIRE(test::allocations() == 1);
  test::reset_allocations();

  long calls = 0;
  auto machine =
      MacroBuilder<R>("busy")
          .parameter("rounds", ParameterType::integer, ParameterValue(4L))
          .variable("twice", [](const MacroView<R>& view) { return 2.0 * view.elapsed; })
          .state("tick-tock", scripted<R>("tick", "head"))
          .set("ticks", 1L)
          .state("other", scripted<R>("other", "rightarm"))
          .set("ticks", 1L)
          .state("end", scripted<R>("end", "head"))
          .final()
          .on_start()
          .execute("tick-tock")
          .when([&calls](const GuardVariables& v) { return ++calls > 0 && v.t() >= 0; })
          .on("tick-tock", messages::task_complete)
          .execute("other")
          .when("tick_tock_done < rounds && twice >= 0")
          .on("tick-tock", messages::task_complete)
          .execute("tick-tock")
          .when([&calls](const GuardVariables& v) {
            return ++calls > 0 && v.done("tick-tock") < v.parameter("rounds") && v["twice"] >= 0;
          })
          .on("other", messages::task_complete)
          .terminate("other")
          .when([](const GuardVariables& v) { return v.find("nothing") == nullptr; })
          .on("tick-tock", messages::task_complete)
          .execute("end")
          .when([&calls](const GuardVariables& v) { return ++calls > 0 && v.done("tick_tock") == v["rounds"]; })
          .build();
  SECTION("driven by hand") {
    MacroRun<R> run(*machine, machine->schema().bind(machine->name(), Parameters{}));
    std::vector<int> started;
    started.reserve(64);
    test::count_allocations(true);
    const MacroOutcome outcome = drive(run, started);
    test::count_allocations(false);
    CHECK(test::allocations() == 0);
    CHECK(outcome == MacroOutcome::completed);
    CHECK(run.guard_errors() == 0);
    CHECK(std::count(started.begin(), started.end(), 0) == 4);
    CHECK(calls == 1 + 4 + 4);
  }
  SECTION("under the manager's tick") {
    Rig<R> rig;
    const auto a = rig.manager.request(machine);
    REQUIRE(a);
    for (int i = 0; i < 400 && rig.manager.status(a.id) == TaskStatus::running; ++i) {
      rig.manager.service();
      test::count_allocations(true);
      rig.manager.tick(rig.sim.time(), rig.command);
      test::count_allocations(false);
      rig.sim.step(rig.command);
    }
    CHECK(test::allocations() == 0);
    CHECK(rig.manager.status(a.id) == TaskStatus::completed);
    CHECK(calls == 1 + 4 + 4);
  }
}

TEST_CASE("C++ guards work on a robot known only at run time", "[mdm][guard][callable]") {
  const auto strings = loop_machine<RuntimeRobot>(false);
  const auto callables = loop_machine<RuntimeRobot>(true);
  for (const long runs : {1L, 3L}) {
    MacroRun<RuntimeRobot> a(*strings, strings->schema().bind("loop", params({{"max-runs", runs}})));
    MacroRun<RuntimeRobot> b(*callables, callables->schema().bind("loop", params({{"max-runs", runs}})));
    std::vector<int> started_a, started_b;
    CHECK(drive(a, started_a) == MacroOutcome::completed);
    CHECK(drive(b, started_b) == MacroOutcome::completed);
    CHECK(started_b == started_a);
    CHECK(std::count(started_b.begin(), started_b.end(), 0) == runs);
    CHECK(b.guard_errors() == 0);
  }
}

TEST_CASE("the standard messages' constants parse to their kinds, other words to user messages", "[mdm][messages]") {
  const std::vector<std::pair<std::string_view, MessageKind>> standard = {
      {messages::task_complete, MessageKind::task_complete},
      {messages::planning_started, MessageKind::planning_started},
      {messages::goal_achieved, MessageKind::goal_achieved},
      {messages::task_failed, MessageKind::task_failed},
      {messages::force_quit, MessageKind::force_quit}};
  for (const auto& [word, kind] : standard) {
    INFO(word);
    CHECK(MessagePattern::parse(word).kind == kind);
    CHECK(MessagePattern::parse(word).text() == word);
    CHECK(standard_message_kind(word) == kind);
    CHECK(std::string_view(message_name(kind)) == word);
    CHECK(message_name(kind)[word.size()] == '\0');
  }
  CHECK(messages::task_complete == "task-complete");
  CHECK(messages::planning_started == "planning-started");
  CHECK(messages::goal_achieved == "goal-achieved");
  CHECK(messages::task_failed == "task-failed");
  CHECK(messages::force_quit == "force-quit");
  for (const std::string_view word : {"wave", "user", "Task-Complete", "task-completed"}) {
    INFO(word);
    CHECK_FALSE(standard_message_kind(word));
    CHECK(MessagePattern::parse(word).kind == MessageKind::user);
    CHECK(MessagePattern::parse(word).name == word);
  }
  // The builder takes a constant or the word alike.
  auto nod = scripted<R>("nod", "head");
  auto machine = MacroBuilder<R>("m")
                     .state("a", nod)
                     .state("b", nod)
                     .final()
                     .on_start()
                     .execute("a")
                     .on("a", messages::goal_achieved)
                     .execute("b")
                     .on("a", "goal-achieved")
                     .execute("b")
                     .on("a", messages::task_failed)
                     .execute("b")
                     .build();
  CHECK(machine->transitions()[1].message.kind == MessageKind::goal_achieved);
  CHECK(machine->transitions()[2].message.kind == MessageKind::goal_achieved);
  CHECK(machine->transitions()[3].message.kind == MessageKind::task_failed);
}

TEST_CASE("when(callable) in the builder: replaces a guard, refuses an empty one", "[mdm][builder][callable]") {
  auto nod = scripted<R>("nod", "head");
  CHECK_THAT(error_of([&] {
               MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when(GuardFunction()).build();
             }),
             Catch::Contains("empty C++ guard"));
  bool (*none)(const GuardVariables&) = nullptr;
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when(none).build(); }),
             Catch::Contains("empty C++ guard"));
  CHECK_THAT(
      error_of([&] { MacroBuilder<R>("m").state("a", nod).final().when([](const GuardVariables&) { return true; }); }),
      Catch::Contains("when() needs a transition before it"));
  const auto yes = [](const GuardVariables&) { return true; };
  auto later_string =
      MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when(yes).when("holding == 0").build();
  CHECK_FALSE(later_string->has_callable_guard());
  CHECK(later_string->transitions()[0].guard == "holding == 0");
  auto later_callable =
      MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when("holding >> 1").when(yes).build();
  CHECK(later_callable->has_callable_guard());  // the bad string was replaced, so it is not compiled
  CHECK(later_callable->transitions()[0].guard.empty());
  // A rebound machine keeps its C++ guards.
  CHECK(later_callable->rebound([](const std::string&) { return std::shared_ptr<const Task<R>>(); })
            ->has_callable_guard());
}

TEST_CASE("a machine's action ring counts what it could not hold, and keeps what it could in order", "[mdm][failure]") {
  // Under the manager every fire is drained at once (one fire queues at most one action per
  // transition, and the ring holds four per transition), so only a machine driven by hand can fill
  // it; the manager ends a machine that ever dropped one (ExecutionManager::act).
  auto machine = MacroBuilder<R>("echo")
                     .state("a", scripted<R>("a", "head"))
                     .state("b", scripted<R>("b", "rightarm"))
                     .final()
                     .on_start()
                     .execute("a")
                     .on("a", "goal-achieved")
                     .execute("b")
                     .build();
  MacroRun<R> run(*machine, Parameters{});
  const WorldState world;
  const MacroView<R> view{world, ChainSet{}, 0.0, 0};
  run.begin(0.0, view);
  run.on_started(0);
  Message message;
  message.kind = MessageKind::goal_achieved;
  for (int i = 0; i < 64; ++i) run.on_message(0, message, view);
  CHECK(run.dropped_actions() > 0);
  MacroAction action;
  int kept = 0;
  REQUIRE(run.next_action(action));
  CHECK(action.state == 0);  // the start's, first
  for (kept = 1; run.next_action(action); ++kept) CHECK(action.state == 1);
  CHECK(kept + run.dropped_actions() == 65);  // every action is either kept or counted
}

TEST_CASE("one message fires every transition of its span, in declared order, each checked as declared",
          "[mdm][dispatch]") {
  // The compiled table copies a span's first transition into its cell; the rest are read from
  // the span. Here the first of each span is the one that must NOT fire (a guard that does not
  // hold, a user message of another name), so a dispatch that took the cell's copy unchecked, or
  // stopped after it, would fail.
  auto machine = MacroBuilder<R>("hub")
                     .state("hub", scripted<R>("hub", "head"))
                     .state("a", scripted<R>("a", "rightarm"))
                     .state("b", scripted<R>("b", "leftarm"))
                     .state("c", scripted<R>("c", "righthand"))
                     .state("d", scripted<R>("d", "lefthand"))
                     .final()
                     .on_start()
                     .execute("hub")
                     .on_start()
                     .execute("c")
                     .on("hub", messages::task_complete)
                     .execute("a")
                     .when("holding > 0")  // holds nothing: does not fire
                     .on("hub", messages::task_complete)
                     .execute("b")
                     .on("hub", messages::task_complete)
                     .terminate("c")
                     .on("hub", messages::task_complete)
                     .execute("d")
                     .when("failures == 0")
                     .on("hub", "ping")
                     .execute("a")
                     .on("hub", "pong")
                     .execute("b")
                     .build();
  const WorldState world;
  const MacroView<R> view{world, ChainSet{}, 0.0, 0};
  const auto drained = [](MacroRun<R>& run) {
    std::vector<std::pair<bool, int>> actions;
    MacroAction action;
    while (run.next_action(action)) actions.emplace_back(action.execute, action.state);
    return actions;
  };
  using Actions = std::vector<std::pair<bool, int>>;
  {
    MacroRun<R> run(*machine, Parameters{});
    run.begin(0.0, view);
    CHECK(drained(run) == Actions{{true, 0}, {true, 3}});
    run.on_started(0);
    run.on_started(3);
    Message done;
    done.kind = MessageKind::task_complete;
    done.time = 1.5;
    run.on_ended(0, done, view);
    CHECK(drained(run) == Actions{{true, 2}, {false, 3}, {true, 4}});  // b, terminate c, d: not a
    CHECK_FALSE(run.pending(1));
    CHECK(run.pending(2));
    CHECK(run.pending(4));
    CHECK(run.pending_since(2) == 1.5);
    CHECK(run.outcome() == MacroOutcome::running);
  }
  {
    MacroRun<R> run(*machine, Parameters{});
    run.begin(0.0, view);
    static_cast<void>(drained(run));
    run.on_started(0);
    Message pong;
    pong.kind = MessageKind::user;
    pong.name = "pong";
    run.on_message(0, pong, view);
    CHECK(drained(run) == Actions{{true, 2}});  // b only: "ping" is the span's first, and not this
    Message other;
    other.kind = MessageKind::user;
    other.name = "neither";
    run.on_message(0, other, view);
    CHECK(drained(run).empty());
  }
}

TEST_CASE("a guard that compares one variable with a number is read directly, and agrees with muParser",
          "[mdm][guard][dispatch]") {
  const std::vector<std::string> names{"t", "holding", "failures", "go_done"};
  std::vector<double> values(names.size(), 0.0);
  // Direct: the forms Comparison reads. Not direct: everything else stays muParser's.
  const std::vector<std::string> direct{"holding > 0",  "holding==0", " t >= 2.5 ", "failures != 1",
                                        "go_done <= 3", "t < 0.25",   "t\t>\t1.5",  "holding == 2"};
  const std::vector<std::string> parsed{
      "holding > 0 && t < 1", "0 < holding", "t > -1", "not(holding)", "t > 1e3", "t > t", "holding", "(holding > 0)"};
  const double samples[] = {-1.0, 0.0, 0.25, 1.0, 2.0, 2.5, 3.0, 1000.0, 1e4, std::nan("")};
  for (const bool is_direct : {true, false}) {
    for (const std::string& expression : is_direct ? direct : parsed) {
      INFO(expression);
      detail::Guard guard(expression, names, values, "test");
      CHECK(guard.direct() == is_direct);
      auto reference = detail::compile_guard(expression, names, values, "test");
      for (const double x : samples)
        for (std::size_t v = 0; v < values.size(); ++v) {
          std::fill(values.begin(), values.end(), 1.0);
          values[v] = x;
          INFO("variable " << names[v] << " = " << x);
          const double ours = guard.evaluate(), theirs = reference->Eval();
          CHECK(((std::isnan(ours) && std::isnan(theirs)) || ours == theirs));  // `holding` of NaN is NaN
        }
    }
  }
}
