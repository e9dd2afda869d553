// Priorities and preemption in the execution manager (issue 16): a higher-priority request that
// asks to preempt takes exactly the chains it needs from lower-priority holders (a machine loses
// only those, hears task-failed from its states there and may recover), equal priorities never
// preempt, the queue admits by priority, waiting requests age so a low one is admitted in the
// end, and a randomized run of a million operations with priorities never gives a chain two
// holders, leaks none, and admits or times out every queued request.
#include "rig.hpp"
#include "scripted_task.hpp"

#include <taskmatrix/mdm/macro_task.hpp>

#include <catch2/catch.hpp>

#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace taskmatrix;
using R = test::Humanoid26;
using test::params;
using test::Rig;
using test::scripted;

namespace {

RequestOptions with_priority(int priority, bool preempt = false, bool queue = false, double timeout = 1e9) {
  RequestOptions options;
  options.queue = queue;
  options.timeout = timeout;
  options.priority = priority;
  options.preempt = preempt;
  return options;
}

// The log entries of `event` for run `id`.
std::vector<LogEntry> entries_of(const ExecutionLog& log, LogEvent event, TaskId id) {
  std::vector<LogEntry> out;
  log.for_each([&](const LogEntry& e) {
    if (e.event == event && e.task == id) out.push_back(e);
  });
  return out;
}

}  // namespace

TEST_CASE("a higher priority that asks to preempt takes exactly the chains it needs; equal priorities never preempt",
          "[exec][priority]") {
  Rig<R> rig;
  auto& manager = rig.manager;
  const auto right = manager.request(scripted<R>("hold-right", "rightarm"), params({{"ticks", 0L}}));
  const auto left = manager.request(scripted<R>("hold-left", "leftarm"), params({{"ticks", 0L}}), with_priority(2));
  REQUIRE(right);
  REQUIRE(left);
  rig.run(3);
  const auto wave = scripted<R>("wave", "rightarm");

  SECTION("a higher priority without preempt waits, as any request does") {
    const auto a = manager.request(wave, params({{"ticks", 10L}}), with_priority(5));
    CHECK(a.status == TaskStatus::refused);
    CHECK(manager.status(right.id) == TaskStatus::running);
  }
  SECTION("a higher priority with preempt preempts the holder of its chain, and only it") {
    const auto a = manager.request(wave, params({{"ticks", 10L}}), with_priority(5, true));
    REQUIRE(a);
    CHECK(a.granted == ChainSet::of(rig.chain("rightarm")));
    CHECK(manager.status(right.id) == TaskStatus::preempted);
    CHECK(manager.reason(right.id) == "preempted by run " + std::to_string(a.id) + " 'wave' (priority 5 over 0)");
    CHECK(manager.status(left.id) == TaskStatus::running);
    CHECK(manager.holder(rig.chain("rightarm")) == a.id);
    const auto marks = entries_of(manager.log(), LogEvent::preempted, right.id);
    REQUIRE(marks.size() == 1);
    CHECK(marks[0].chains == ChainSet::of(rig.chain("rightarm")));
    CHECK_THAT(marks[0].detail.str(), Catch::Contains("by run " + std::to_string(a.id) + " 'wave'"));
    REQUIRE(rig.run_until([&] { return ended(manager.status(a.id)); }, 100));
    CHECK(manager.status(a.id) == TaskStatus::completed);
  }
  SECTION("equal and lower priorities never preempt, and say why") {
    const auto same = manager.request(scripted<R>("reach", "leftarm"), {}, with_priority(2, true));
    CHECK(same.status == TaskStatus::refused);
    CHECK_THAT(same.reason, Catch::Contains("it cannot preempt: at priority 2") &&
                                Catch::Contains("what it needs is held by 'hold-left' (#" + std::to_string(left.id) +
                                                ") at priority 2"));
    CHECK_THAT(same.reason, !Catch::Contains("hold-right"));  // only the holders in its way
    const auto lower = manager.request(scripted<R>("reach", "leftarm"), {}, with_priority(1, true));
    CHECK(lower.status == TaskStatus::refused);
    CHECK(manager.status(left.id) == TaskStatus::running);
  }
  SECTION("an abstract chain takes the candidate it can have without preempting a higher holder") {
    const auto a = manager.request(scripted<R>("point", "singlearm"), {}, with_priority(1, true));
    REQUIRE(a);
    CHECK(a.granted == ChainSet::of(rig.chain("rightarm")));  // the left arm's holder has priority 2
    CHECK(manager.status(left.id) == TaskStatus::running);
    CHECK(manager.status(right.id) == TaskStatus::preempted);
  }
  SECTION("the task's own priority is used when the request gives none") {
    auto urgent = scripted<R>("urgent", "rightarm");
    urgent->priority(4);
    RequestOptions options;
    options.preempt = true;
    const auto a = manager.request(urgent, params({{"ticks", 5L}}), options);
    REQUIRE(a);
    CHECK_THAT(manager.reason(right.id), Catch::Contains("(priority 4 over 0)"));
  }
  for (ChainId c = 0; c < test::model<R>().chains.size(); ++c) {
    const TaskId holder = manager.holder(c);
    if (holder != 0) CHECK(manager.status(holder) == TaskStatus::running);
  }
}

TEST_CASE("a preempted machine loses only the chains taken; its state's task-failed lets it recover",
          "[exec][priority][mdm]") {
  Rig<R> rig;
  auto& manager = rig.manager;
  // `work` holds the right arm until stopped; when it fails, `explain` runs on the head, and the
  // machine ends recovered. `look` runs on the head meanwhile and is left alone.
  const auto machine = MacroBuilder<R>("chores")
                           .chains("rightarm head")
                           .state("work", scripted<R>("work", "rightarm"))
                           .set("ticks", 0L)
                           .state("explain", scripted<R>("explain", "head"))
                           .set("ticks", 10L)
                           .final(FinalOutcome::recovered)
                           .on_start()
                           .execute("work")
                           .on("work", "task-failed")
                           .execute("explain")
                           .build();
  const auto m = manager.request(machine);
  REQUIRE(m);
  rig.run(3);
  SECTION("a request for one of its chains takes that chain only") {
    const auto wave =
        manager.request(scripted<R>("wave", "rightarm"), params({{"ticks", 200L}}), with_priority(3, true));
    REQUIRE(wave);
    CHECK(manager.status(m.id) == TaskStatus::running);
    CHECK(manager.chains_in_use() == (ChainSet::of(rig.chain("rightarm")) | ChainSet::of(rig.chain("head"))));
    REQUIRE(rig.run_until([&] { return ended(manager.status(m.id)); }, 200));
    CHECK(manager.status(m.id) == TaskStatus::recovered);
    CHECK_THAT(manager.reason(m.id), Catch::Contains("state 'work' failed: preempted by run " +
                                                     std::to_string(wave.id) + " 'wave' (priority 3 over 0)"));
    CHECK(manager.status(wave.id) == TaskStatus::running);  // never disturbed by the machine's recovery
    const auto marks = entries_of(manager.log(), LogEvent::preempted, m.id);
    REQUIRE(marks.size() == 1);
    CHECK(marks[0].chains == ChainSet::of(rig.chain("rightarm")));
  }
  SECTION("a request for all its chains preempts the machine whole") {
    const auto both = manager.request(scripted<R>("both", "rightarm head"), {}, with_priority(3, true));
    REQUIRE(both);
    CHECK(manager.status(m.id) == TaskStatus::preempted);
    CHECK(manager.holder(rig.chain("head")) == both.id);
  }
  SECTION("a state's priority protects its machine while it runs") {
    const auto guarded = MacroBuilder<R>("guarded")
                             .state("critical", scripted<R>("critical", "leftarm"))
                             .set("ticks", 0L)
                             .state_priority(9)
                             .final()
                             .on_start()
                             .execute("critical")
                             .build();
    const auto g = manager.request(guarded);
    REQUIRE(g);
    rig.run(2);  // its state starts in service()
    const auto a = manager.request(scripted<R>("grab", "leftarm"), {}, with_priority(5, true));
    CHECK(a.status == TaskStatus::refused);
    CHECK_THAT(a.reason, Catch::Contains("priority 9"));
    CHECK(manager.status(g.id) == TaskStatus::running);
  }
  // Whatever ran is stopped, and every chain comes back.
  manager.for_each_running([&](TaskId id, const std::string&, ChainSet, TaskId parent) {
    if (parent == 0) manager.force_quit(id);
  });
  rig.run(2);
  CHECK(manager.running() == 0);
  CHECK(manager.chains_in_use().empty());
}

TEST_CASE("the queue admits by priority, and waiting requests age so that a low one is admitted in the end",
          "[exec][priority][queue]") {
  const auto holder = scripted<R>("holder", "rightarm");
  const auto low = scripted<R>("low", "rightarm");
  const auto high = scripted<R>("high", "rightarm");
  SECTION("a younger, higher-priority request goes first") {
    Rig<R> rig;
    REQUIRE(rig.manager.request(holder, params({{"ticks", 20L}})));
    const auto l = rig.manager.request(low, params({{"ticks", 5L}}), with_priority(0, false, true));
    rig.run(2);
    const auto h = rig.manager.request(high, params({{"ticks", 5L}}), with_priority(3, false, true));
    REQUIRE(l.status == TaskStatus::queued);
    REQUIRE(h.status == TaskStatus::queued);
    REQUIRE(rig.run_until([&] { return rig.manager.status(h.id) == TaskStatus::running; }, 100));
    CHECK(rig.manager.status(l.id) == TaskStatus::queued);
    REQUIRE(rig.run_until([&] { return rig.manager.idle(); }, 200));
    CHECK(rig.manager.status(l.id) == TaskStatus::completed);
  }
  SECTION("a request that waited long enough outranks a fresh one: aging") {
    for (const double aging : {0.0, 0.01}) {
      INFO("aging " << aging << " s a level");
      ManagerOptions options;
      options.aging = aging;
      Rig<R> rig(0.002, options);
      REQUIRE(rig.manager.request(holder, params({{"ticks", 50L}})));  // 0.1 s
      const auto l = rig.manager.request(low, params({{"ticks", 5L}}), with_priority(0, false, true));
      rig.run(45);  // 0.09 s waited: 9 levels at 0.01 s a level
      const auto h = rig.manager.request(high, params({{"ticks", 5L}}), with_priority(3, false, true));
      REQUIRE(rig.run_until(
          [&] {
            return rig.manager.status(l.id) == TaskStatus::running || rig.manager.status(h.id) == TaskStatus::running;
          },
          100));
      if (aging > 0) {
        CHECK(rig.manager.status(l.id) == TaskStatus::running);
        CHECK(rig.manager.status(h.id) == TaskStatus::queued);
      } else {
        CHECK(rig.manager.status(h.id) == TaskStatus::running);
        CHECK(rig.manager.status(l.id) == TaskStatus::queued);
      }
      REQUIRE(rig.run_until([&] { return rig.manager.idle(); }, 200));
    }
  }
  SECTION("a queued request that may preempt does so when its turn comes") {
    Rig<R> rig;
    const auto h = rig.manager.request(holder, params({{"ticks", 0L}}));
    REQUIRE(h);
    // Refused preemption at once (equal priority), it waits; raised by aging it still cannot
    // preempt: aging orders the queue, only the priority given preempts.
    const auto same = rig.manager.request(low, params({{"ticks", 5L}}), with_priority(0, true, true, 0.1));
    REQUIRE(same.status == TaskStatus::queued);
    rig.run(80);
    CHECK(rig.manager.status(same.id) == TaskStatus::timed_out);
    CHECK(rig.manager.status(h.id) == TaskStatus::running);
    const auto up = rig.manager.request(high, params({{"ticks", 5L}}), with_priority(1, true, true));
    CHECK(up);
    CHECK(rig.manager.status(h.id) == TaskStatus::preempted);
  }
}

TEMPLATE_TEST_CASE("stress: a million random operations with priorities never give a chain two holders",
                   "[exec][stress][priority]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  ManagerOptions options{64, 4096, 0.002};
  options.aging = 0.05;
  options.history_capacity = 1 << 20;
  Rig<TestType> rig(0.002, options);
  auto& manager = rig.manager;
  std::mt19937 rng(20261223);
  std::vector<std::string> words;
  for (const auto& chain : m.chains.chains()) words.push_back(chain.name);
  for (const auto& abstract : m.chains.abstract_chains())
    if (!abstract.candidates.empty()) words.push_back(abstract.name);
  std::vector<std::shared_ptr<const Task<TestType>>> tasks;
  for (int i = 0; i < 24; ++i) {
    std::string chains;
    std::set<std::string> used;
    for (int t = 0, terms = 1 + static_cast<int>(rng() % 2); t < terms; ++t) {
      const auto& w = words[rng() % words.size()];
      if (used.insert(w).second) chains += (chains.empty() ? "" : " ") + w;
    }
    tasks.push_back(scripted<TestType>("t" + std::to_string(i), chains));
  }
  for (int i = 0; i < 6; ++i) {  // machines on two chains whose first state may be preempted
    const auto& chains = m.chains.chains();
    const std::string one = chains[rng() % chains.size()].name;
    std::string two = one;
    while (two == one) two = chains[rng() % chains.size()].name;
    tasks.push_back(MacroBuilder<TestType>("m" + std::to_string(i))
                        .state("a", scripted<TestType>("a", one))
                        .set("ticks", static_cast<long>(1 + rng() % 60))
                        .state("b", scripted<TestType>("b", two))
                        .set("ticks", static_cast<long>(1 + rng() % 60))
                        .final()
                        .state("c", scripted<TestType>("c", two))
                        .set("ticks", 5L)
                        .state_priority(static_cast<int>(rng() % 4))
                        .final(FinalOutcome::recovered)
                        .on_start()
                        .execute("a")
                        .on("a", "task-complete")
                        .execute("b")
                        .on("a", "task-failed")
                        .execute("c")
                        .build());
  }
  struct Asked {
    TaskId id;
    bool queued;
  };
  std::vector<Asked> asked;
  long operations = 0, ticks = 0;
  std::size_t pairs = 0;
  while (operations < 1000000) {
    const unsigned op = rng() % 8;
    ++operations;
    if (op < 2) {
      const auto& task = tasks[rng() % tasks.size()];
      RequestOptions request = with_priority(static_cast<int>(rng() % 4), rng() % 3 == 0, rng() % 2 == 0,
                                             rng() % 5 == 0 ? 1e9 : 0.002 * static_cast<double>(rng() % 200));
      const Parameters p = task->name()[0] == 'm'
                               ? Parameters{}
                               : params({{"ticks", static_cast<long>(1 + rng() % 100)}, {"fail", rng() % 11 == 0}});
      const Admission a = manager.request(task, p, request);
      asked.push_back({a.id, a.status == TaskStatus::queued});
    } else if (op == 3 && rng() % 8 == 0) {
      std::vector<TaskId> alive;
      manager.for_each_running([&](TaskId id, const std::string&, ChainSet, TaskId) { alive.push_back(id); });
      if (!alive.empty()) manager.force_quit(alive[rng() % alive.size()]);
    } else {
      rig.cycle();
      ++ticks;
      // After every tick: no chain has two holders outside one machine's nesting; a state holds
      // only chains of its machine; the top-level holders are exactly the chains in use.
      const std::vector<test::Running> running = test::running_runs(manager);
      ChainSet all;
      for (std::size_t i = 0; i < running.size(); ++i) {
        if (running[i].parent != 0) {
          bool inside = false;
          for (const auto& r : running)
            if (r.id == running[i].parent) inside = r.granted.contains(running[i].granted);
          REQUIRE(inside);
          continue;
        }
        all |= running[i].granted;
        ChainSet conflicts;
        running[i].granted.for_each([&](ChainId c) { conflicts |= m.chains[c].conflicts; });
        for (std::size_t j = i + 1; j < running.size(); ++j)
          if (running[j].parent == 0) {
            REQUIRE_FALSE(conflicts.intersects(running[j].granted));
            ++pairs;
          }
      }
      REQUIRE(all == manager.chains_in_use());
    }
  }
  // Everything drains: nothing waits forever, nothing is left holding a chain.
  REQUIRE(rig.run_until([&] { return manager.idle(); }, 20000));
  CHECK(manager.chains_in_use().empty());
  for (ChainId c = 0; c < m.chains.size(); ++c) CHECK(manager.holder(c) == 0);
  std::map<TaskStatus, long> outcomes;
  long queued = 0, queued_admitted = 0;
  for (const auto& a : asked) {
    const TaskStatus status = manager.status(a.id);
    REQUIRE(ended(status));
    ++outcomes[status];
    if (!a.queued) continue;
    ++queued;
    // Every queued request was admitted in the end (and ran to some end) or timed out.
    const bool was_admitted = status != TaskStatus::timed_out;
    CHECK(status != TaskStatus::refused);
    queued_admitted += was_admitted ? 1 : 0;
  }
  INFO("operations " << operations << ", ticks " << ticks << ", pairs checked " << pairs << ", requests "
                     << asked.size() << " (queued " << queued << ", of which admitted " << queued_admitted
                     << "), completed " << outcomes[TaskStatus::completed] << ", preempted "
                     << outcomes[TaskStatus::preempted] << ", recovered " << outcomes[TaskStatus::recovered]
                     << ", timed out " << outcomes[TaskStatus::timed_out]);
  CHECK(outcomes[TaskStatus::preempted] > 500);
  CHECK(outcomes[TaskStatus::recovered] > 20);
  CHECK(outcomes[TaskStatus::timed_out] > 100);
  CHECK(queued_admitted > 1000);
}
