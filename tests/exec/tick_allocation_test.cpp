// The tick allocates nothing. Every operator new in this executable is counted; the count is
// armed only around ExecutionManager::tick(), over a scenario that exercises everything the tick
// does: stepping canned, facing and scripted tasks, messages routed to a macro task whose guards
// (muParser byte code) fire execute and terminate transitions, a caught failure, a failing
// incondition, a command outside the grant, preemption and force-quit; and an imitation run
// following a capture stream to its end, and to a stall.
#include "counting_allocator.hpp"
#include "rig.hpp"
#include "scripted_task.hpp"

#include <taskmatrix/io/bvh_mapping_file.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/task/canned.hpp>
#include <taskmatrix/task/facing.hpp>
#include <taskmatrix/task/imitation.hpp>

#include <catch2/catch.hpp>

using namespace taskmatrix;
using R = test::Humanoid26;
using test::params;
using test::scripted;

TEST_CASE("the tick performs no heap allocation", "[exec][realtime]") {
  // The counter counts: a sanity check that the test can fail.
  test::count_allocations(true);
  ::operator delete(::operator new(16));  // a call, not a new-expression: never elided
  test::count_allocations(false);
  REQUIRE(test::allocations() == 1);
  test::reset_allocations();

  test::Rig<R> rig(0.005);
  const auto& m = test::model<R>();
  rig.world.people.push_back({"alice", Eigen::Vector3d(1.0, 2.0, 1.7)});
  auto wave = std::make_shared<CannedTask<R>>("wave",
                                              std::make_shared<const TrajectorySet<R>>(io::read_trajectory_set(
                                                  m, io::robots_directory() + "/humanoid26/motions/wave.xml")),
                                              true, "rightarm");
  auto facing = std::make_shared<FacingTask<R>>();
  bool in_view = true;
  auto look = scripted<R>("look", "head");
  look->maintain(make_condition<R>("in-view", [&](const ConditionContext<R>&) { return in_view; }));
  auto machine = MacroBuilder<R>("greet")
                     .parameter("person", ParameterType::person)
                     .parameter("retries", ParameterType::integer, ParameterValue(2L))
                     .state("face", facing)
                     .wire("person", from_parameter("person"))
                     .state("wave", wave)
                     .set("duration", 1.0)
                     .set("period", 1.0)
                     .state("slip", scripted<R>("slip", "lefthand"))
                     .set("fail", true)
                     .set("ticks", 3L)
                     .state("shrug", scripted<R>("shrug", "lefthand"))
                     .set("ticks", 2L)
                     .state("bye", scripted<R>("bye", "leftarm"))
                     .set("say", std::string("bye"))
                     .set("say-at", 5L)
                     .set("ticks", 10L)
                     .final()
                     .on_start()
                     .execute("face")
                     .on("face", "goal-achieved")
                     .execute("wave")
                     .when("t >= 0 && holding == 0")
                     .on("face", "goal-achieved")
                     .execute("slip")
                     .when("failures < retries")
                     .on("slip", "task-failed")
                     .execute("slip")
                     .when("failures < retries")
                     .on("slip", "task-failed")
                     .execute("shrug")
                     .when("failures >= retries")
                     .on("wave", "task-complete")
                     .terminate("face")
                     .on("wave", "task-complete")
                     .execute("bye")
                     .build();

  const auto greet = rig.manager.request(machine, params({{"person", std::string("alice")}}));
  REQUIRE(greet);
  const auto looking = rig.manager.request(look, params({{"ticks", 0L}}));
  const auto nod = rig.manager.request(scripted<R>("nod", "rightleg"), params({{"ticks", 0L}}));
  const auto shake = rig.manager.request(scripted<R>("shake", "leftleg"), params({{"ticks", 0L}}));
  const int arm_joint = m.chains[m.chains.at("rightarm")].joints[0];
  REQUIRE(looking);
  REQUIRE(nod);
  REQUIRE(shake);

  long ticks = 0;
  for (int i = 0; i < 3000 && rig.manager.status(greet.id) == TaskStatus::running; ++i) {
    if (i == 50) in_view = false;
    if (i == 60) rig.manager.preempt(nod.id);
    if (i == 70) rig.manager.force_quit(shake.id);
    if (i == 80)
      rig.manager.request(scripted<R>("stray", "rightleg"),
                          params({{"ticks", 0L}, {"stray", static_cast<long>(arm_joint)}}));
    rig.manager.service();
    test::count_allocations(true);
    rig.manager.tick(rig.sim.time(), rig.command);
    test::count_allocations(false);
    ++ticks;
    rig.sim.step(rig.command);
    rig.world.people[0].position.x() = 1.0 + 0.2 * std::sin(rig.sim.time());
  }
  INFO("ticks " << ticks << " greet: " << rig.manager.reason(greet.id));
  CHECK(test::allocations() == 0);
  // And the scenario did what it claims.
  CHECK(rig.manager.status(greet.id) == TaskStatus::completed);
  CHECK(rig.manager.status(looking.id) == TaskStatus::failed);
  CHECK(rig.manager.status(nod.id) == TaskStatus::preempted);
  CHECK(rig.manager.status(shake.id) == TaskStatus::force_quit);
  int failures = 0, goals = 0, byes = 0, force_quits = 0, strays = 0;
  rig.manager.log().for_each([&](const LogEntry& e) {
    if (e.event == LogEvent::ended && e.name == "greet/slip" && e.status == TaskStatus::failed) ++failures;
    if (e.event == LogEvent::ended && e.name == "greet/face" && e.status == TaskStatus::force_quit) ++force_quits;
    if (e.event == LogEvent::ended && e.name == "stray" && e.status == TaskStatus::failed) ++strays;
    if (e.event == LogEvent::message && e.message == MessageKind::goal_achieved) ++goals;
    if (e.event == LogEvent::message && e.message_name == "bye") ++byes;
  });
  CHECK(failures == 2);  // tried, retried once, then the guard let it go
  CHECK(force_quits == 1);
  CHECK(strays == 1);
  CHECK(goals >= 1);
  CHECK(byes == 1);
}

TEST_CASE("an imitation run's steps allocate nothing, following a stream, at its end and when it stalls",
          "[exec][realtime]") {
  test::Rig<R> rig(0.005);
  const auto& m = test::model<R>();
  const BvhMotion clip = io::read_bvh(io::robots_directory() + "/capture/wave.bvh");
  BvhFrameMapper<R> mapper(m, clip,
                           io::read_bvh_mapping(m, io::robots_directory() + "/humanoid26/capture/wave.mapping.xml"));
  std::vector<double> values(mapper.joints().size());
  for (const bool stall : {false, true}) {
    auto stream = std::make_shared<JointStream>(values.size());
    auto task = std::make_shared<ImitationTask<R>>("imitate", m, stream, mapper.joints());
    const auto run = rig.manager.request(task, params({{"stall", 0.1}}));
    REQUIRE(run);
    test::reset_allocations();
    std::size_t frame = 0;
    for (int i = 0; i < 2000 && rig.manager.status(run.id) == TaskStatus::running; ++i) {
      // A frame every 7 ticks (35 ms: the clip's 30 fps), the producer's side outside the count.
      if (i % 7 == 0 && frame < clip.frames() && !(stall && frame == 10)) {
        mapper.map(clip.values.data() + frame++ * static_cast<std::size_t>(clip.channel_count), values.data());
        stream->publish(values.data(), rig.sim.time());
        if (frame == clip.frames()) stream->finish();
      }
      rig.manager.service();
      test::count_allocations(true);
      rig.manager.tick(rig.sim.time(), rig.command);
      test::count_allocations(false);
      rig.sim.step(rig.command);
    }
    CHECK(test::allocations() == 0);
    CHECK(rig.manager.status(run.id) == (stall ? TaskStatus::failed : TaskStatus::completed));
  }
}
