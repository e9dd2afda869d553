// The execution manager: admission all or nothing (with reasons naming the holder), abstract
// chains resolved to the free limb, queueing with timeouts, the tick's endings (completion,
// failure, inconditions, commands outside the grant, preempt, force-quit) and a randomized stress
// test of its invariants.
#include "rig.hpp"
#include "scripted_task.hpp"

#include <taskmatrix/condition/condition.hpp>

#include <taskmatrix/mdm/macro_task.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <map>
#include <random>
#include <set>
#include <thread>

using namespace taskmatrix;
using test::params;
using test::Rig;
using test::scripted;

TEMPLATE_TEST_CASE("admission grants all chains or none, and a refusal names the chain and its holder",
                   "[exec][admission]", TASKMATRIX_TEST_ROBOTS) {
  Rig<TestType> rig;
  auto& manager = rig.manager;
  const auto& chains = test::model<TestType>().chains;
  const std::string right = chains[rig.chain("rightarm")].name, left = chains[rig.chain("leftarm")].name;

  const auto a = manager.request(scripted<TestType>("wave", "rightarm"), params({{"ticks", 0L}}));
  REQUIRE(a);
  CHECK(a.granted == ChainSet::of(rig.chain("rightarm")));
  CHECK(manager.holder(rig.chain("rightarm")) == a.id);

  SECTION("a conflicting request is refused, naming the chain and who holds it") {
    const auto b = manager.request(scripted<TestType>("point", "rightarm base"));
    CHECK_FALSE(b);
    CHECK(b.status == TaskStatus::refused);
    CHECK_THAT(b.reason, Catch::Contains(right) && Catch::Contains("task 'wave' (#" + std::to_string(a.id) + ")"));
    // All or nothing: the base it could have had is still free.
    CHECK_FALSE(manager.chains_in_use().contains(rig.chain("base")));
    CHECK(manager.status(b.id) == TaskStatus::refused);
  }
  SECTION("abstract chains resolve to the free limb; a third single arm is refused, or queued until one frees") {
    const auto b = manager.request(scripted<TestType>("reach", "singlearm"), params({{"ticks", 0L}}));
    REQUIRE(b);
    CHECK(b.granted == ChainSet::of(rig.chain("leftarm")));
    const auto c = manager.request(scripted<TestType>("reach-too", "singlearm"));
    CHECK_FALSE(c);
    CHECK_THAT(c.reason, Catch::Contains("no free chain for 'singlearm'"));
    const auto d =
        manager.request(scripted<TestType>("reach-later", "singlearm singlehand"), {}, RequestOptions{true, 10.0});
    CHECK(d.status == TaskStatus::queued);
    rig.run(5);
    CHECK(manager.status(d.id) == TaskStatus::queued);
    REQUIRE(manager.force_quit(a.id));
    rig.run(2);
    CHECK(manager.status(a.id) == TaskStatus::force_quit);
    CHECK(manager.status(d.id) != TaskStatus::queued);
    // It got the arm that freed, and the hand on the same side.
    bool granted = false;
    manager.log().for_each([&](const LogEntry& e) {
      if (e.event == LogEvent::admitted && e.task == d.id)
        granted = e.chains == (ChainSet::of(rig.chain("rightarm")) | ChainSet::of(rig.chain("righthand")));
    });
    CHECK(granted);
  }
  SECTION("two single-arm tasks get the two arms") {
    manager.force_quit(a.id);
    rig.run(1);
    const auto b = manager.request(scripted<TestType>("one", "singlearm"), params({{"ticks", 0L}}));
    const auto c = manager.request(scripted<TestType>("two", "singlearm"), params({{"ticks", 0L}}));
    REQUIRE(b);
    REQUIRE(c);
    CHECK((b.granted | c.granted) == (ChainSet::of(rig.chain("rightarm")) | ChainSet::of(rig.chain("leftarm"))));
    CHECK_FALSE(b.granted.intersects(c.granted));
  }
  SECTION("a queued request that waits past its timeout is given up") {
    const auto b = manager.request(scripted<TestType>("patient", "rightarm"), {}, RequestOptions{true, 0.05});
    CHECK(b.status == TaskStatus::queued);
    rig.run(40);
    CHECK(manager.status(b.id) == TaskStatus::timed_out);
    CHECK(manager.queued() == 0);
  }
  SECTION("a precondition that is false refuses it, saying which") {
    auto task = scripted<TestType>("careful", "base");
    task->require(make_condition<TestType>("floor-is-dry", [](const ConditionContext<TestType>&) { return false; }));
    const auto b = manager.request(task);
    CHECK_FALSE(b);
    CHECK_THAT(b.reason, Catch::Contains("precondition") && Catch::Contains("floor-is-dry"));
  }
  SECTION("bad parameters are refused, never queued") {
    const auto b =
        manager.request(scripted<TestType>("typo", "base"), params({{"tickz", 3L}}), RequestOptions{true, 10});
    CHECK(b.status == TaskStatus::refused);
    CHECK_THAT(b.reason, Catch::Contains("no parameter 'tickz'"));
    CHECK(manager.queued() == 0);
  }
}

TEST_CASE("the tick ends runs for every reason and always releases their chains", "[exec][tick]") {
  using R = test::Humanoid26;
  Rig<R> rig;
  auto& manager = rig.manager;
  const ChainId head = rig.chain("head"), base = rig.chain("base");

  SECTION("completion") {
    const auto a = manager.request(scripted<R>("nod", "head"), params({{"ticks", 3L}, {"value", 2.0}}));
    REQUIRE(a);
    rig.run(4);
    CHECK(manager.status(a.id) == TaskStatus::completed);
    CHECK(manager.outputs(a.id).number("value") == 3.0);
    CHECK(manager.chains_in_use().empty());
  }
  SECTION("its own failure") {
    const auto a = manager.request(scripted<R>("nod", "head"), params({{"ticks", 3L}, {"fail", true}}));
    rig.run(4);
    CHECK(manager.status(a.id) == TaskStatus::failed);
    CHECK(manager.reason(a.id) == "scripted failure");
    CHECK(manager.chains_in_use().empty());
  }
  SECTION("an incondition that stops holding") {
    bool fine = true;
    auto task = scripted<R>("look", "head");
    task->maintain(make_condition<R>("person-in-view", [&](const ConditionContext<R>&) { return fine; }));
    const auto a = manager.request(task, params({{"ticks", 0L}}));
    REQUIRE(a);
    rig.run(5);
    CHECK(manager.status(a.id) == TaskStatus::running);
    fine = false;
    rig.run(1);
    CHECK(manager.status(a.id) == TaskStatus::failed);
    CHECK_THAT(manager.reason(a.id), Catch::Contains("person-in-view"));
    CHECK(manager.holder(head) == 0);
  }
  SECTION("a command outside its chains") {
    const int arm_joint = test::model<R>().chains[rig.chain("rightarm")].joints[0];
    const auto a = manager.request(scripted<R>("sneaky", "head"),
                                   params({{"ticks", 0L}, {"stray", static_cast<long>(arm_joint)}}));
    rig.run(2);
    CHECK(manager.status(a.id) == TaskStatus::failed);
    CHECK_THAT(manager.reason(a.id),
               Catch::Contains("outside its granted chains") && Catch::Contains("r_shoulder_pitch"));
    CHECK(manager.chains_in_use().empty());
  }
  SECTION("preempt and force-quit by id") {
    const auto a = manager.request(scripted<R>("look", "head"), params({{"ticks", 0L}}));
    const auto b = manager.request(scripted<R>("turn", "base"), params({{"ticks", 0L}}));
    REQUIRE(a);
    REQUIRE(b);
    CHECK(manager.preempt(a.id));
    CHECK(manager.force_quit(b.id));
    rig.run(1);
    CHECK(manager.status(a.id) == TaskStatus::preempted);
    CHECK(manager.status(b.id) == TaskStatus::force_quit);
    CHECK(manager.holder(head) == 0);
    CHECK(manager.holder(base) == 0);
    CHECK_FALSE(manager.force_quit(b.id));  // not running any more
    CHECK_FALSE(manager.force_quit(12345));
  }
  // Whatever ended, the log has its admission (with the chains) and its ending.
  std::map<TaskId, int> admitted, ended;
  manager.log().for_each([&](const LogEntry& e) {
    if (e.event == LogEvent::admitted) ++admitted[e.task];
    if (e.event == LogEvent::ended) ++ended[e.task];
  });
  for (const auto& [id, n] : admitted) {
    CHECK(n == 1);
    CHECK(ended[id] <= 1);
  }
}

TEMPLATE_TEST_CASE("preempt and force-quit from another thread, while the loop ticks, end the runs at a later tick",
                   "[exec][threads]", TASKMATRIX_TEST_ROBOTS) {
  Rig<TestType> rig;
  auto& manager = rig.manager;
  const auto a = manager.request(scripted<TestType>("look", "head"), params({{"ticks", 0L}}));
  const auto b = manager.request(scripted<TestType>("turn", "base"), params({{"ticks", 0L}}));
  REQUIRE(a);
  REQUIRE(b);
  rig.run(2);  // the control thread is this one
  std::atomic<bool> go{false};
  std::atomic<int> accepted{0}, refused{0};
  std::thread other([&] {
    while (!go) std::this_thread::yield();
    accepted += manager.preempt(a.id) ? 1 : 0;
    accepted += manager.force_quit(b.id) ? 1 : 0;
    refused += manager.preempt(0) ? 0 : 1;                   // never issued
    refused += manager.force_quit(TaskId{1} << 40) ? 0 : 1;  // not issued yet
  });
  go = true;
  for (int i = 0; i < 200; ++i) rig.cycle();  // ticking all along
  other.join();
  rig.run(1);
  CHECK(accepted == 2);
  CHECK(refused == 2);
  CHECK(manager.status(a.id) == TaskStatus::preempted);
  CHECK(manager.status(b.id) == TaskStatus::force_quit);
  CHECK(manager.chains_in_use().empty());
}

TEST_CASE("requests and queries from another thread, while the loop ticks, see the runs as the loop does",
          "[exec][threads]") {
  using R = test::Humanoid26;
  Rig<R> rig;
  auto& manager = rig.manager;
  const ChainId head = rig.chain("head");
  const auto look = manager.request(scripted<R>("look", "head"), params({{"ticks", 0L}}));  // runs until stopped
  REQUIRE(look);
  rig.run(2);  // the control thread is this one
  std::atomic<bool> done{false};
  std::string failures;  // what the other thread saw wrong, read after join
  auto expect = [&](bool ok, const std::string& what) {
    if (!ok) failures += what + "\n";
  };
  auto wait_for = [&](TaskId id, TaskStatus wanted) {
    for (int i = 0; i < 20000 && manager.status(id) != wanted; ++i)
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    return manager.status(id) == wanted;
  };
  std::thread other([&] {
    expect(manager.status(look.id) == TaskStatus::running, "look is running");
    expect(manager.holder(head) == look.id, "look holds the head");
    expect(manager.chains_in_use().contains(head), "the head is in use");
    expect(manager.running() == 1, "one run");
    bool seen = false;
    manager.for_each_running([&](TaskId id, const std::string& name, ChainSet, TaskId) {
      seen = seen || (id == look.id && name == "look");
    });
    expect(seen, "for_each_running lists look");
    const auto refused = manager.request(scripted<R>("nod", "head"), params({{"ticks", 3L}}));
    expect(refused.status == TaskStatus::refused, "nod refused while look holds the head");
    expect(refused.reason.find("look") != std::string::npos, "the refusal names look: " + refused.reason);
    expect(manager.status(refused.id) == TaskStatus::refused, "the refusal is remembered");
    RequestOptions queue;
    queue.queue = true;
    const auto waiting = manager.request(scripted<R>("nod", "head"), params({{"ticks", 3L}}), queue);
    expect(waiting.status == TaskStatus::queued, "a queued request answers queued");
    expect(manager.status(waiting.id) == TaskStatus::queued && manager.queued() == 1, "it is seen waiting");
    expect(manager.preempt(look.id), "preempt accepted");
    expect(wait_for(look.id, TaskStatus::preempted), "look ends preempted");
    expect(manager.reason(look.id) == "preempted", "its reason: " + manager.reason(look.id));
    expect(wait_for(waiting.id, TaskStatus::completed), "the queued nod runs and completes");
    const auto nod = manager.request(scripted<R>("nod", "head"), params({{"ticks", 3L}}));
    expect(nod.status == TaskStatus::running && nod.granted.contains(head), "a nod admitted with the head");
    expect(wait_for(nod.id, TaskStatus::completed), "the nod completes");
    expect(manager.holder(head) == 0 && manager.idle(), "nothing left");
    done = true;
  });
  for (int i = 0; i < 200000 && !done; ++i) rig.cycle();  // ticking all along
  other.join();
  CHECK(failures.empty());
  INFO(failures);
  CHECK(done);
  CHECK(manager.status(look.id) == TaskStatus::preempted);
}

TEST_CASE("request() from another thread while nobody services answers queued after answer_wait", "[exec][threads]") {
  using R = test::Humanoid26;
  ManagerOptions options;
  options.answer_wait = 0.05;
  Rig<R> rig(0.002, options);
  rig.run(1);  // the control thread is this one
  Admission answer;
  std::thread other([&] { answer = rig.manager.request(scripted<R>("nod", "head"), params({{"ticks", 3L}})); });
  other.join();
  CHECK(answer.status == TaskStatus::queued);
  CHECK_THAT(answer.reason, Catch::Contains("had not taken it after 0.050 s"));
  CHECK(rig.manager.status(answer.id) == TaskStatus::queued);
  rig.run(6);  // service() takes it after all
  CHECK(rig.manager.status(answer.id) == TaskStatus::completed);
}

namespace {
// Posts `messages` user messages in its first step (an outbox holds Outbox::capacity).
template <class R>
class Chatty final : public Task<R> {
public:
  explicit Chatty(int messages) : Task<R>("chatty", TaskClass::procedural, "head", ParameterSchema{}), n_(messages) {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>&, const Parameters&) const override {
    return std::make_unique<Run>(n_);
  }

private:
  class Run final : public TaskRun<R> {
  public:
    explicit Run(int n) : n_(n) {}
    StepResult step(TaskContext<R>& context, GuardedCommand<R>&, Outbox& outbox) override {
      for (int i = 0; i < n_; ++i) outbox.post(MessageKind::user, context.time, "hello");
      return StepResult::running();
    }

  private:
    int n_;
  };
  int n_;
};
}  // namespace

TEMPLATE_TEST_CASE("a run whose messages overflow its outbox ends failed, saying so; none is dropped silently",
                   "[exec][faults]", TASKMATRIX_TEST_ROBOTS) {
  Rig<TestType> rig;
  const auto fits = rig.manager.request(std::make_shared<Chatty<TestType>>(static_cast<int>(Outbox::capacity)));
  REQUIRE(fits);
  rig.run(3);
  CHECK(rig.manager.status(fits.id) == TaskStatus::running);  // a full outbox is fine
  REQUIRE(rig.manager.preempt(fits.id));
  rig.run(1);
  const auto overflows =
      rig.manager.request(std::make_shared<Chatty<TestType>>(static_cast<int>(Outbox::capacity) + 3));
  REQUIRE(overflows);
  rig.run(1);
  CHECK(rig.manager.status(overflows.id) == TaskStatus::failed);
  CHECK_THAT(rig.manager.reason(overflows.id), Catch::Contains("posted 3 messages more than its outbox holds (16)"));
  CHECK(rig.manager.chains_in_use().empty());
}

TEMPLATE_TEST_CASE("the history of ended runs is a bounded ring; ids are 64-bit", "[exec]", TASKMATRIX_TEST_ROBOTS) {
  ManagerOptions options;
  options.history_capacity = 4;
  Rig<TestType> rig(0.002, options);
  std::vector<TaskId> ids;
  for (int i = 0; i < 10; ++i) {
    const auto a = rig.manager.request(scripted<TestType>("nod", "head"), params({{"ticks", 1L}}));
    REQUIRE(a);
    ids.push_back(a.id);
    rig.run(3);
  }
  for (int i = 0; i < 6; ++i) CHECK(rig.manager.status(ids[static_cast<std::size_t>(i)]) == TaskStatus::unknown);
  for (int i = 6; i < 10; ++i) CHECK(rig.manager.status(ids[static_cast<std::size_t>(i)]) == TaskStatus::completed);
  static_assert(sizeof(TaskId) == 8);
}

TEMPLATE_TEST_CASE("stress: random requests, failures and terminations never give a chain two holders",
                   "[exec][stress]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  Rig<TestType> rig(0.002, ManagerOptions{64, 65536, 0.002});
  auto& manager = rig.manager;
  std::mt19937 rng(20261212);
  // Requests over every specific chain, the abstract chains and mixtures of them.
  std::vector<std::string> words;
  for (const auto& chain : m.chains.chains()) words.push_back(chain.name);
  for (const auto& abstract : m.chains.abstract_chains())
    if (!abstract.candidates.empty()) words.push_back(abstract.name);
  std::vector<std::shared_ptr<test::ScriptedTask<TestType>>> tasks;
  for (int i = 0; i < 40; ++i) {
    std::string chains;
    const int terms = 1 + static_cast<int>(rng() % 3);
    std::set<std::string> used;
    for (int t = 0; t < terms; ++t) {
      const auto& w = words[rng() % words.size()];
      if (used.insert(w).second) chains += (chains.empty() ? "" : " ") + w;
    }
    tasks.push_back(scripted<TestType>("t" + std::to_string(i), chains));
  }
  // And macro tasks on two specific chains: two states at once, a third after the first,
  // failures caught or not.
  std::vector<std::shared_ptr<const Task<TestType>>> machines;
  for (int i = 0; i < 12; ++i) {
    const auto& chains = m.chains.chains();
    const std::string one = chains[rng() % chains.size()].name;
    std::string two = one;
    while (two == one) two = chains[rng() % chains.size()].name;
    const long ta = static_cast<long>(1 + rng() % 100), tb = static_cast<long>(1 + rng() % 100);
    machines.push_back(MacroBuilder<TestType>("m" + std::to_string(i))
                           .state("a", scripted<TestType>("a", one))
                           .set("ticks", ta)
                           .set("fail", rng() % 4 == 0)
                           .state("b", scripted<TestType>("b", two))
                           .set("ticks", tb)
                           .state("c", scripted<TestType>("c", one))
                           .set("ticks", 20L)
                           .final()
                           .on_start()
                           .execute("a")
                           .on_start()
                           .execute("b")
                           .on("a", "task-complete")
                           .execute("c")
                           .on("a", "task-failed")
                           .execute("c")
                           .when(rng() % 2 ? "1" : "0")
                           .build());
  }
  std::vector<TaskId> ids;
  std::size_t checks = 0;
  for (int tick = 0; tick < 6000; ++tick) {
    if (tick < 5000 && rng() % 9 == 0) {
      ids.push_back(manager.request(machines[rng() % machines.size()], {}, RequestOptions{rng() % 2 == 0, 0.2}).id);
    } else if (tick < 5000 && rng() % 3 == 0) {
      const auto& task = tasks[rng() % tasks.size()];
      const long ticks = static_cast<long>(1 + rng() % 200);
      const bool fail = rng() % 7 == 0;
      const bool queue = rng() % 2 == 0;
      const auto a = manager.request(task, params({{"ticks", ticks}, {"fail", fail}}),
                                     RequestOptions{queue, 0.002 * static_cast<double>(rng() % 300)});
      ids.push_back(a.id);
    }
    if (rng() % 40 == 0) {  // end a running one from outside
      std::vector<TaskId> alive;
      manager.for_each_running([&](TaskId id, const std::string&, ChainSet, TaskId) { alive.push_back(id); });
      if (!alive.empty()) {
        const TaskId victim = alive[rng() % alive.size()];
        REQUIRE((rng() % 2 ? manager.force_quit(victim) : manager.preempt(victim)));
      }
    }
    rig.cycle();
    // After every tick: no chain (or joint) has two holders, unless one is the macro task the
    // other runs in; a state holds only chains of its machine; the innermost holder is the owner.
    const std::vector<test::Running> running = test::running_runs(manager);
    auto parent_of = [&](TaskId id) {
      for (const auto& r : running)
        if (r.id == id) return r.parent;
      return TaskId{0};
    };
    auto nested = [&](TaskId inner, TaskId outer) {
      for (TaskId p = parent_of(inner); p != 0; p = parent_of(p))
        if (p == outer) return true;
      return false;
    };
    ChainSet all;
    for (std::size_t i = 0; i < running.size(); ++i) {
      for (std::size_t j = i + 1; j < running.size(); ++j) {
        if (nested(running[i].id, running[j].id) || nested(running[j].id, running[i].id)) continue;
        ChainSet conflicts;
        running[i].granted.for_each([&](ChainId c) { conflicts |= m.chains[c].conflicts; });
        REQUIRE_FALSE(conflicts.intersects(running[j].granted));
        ++checks;
      }
      if (running[i].parent == 0)
        all |= running[i].granted;
      else {
        for (const auto& r : running)
          if (r.id == running[i].parent) REQUIRE(r.granted.contains(running[i].granted));
      }
      const bool has_child_on = [&] {
        for (const auto& r : running)
          if (r.parent == running[i].id && r.granted.intersects(running[i].granted)) return true;
        return false;
      }();
      if (!has_child_on) running[i].granted.for_each([&](ChainId c) { REQUIRE(manager.holder(c) == running[i].id); });
    }
    REQUIRE(all == manager.chains_in_use());
  }
  // Then everything drains: nothing waits forever, every run ended and released its chains.
  REQUIRE(rig.run_until([&] { return manager.idle(); }, 2000));
  CHECK(manager.chains_in_use().empty());
  std::map<TaskStatus, int> outcomes;
  for (TaskId id : ids) {
    const TaskStatus status = manager.status(id);
    CHECK(ended(status));
    ++outcomes[status];
  }
  INFO("pairs checked " << checks << "; completed " << outcomes[TaskStatus::completed] << ", failed "
                        << outcomes[TaskStatus::failed] << ", refused " << outcomes[TaskStatus::refused]
                        << ", timed out " << outcomes[TaskStatus::timed_out] << ", force-quit "
                        << outcomes[TaskStatus::force_quit] << ", preempted " << outcomes[TaskStatus::preempted]);
  CHECK(outcomes[TaskStatus::completed] > 100);
  CHECK(outcomes[TaskStatus::failed] > 10);
  CHECK(outcomes[TaskStatus::refused] > 10);
  CHECK(outcomes[TaskStatus::timed_out] > 0);
  CHECK(outcomes[TaskStatus::force_quit] + outcomes[TaskStatus::preempted] > 10);
  // And the log agrees: every admitted run ended exactly once.
  std::map<TaskId, int> admitted, ended_entries;
  manager.log().for_each([&](const LogEntry& e) {
    if (e.event == LogEvent::admitted) ++admitted[e.task];
    if (e.event == LogEvent::ended) ++ended_entries[e.task];
  });
  REQUIRE(manager.log().overwritten() == 0);
  for (const auto& [id, n] : admitted) CHECK(ended_entries[id] == n);
  // The machines ran their states, and some of them ran to the end.
  int states = 0, machines_completed = 0;
  manager.log().for_each([&](const LogEntry& e) {
    if (e.event != LogEvent::ended) return;
    if (e.parent != 0) ++states;
    if (e.name.view().size() > 1 && e.name.view()[0] == 'm' && e.parent == 0 && e.status == TaskStatus::completed)
      ++machines_completed;
  });
  INFO("states ended " << states << ", machines completed " << machines_completed);
  CHECK(states > 50);
  CHECK(machines_completed > 5);
}

TEST_CASE("requests posted from another thread are admitted by service()", "[exec][post]") {
  using R = test::Humanoid26;
  Rig<R> rig;
  TaskId id = 0;
  std::thread interface([&] { id = rig.manager.post(scripted<R>("nod", "head"), params({{"ticks", 3L}})); });
  interface.join();
  CHECK(rig.manager.status(id) == TaskStatus::queued);  // posted, not yet taken: waiting
  rig.run(5);
  CHECK(rig.manager.status(id) == TaskStatus::completed);
}

namespace {
// Tasks that throw where the manager asks them things: their chain request (a std::exception that
// is not a ModelError), or their instantiation (something that is not a std::exception at all).
template <class R>
struct ThrowingRequest final : test::ScriptedTask<R> {
  ThrowingRequest() : test::ScriptedTask<R>("bad-request", "head") {}
  ChainRequest chain_request(const RobotModel<R>&) const override { throw std::runtime_error("no chains today"); }
};
template <class R>
struct ThrowingInstantiate final : test::ScriptedTask<R> {
  ThrowingInstantiate() : test::ScriptedTask<R>("bad-instance", "head") {}
  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>&, const Parameters&) const override { throw 42; }
};
}  // namespace

TEST_CASE("a request that throws is refused alone, holding nothing; the others are admitted", "[exec][post]") {
  using R = test::Humanoid26;
  Rig<R> rig;
  auto& manager = rig.manager;
  SECTION("posted: the bad one refused with the reason, the one posted after it admitted") {
    const TaskId bad = manager.post(std::make_shared<ThrowingRequest<R>>());
    const TaskId good = manager.post(scripted<R>("nod", "head"), params({{"ticks", 3L}}));
    rig.run(5);
    CHECK(manager.status(bad) == TaskStatus::refused);
    CHECK_THAT(manager.reason(bad),
               Catch::Contains("could not be asked for its parameters or chains: no chains today"));
    CHECK(manager.status(good) == TaskStatus::completed);
  }
  SECTION("requested: a precondition that throws refuses it, naming the condition; nothing is taken") {
    auto task = scripted<R>("nod", "head");
    task->require(make_condition<R>(
        "sensor-ok", [](const ConditionContext<R>&) -> bool { throw std::runtime_error("the sensor is unplugged"); }));
    const auto a = manager.request(task);
    CHECK(a.status == TaskStatus::refused);
    CHECK_THAT(a.reason, Catch::Contains("precondition 'sensor-ok' threw: the sensor is unplugged"));
    CHECK(manager.status(a.id) == TaskStatus::refused);
    CHECK(manager.chains_in_use().empty());
    CHECK(manager.request(scripted<R>("nod", "head")));
  }
  SECTION("requested: an instantiation that throws a non-exception is refused, and no chain is taken") {
    const auto a = manager.request(std::make_shared<ThrowingInstantiate<R>>());
    CHECK_FALSE(a);
    CHECK_THAT(a.reason, Catch::Contains("could not be prepared") && Catch::Contains("not a std::exception"));
    CHECK(manager.chains_in_use().empty());
    const auto b = manager.request(scripted<R>("nod", "head"));
    CHECK(b);
  }
}

TEST_CASE("the manager's period is the loop's: taken from the simulator, a mismatch refused or caught",
          "[exec][period]") {
  using R = test::Humanoid26;
  const auto& m = test::model<R>();
  WorldState world;
  KinematicSimulator<R> sim(m, 0.005, Rig<R>::rest_state());

  SECTION("made from the simulator, the manager takes its period") {
    ExecutionManager<R> manager(m, sim, world);
    CHECK(manager.period() == 0.005);
  }
  SECTION("a robot interface with period() (and a step_size() too) gives its period()") {
    struct Interface {
      const KinematicSimulator<R>* sim;
      const RobotState<R>& state() const { return sim->state(); }
      double period() const { return 0.002; }
      double step_size() const { return 0.005; }
    };
    ExecutionManager<R> manager(m, Interface{&sim}, world);
    CHECK(manager.period() == 0.002);
  }
  SECTION("a period given beside a simulator that runs at another is refused, saying both") {
    ManagerOptions options;
    options.period = 0.001;
    CHECK_THROWS_WITH(
        (ExecutionManager<R>(m, sim, world, options)),
        Catch::Contains("0.001") && Catch::Contains("0.005") && Catch::Contains("leave ManagerOptions::period at 0"));
  }
  SECTION("made from a bare state, the manager needs a period: there is no default") {
    CHECK_THROWS_WITH((ExecutionManager<R>(m, sim.state(), world)),
                      Catch::Contains("no control period") && Catch::Contains("ExecutionManager(model, sim, world)"));
  }
  SECTION("ticks at another period end every run with both periods and later requests are refused") {
    ManagerOptions options;
    options.period = 0.001;  // wrong: the loop below runs at the simulator's 5 ms
    ExecutionManager<R> manager(m, sim.state(), world, options);
    auto command = sim.hold();
    const auto a = manager.request(scripted<R>("nod", "head"), params({{"ticks", 100000L}}));
    REQUIRE(a);
    for (int i = 0; i < 9; ++i) {
      manager.service();
      manager.tick(sim.time(), command);
      sim.step(command);
    }
    CHECK(manager.status(a.id) == TaskStatus::running);  // nine ticks: not yet (a short stall is not a mismatch)
    for (int i = 0; i < 3; ++i) {
      manager.service();
      manager.tick(sim.time(), command);
      sim.step(command);
    }
    CHECK(manager.status(a.id) == TaskStatus::failed);
    CHECK_THAT(manager.reason(a.id), Catch::Contains("every 0.005 s") && Catch::Contains("period is 0.001 s"));
    CHECK(manager.chains_in_use().empty());
    const auto b = manager.request(scripted<R>("nod", "head"));
    CHECK_FALSE(b);
    CHECK_THAT(b.reason, Catch::Contains("period is 0.001 s"));
    CHECK_THAT(std::string(manager.period_fault()), Catch::Contains("ticks arrive every 0.005 s"));
  }
  SECTION("ticks at the right period, jitter and a repeated time included, never trip it") {
    ExecutionManager<R> manager(m, sim, world);
    auto command = sim.hold();
    const auto a = manager.request(scripted<R>("nod", "head"), params({{"ticks", 100000L}}));
    REQUIRE(a);
    double t = 0;
    for (int i = 0; i < 200; ++i) {
      manager.tick(t, command);
      if (i % 7 == 0) manager.tick(t, command);  // the same time twice
      t += (i % 3 == 0) ? 0.0074 : 0.0045;       // jitter within half a period
    }
    CHECK(manager.status(a.id) == TaskStatus::running);
    CHECK(manager.period_fault().empty());
  }
}
