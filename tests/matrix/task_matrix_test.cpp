// The task matrix as a registry: indexed queries agree with a scan, variants chosen by their
// preconditions, references and cycles checked, edits all or nothing, replaced tasks rebound into
// the macro tasks that use them while running ones keep their version.
#include "../exec/rig.hpp"
#include "../exec/scripted_task.hpp"

#include <taskmatrix/matrix/task_matrix.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace taskmatrix;
using test::params;
using test::Rig;
using test::scripted;

namespace {
template <class R>
std::shared_ptr<test::ScriptedTask<R>> tagged(std::string name, std::string chains,
                                              std::initializer_list<const char*> tags) {
  auto task = scripted<R>(std::move(name), std::move(chains));
  for (const char* t : tags) task->tag(t);
  return task;
}

template <class R>
std::vector<std::string> names(const std::vector<const TaskEntry<R>*>& entries) {
  std::vector<std::string> out;
  for (const auto* e : entries) out.push_back(e->task->name());
  return out;
}
}  // namespace

TEMPLATE_TEST_CASE("queries select by kind, tags, class, parameters and chains, indexed, and agree with a scan",
                   "[matrix][query]", TASKMATRIX_TEST_ROBOTS) {
  const auto& m = test::model<TestType>();
  TaskMatrix<TestType> matrix(m);
  matrix.edit([&](MatrixEdit<TestType>& e) {
    e.add_task(tagged<TestType>("grasp-top", "singlehand", {"manipulation"}), "grasp");
    e.add_task(tagged<TestType>("grasp-side", "righthand", {"manipulation", "slow"}), "grasp");
    e.add_task(tagged<TestType>("wave", "rightarm", {"gesture"}));
    e.add_task(tagged<TestType>("walk", "base", {"locomotion"}));
    e.add_task(std::make_shared<test::ScriptedTask<TestType>>("reach", "singlearm base"));
  });
  const auto snapshot = matrix.snapshot();
  CHECK(snapshot->version() == 1);
  CHECK(names<TestType>(snapshot->select(TaskQuery{}.of_kind("grasp"))) ==
        std::vector<std::string>{"grasp-top", "grasp-side"});
  CHECK(names<TestType>(snapshot->select(TaskQuery{}.tagged("manipulation").tagged("slow"))) ==
        std::vector<std::string>{"grasp-side"});
  // "Can run on singlehand": the abstract one and the specific hand that singlehand stands for.
  CHECK(names<TestType>(snapshot->select(TaskQuery{}.on("singlehand"))) ==
        std::vector<std::string>{"grasp-top", "grasp-side"});
  CHECK(names<TestType>(snapshot->select(TaskQuery{}.on("lefthand"))) == std::vector<std::string>{"grasp-top"});
  CHECK(names<TestType>(snapshot->select(TaskQuery{}.on("base"))) == std::vector<std::string>{"walk", "reach"});
  CHECK(names<TestType>(snapshot->select(TaskQuery{}.on("rightarm"))) == std::vector<std::string>{"wave", "reach"});
  CHECK(snapshot->select(TaskQuery{}.with_parameter("ticks")).size() == 5);
  CHECK(snapshot->select(TaskQuery{}.with_parameter("no-such")).empty());
  CHECK(snapshot->select(TaskQuery{}.of_class(TaskClass::procedural).taking(ParameterType::text).tagged("gesture"))
            .size() == 1);
  CHECK(snapshot->select(TaskQuery{}.on("no-such-chain")).empty());

  // Random queries: the indexes give exactly what looking at every task gives.
  std::mt19937 rng(7);
  const std::vector<std::string> kinds{"grasp", "wave", "walk", "reach", "x"},
      tags{"manipulation", "slow", "gesture", "locomotion", "x"},
      chains{"singlehand", "righthand", "lefthand", "rightarm", "leftarm", "singlearm", "base", "head"},
      parameters{"ticks", "fail", "x"};
  for (int i = 0; i < 500; ++i) {
    TaskQuery q;
    if (rng() % 2) q.of_kind(kinds[rng() % kinds.size()]);
    if (rng() % 2) q.tagged(tags[rng() % tags.size()]);
    if (rng() % 2) q.on(chains[rng() % chains.size()]);
    if (rng() % 3 == 0) q.with_parameter(parameters[rng() % parameters.size()]);
    if (rng() % 4 == 0) q.of_class(rng() % 2 ? TaskClass::procedural : TaskClass::macro);
    REQUIRE(snapshot->select(q) == snapshot->select_by_scan(q));
  }
}

TEST_CASE("a request by kind takes the variant whose preconditions hold now", "[matrix][variants]") {
  using R = test::Humanoid26;
  Rig<R> rig;
  TaskMatrix<R> matrix(test::model<R>());
  bool big = false;
  auto for_big = tagged<R>("grasp-two-handed", "righthand", {});
  for_big->require(make_condition<R>("object-is-big", [&](const ConditionContext<R>&) { return big; }));
  auto for_small = tagged<R>("grasp-one-handed", "singlehand", {});
  for_small->require(make_condition<R>("object-is-small", [&](const ConditionContext<R>&) { return !big; }));
  matrix.edit([&](MatrixEdit<R>& e) {
    e.add_task(for_big, "grasp");
    e.add_task(for_small, "grasp");
  });
  const auto snapshot = matrix.snapshot();
  CHECK(snapshot->choose("grasp", rig.sim.state(), rig.world).task->name() == "grasp-one-handed");
  big = true;
  CHECK(snapshot->choose("grasp", rig.sim.state(), rig.world).task->name() == "grasp-two-handed");
  // Its chain held: the variant cannot start, and neither can the other: both reasons are given.
  const ChainSet right = ChainSet::of(rig.chain("righthand"));
  try {
    snapshot->choose("grasp", rig.sim.state(), rig.world, right);
    FAIL("expected no variant");
  } catch (const ModelError& error) {
    CHECK_THAT(error.what(), Catch::Contains("'grasp-two-handed': its chains are not free") &&
                                 Catch::Contains("'grasp-one-handed': precondition 'object-is-small' is false"));
  }
  CHECK_THROWS_WITH(snapshot->choose("juggle", rig.sim.state(), rig.world),
                    Catch::Contains("no task of kind 'juggle'"));
  // And it runs.
  const auto run = rig.manager.request(snapshot->choose("grasp", rig.sim.state(), rig.world).task);
  CHECK(run);
}

TEST_CASE("edits are all or nothing: dangling references, duplicates and cycles change nothing", "[matrix][edit]") {
  using R = test::Humanoid26;
  TaskMatrix<R> matrix(test::model<R>());
  auto ready = make_condition<R>("ready", [](const ConditionContext<R>&) { return true; });
  matrix.edit([&](MatrixEdit<R>& e) {
    e.add_condition(ready);
    EntryInfo info;
    info.origin = {"demo.xml", 12};
    info.uses.push_back({Reference::Kind::condition, "ready"});
    e.add_task(scripted<R>("nod", "head"), {}, info);
  });
  const auto before = matrix.snapshot();
  auto unchanged = [&] {
    const auto now = matrix.snapshot();
    CHECK(now == before);
    CHECK(now->tasks().size() == 1);
    CHECK(now->conditions().size() == 1);
  };
  SECTION("a task naming a missing condition") {
    CHECK_THROWS_WITH(
        matrix.edit([&](MatrixEdit<R>& e) {
          e.add_task(scripted<R>("shake", "head"));
          EntryInfo info;
          info.origin = {"more.xml", 3};
          info.uses.push_back({Reference::Kind::motion, "shake.xml"});
          e.add_task(scripted<R>("shrug", "base"), {}, info);
        }),
        Catch::Contains("task 'shrug' (more.xml:3) uses trajectory set 'shake.xml', which is not in the matrix"));
    unchanged();
  }
  SECTION("removing a condition a task still uses") {
    CHECK_THROWS_WITH(matrix.edit([&](MatrixEdit<R>& e) { e.remove(Reference::Kind::condition, "ready"); }),
                      Catch::Contains("task 'nod' (demo.xml:12) uses condition 'ready'"));
    unchanged();
  }
  SECTION("a duplicate name") {
    CHECK_THROWS_WITH(matrix.edit([&](MatrixEdit<R>& e) { e.add_task(scripted<R>("nod", "base")); }),
                      Catch::Contains("task 'nod' is already in the matrix (from demo.xml:12)"));
    unchanged();
  }
  SECTION("macro tasks that contain themselves") {
    CHECK_THROWS_WITH(matrix.edit([&](MatrixEdit<R>& e) {
      EntryInfo a, b;
      a.uses.push_back({Reference::Kind::task, "b"});
      b.uses.push_back({Reference::Kind::task, "a"});
      e.add_task(scripted<R>("a", "head"), {}, a);
      e.add_task(scripted<R>("b", "head"), {}, b);
    }),
                      Catch::Contains("contain themselves: a -> b -> a"));
    unchanged();
  }
  SECTION("removing what nobody uses works, and bumps the version") {
    matrix.edit([&](MatrixEdit<R>& e) { e.remove(Reference::Kind::task, "nod"); });
    CHECK(matrix.version() == before->version() + 1);
    CHECK(matrix.snapshot()->task("nod") == nullptr);
    CHECK(before->task("nod") != nullptr);  // an old snapshot is untouched
  }
}

TEST_CASE("replacing a task: new requests see it, macro tasks are rebound, running ones keep their version",
          "[matrix][online]") {
  using R = test::Humanoid26;
  Rig<R> rig;
  TaskMatrix<R> matrix(test::model<R>());
  matrix.edit([&](MatrixEdit<R>& e) {
    e.add_task(scripted<R>("look", "head"));
    e.add_task(MacroBuilder<R>("greet")
                   .chains("head base")
                   .state("look", e.current().at("look").task)
                   .set("ticks", 50L)
                   .final()
                   .on_start()
                   .execute("look")
                   .build());
  });
  const auto running = rig.manager.request(matrix.snapshot()->at("greet").task);
  REQUIRE(running);
  rig.run(5);
  // Now "look" is done with the base instead of the head.
  matrix.edit([&](MatrixEdit<R>& e) { e.put_task(scripted<R>("look", "base")); });
  const auto* greet = dynamic_cast<const MacroTask<R>*>(matrix.snapshot()->at("greet").task.get());
  REQUIRE(greet);
  CHECK(greet->states()[0].task == matrix.snapshot()->at("look").task);
  rig.run_until([&] { return ended(rig.manager.status(running.id)); }, 200);
  const auto again = rig.manager.request(matrix.snapshot()->at("greet").task);
  rig.run_until([&] { return ended(rig.manager.status(again.id)); }, 200);
  std::vector<ChainSet> looked;
  rig.manager.log().for_each([&](const LogEntry& e) {
    if (e.event == LogEvent::admitted && e.name == "greet/look") looked.push_back(e.chains);
  });
  REQUIRE(looked.size() == 2);
  CHECK(looked[0] == ChainSet::of(rig.chain("head")));  // the run that had started: the old version
  CHECK(looked[1] == ChainSet::of(rig.chain("base")));  // the new request: the new one
  // A replacement the machine cannot wire is refused, and changes nothing.
  const auto version = matrix.version();
  auto stranger = std::make_shared<test::ScriptedTask<R>>("other", "head");
  CHECK_THROWS_WITH(matrix.edit([&](MatrixEdit<R>& e) {
    e.put_task(MacroBuilder<R>("look").state("x", stranger).final().on_start().execute("x").build());
  }),
                    Catch::Contains("has no parameter 'ticks', which the machine sets"));
  CHECK(matrix.version() == version);
}

TEST_CASE("edits share what they do not touch: random edits keep every index exact and every old snapshot intact",
          "[matrix][edit][persistent]") {
  using R = test::Humanoid26;
  TaskMatrix<R> matrix(test::model<R>());
  std::mt19937 rng(23);
  const std::vector<std::string> chains{"singlehand", "righthand", "lefthand", "rightarm",      "leftarm",
                                        "singlearm",  "base",      "head",     "singlearm base"},
      tags{"a", "b", "c", "d", "e"}, kinds{"k0", "k1", "k2", "k3"};
  auto random_task = [&](const std::string& name) {
    auto task = std::make_shared<test::ScriptedTask<R>>(name, chains[rng() % chains.size()]);
    task->tag(tags[rng() % tags.size()]);
    if (rng() % 2) task->tag(tags[rng() % tags.size()]);
    return task;
  };
  // The expected matrix: names in the order added, with their kinds.
  std::vector<std::pair<std::string, std::string>> expected;
  std::vector<std::pair<std::shared_ptr<const MatrixSnapshot<R>>, std::vector<std::pair<std::string, std::string>>>>
      kept;
  auto listed = [](const MatrixSnapshot<R>& s) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& entry : s.tasks()) out.emplace_back(entry.task->name(), entry.kind);
    return out;
  };
  for (int step = 0; step < 600; ++step) {
    const std::string name = "t" + std::to_string(rng() % 120);
    const auto it = std::find_if(expected.begin(), expected.end(), [&](const auto& e) { return e.first == name; });
    const auto before = matrix.snapshot();
    if (it != expected.end() && rng() % 3 == 0) {
      matrix.edit([&](MatrixEdit<R>& e) { e.remove(Reference::Kind::task, name); });
      expected.erase(it);
    } else {
      const std::string kind = kinds[rng() % kinds.size()];
      matrix.edit([&](MatrixEdit<R>& e) { e.put_task(random_task(name), kind); });
      if (it != expected.end())
        it->second = kind;  // a replaced task keeps its place
      else
        expected.emplace_back(name, kind);
    }
    const auto now = matrix.snapshot();
    REQUIRE(listed(*now) == expected);
    // Entries the edit did not touch are the very objects of the version before.
    for (const auto& entry : before->tasks())
      if (entry.task->name() != name) REQUIRE(now->task(entry.task->name()) == &entry);
    if (step % 50 == 0) kept.emplace_back(now, expected);
    for (int q = 0; q < 10; ++q) {
      TaskQuery query;
      if (rng() % 2) query.of_kind(kinds[rng() % kinds.size()]);
      if (rng() % 2) query.tagged(tags[rng() % tags.size()]);
      if (rng() % 2) query.on(chains[rng() % chains.size()]);
      if (rng() % 4 == 0) query.with_parameter("ticks");
      REQUIRE(names<R>(now->select(query)) == names<R>(now->select_by_scan(query)));
    }
  }
  for (const auto& [snapshot, tasks] : kept) CHECK(listed(*snapshot) == tasks);
}

TEST_CASE(
    "references are checked through the edit's reach: a removal still used, a removal put back, "
    "macro tasks rebound through two levels",
    "[matrix][edit][persistent]") {
  using R = test::Humanoid26;
  TaskMatrix<R> matrix(test::model<R>());
  matrix.edit([&](MatrixEdit<R>& e) {
    e.add_task(scripted<R>("look", "head"));
    e.add_task(MacroBuilder<R>("inner")
                   .chains("head")
                   .state("look", e.current().at("look").task)
                   .set("ticks", 5L)
                   .final()
                   .on_start()
                   .execute("look")
                   .build());
    e.add_task(MacroBuilder<R>("outer")
                   .chains("head")
                   .state("inner", e.current().at("inner").task)
                   .final()
                   .on_start()
                   .execute("inner")
                   .build());
  });
  const auto before = matrix.snapshot();
  CHECK_THROWS_WITH(matrix.edit([&](MatrixEdit<R>& e) { e.remove(Reference::Kind::task, "look"); }),
                    Catch::Contains("task 'inner' (C++) uses task 'look', which is not in the matrix"));
  CHECK(matrix.snapshot() == before);
  // Removed and put back in one edit: nothing dangles.
  matrix.edit([&](MatrixEdit<R>& e) {
    e.remove(Reference::Kind::task, "look");
    e.put_task(scripted<R>("look", "head"));
  });
  const auto now = matrix.snapshot();
  const auto& outer = dynamic_cast<const MacroTask<R>&>(*now->at("outer").task);
  const auto& inner = dynamic_cast<const MacroTask<R>&>(*outer.states()[0].task);
  CHECK(outer.states()[0].task == now->at("inner").task);
  CHECK(inner.states()[0].task == now->at("look").task);
  CHECK(now->at("look").task != before->at("look").task);
  // The look at the end of the list now: it was removed, then added.
  std::vector<std::string> order;
  for (const auto& entry : now->tasks()) order.push_back(entry.task->name());
  CHECK(order == std::vector<std::string>{"inner", "outer", "look"});
}
