// Macro tasks (Message-Driven Machines) under the execution manager: concurrent states, execute
// and terminate transitions, muParser guards, parameter wiring, caught and uncaught failures,
// machines nested in machines, and the builder's errors.
#include "../exec/rig.hpp"
#include "../exec/scripted_task.hpp"

#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/task/run_task.hpp>

#include <catch2/catch.hpp>

using namespace taskmatrix;
using R = test::Humanoid26;
using test::params;
using test::Rig;
using test::scripted;

namespace {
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
                     .state("face", scripted<R>("facing", "base")).set("ticks", 0L).set("goal-at", 10L)
                     .state("ready", scripted<R>("get-ready", "rightarm")).set("ticks", 20L)
                     .state("wave", scripted<R>("wave", "rightarm")).set("ticks", 30L).final()
                     .on_start().execute("face")
                     .on("face", "goal-achieved").execute("ready")
                     .on("ready", "task-complete").execute("wave")
                     .on("wave", "task-complete").terminate("face")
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
        .state("let-go", scripted<R>("release", "singlehand")).final()
        .state("slow", scripted<R>("slow", "head")).final()
        .state("fast", scripted<R>("fast", "head")).final()
        .on_start().execute("let-go").when("holding > 0")
        .on_start().execute("slow").when("holding == 0 && speed <= 1")
        .on_start().execute("fast").when("not(holding) && speed > 1")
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
                     .state("again", scripted<R>("again", "head")).set("ticks", 2L)
                     .state("last", scripted<R>("last", "head")).final()
                     .on_start().execute("again")
                     .on("again", "task-complete").execute("again").when("again_done < 3 && not(again_active)")
                     .on("again", "task-complete").execute("last").when("again_done == 3")
                     .build();
  const auto a = rig.manager.request(machine);
  rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 100);
  CHECK(rig.manager.status(a.id) == TaskStatus::completed);
  int runs = 0;
  rig.manager.log().for_each([&](const LogEntry& e) { runs += e.event == LogEvent::ended && e.name == "loop/again" ? 1 : 0; });
  CHECK(runs == 3);
}

TEST_CASE("parameters are wired from the machine and from finished states' outputs", "[mdm][wiring]") {
  Rig<R> rig;
  auto machine = MacroBuilder<R>("chain")
                     .parameter("start-value", ParameterType::floating)
                     .parameter("thing", ParameterType::object)
                     .state("first", scripted<R>("first", "head")).wire("value", from_parameter("start-value")).wire("object", from_parameter("thing"))
                     .state("second", scripted<R>("second", "head")).wire("value", from_output("first", "value")).wire("object", from_output("first", "object")).final()
                     .on_start().execute("first")
                     .on("first", "task-complete").execute("second")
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

TEST_CASE("a caught task-failed runs the recovery path; an uncaught one fails the machine and frees everything", "[mdm][failure]") {
  Rig<R> rig;
  SECTION("caught") {
    auto machine = MacroBuilder<R>("pick")
                       .state("grasp", scripted<R>("grasp", "singlehand")).set("fail", true)
                       .state("recover", scripted<R>("release", "singlehand")).final()
                       .state("done", scripted<R>("done", "singlehand")).final()
                       .on_start().execute("grasp")
                       .on("grasp", "task-failed").execute("recover").when("failures == 1")
                       .on("grasp", "task-complete").execute("done")
                       .build();
    const auto a = rig.manager.request(machine);
    rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 100);
    CHECK(rig.manager.status(a.id) == TaskStatus::completed);
    CHECK(ended_as(rig.manager.log(), "pick/grasp") == TaskStatus::failed);
    CHECK(ended_as(rig.manager.log(), "pick/recover") == TaskStatus::completed);
  }
  SECTION("uncaught, with another state running") {
    auto machine = MacroBuilder<R>("pick")
                       .state("look", scripted<R>("look", "head")).set("ticks", 0L)
                       .state("grasp", scripted<R>("grasp", "singlehand")).set("fail", true).final()
                       .on_start().execute("look")
                       .on_start().execute("grasp")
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
                       .state("look", scripted<R>("look", "head")).set("ticks", 0L).final()
                       .on_start().execute("look")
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
                       .state("walk", scripted<R>("walk", "base")).final()
                       .on_start().execute("walk")
                       .build();
    const auto a = rig.manager.request(machine);
    rig.run(2);
    CHECK(rig.manager.status(a.id) == TaskStatus::failed);
    CHECK_THAT(rig.manager.reason(a.id), Catch::Contains("outside its macro task's 'head'"));
  }
}

TEST_CASE("user messages trigger transitions, and machines nest", "[mdm][nested]") {
  Rig<R> rig;
  auto inner = MacroBuilder<R>("inner")
                   .parameter("fail-inner", ParameterType::boolean, ParameterValue(false))
                   .state("talk", scripted<R>("talk", "head")).set("ticks", 0L).set("say", std::string("ping")).set("say-at", 5L)
                   .state("answer", scripted<R>("answer", "rightarm")).final()
                   .state("sulk", scripted<R>("sulk", "rightarm")).set("fail", true).final()
                   .on_start().execute("talk")
                   .on("talk", "ping").execute("answer").when("not(fail_inner)")
                   .on("talk", "ping").execute("sulk").when("fail_inner")
                   .on("answer", "task-complete").terminate("talk")
                   .build();
  auto outer = MacroBuilder<R>("outer")
                   .parameter("fail-inner", ParameterType::boolean, ParameterValue(false))
                   .state("inner", inner).wire("fail-inner", from_parameter("fail-inner"))
                   .state("after", scripted<R>("after", "base")).final()
                   .state("mend", scripted<R>("mend", "base")).set("value", 7.0).final()
                   .on_start().execute("inner")
                   .on("inner", "task-complete").execute("after")
                   .on("inner", "task-failed").execute("mend")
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
  auto error_of = [](auto&& make) {
    try {
      make();
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).on_start().execute("b").build(); }),
             Catch::Contains("no final state"));
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).final().on_start().execute("b").build(); }),
             Catch::Contains("there is no state 'b' to execute"));
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).final().build(); }), Catch::Contains("never starts a state"));
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when("holding >> 1").build(); }),
             Catch::Contains("guard 'holding >> 1' is not valid") && Catch::Contains("at character"));
  // A guard reads and never writes: muParser's assignments are refused, and so is a list of values.
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when("holding = 0").build(); }),
             Catch::Contains("guard 'holding = 0' assigns (the '=' at character 9)") && Catch::Contains("compare with =="));
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when("t >= 0 && (t += 1) > 0").build(); }),
             Catch::Contains("assigns (the '=' at character 15)"));
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when("holding, t > 1").build(); }),
             Catch::Contains("gives 2 values"));
  CHECK(MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a")
            .when("holding == 0 && t >= 0 && failures <= 1 && holding != 2 && min(t, 1) < 2").build());
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").when("weight > 1").build(); }),
             Catch::Contains("guards may use t, holding, failures"));
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).wire("valu", from_parameter("x")).final().on_start().execute("a").build(); }),
             Catch::Contains("task 'nod' has no parameter 'valu'"));
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).wire("value", from_parameter("x")).final().on_start().execute("a").build(); }),
             Catch::Contains("not a parameter of the machine"));
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).state("a", nod).final().on_start().execute("a").build(); }),
             Catch::Contains("declared twice"));
  // Any state name works with guards: its variables are spelt with underscores.
  CHECK(MacroBuilder<R>("m").state("say \"hi\" 2", nod).final().on_start().execute("say \"hi\" 2").when("say__hi__2_done == 0").build());
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a-b", nod).state("a_b", nod).final().on_start().execute("a-b").build(); }),
             Catch::Contains("guard variable 'a_b_active' stands for two things"));
  CHECK_THAT(error_of([&] { MacroBuilder<R>("m").state("a", nod).final().on("a", "task-complete").build(); }),
             Catch::Contains("no execute() or terminate()"));
  // A macro task cannot be run without the manager.
  Rig<R> rig;
  auto machine = MacroBuilder<R>("m").state("a", nod).final().on_start().execute("a").build();
  CHECK_THAT(run_task(*machine, rig.sim, rig.world, Parameters{}, 1.0).reason, Catch::Contains("runs under an ExecutionManager"));
}
