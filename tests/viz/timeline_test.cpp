// Pictures of what ran: the execution log as an SVG timeline (rows per chain, a bar per run and
// chain, macro reservations, end caps, message marks, escaping) and macro tasks as Graphviz DOT
// (states, final states, execute and terminate edges, guards, nested machines, rendering by `dot`).
#include "../exec/rig.hpp"
#include "../exec/scripted_task.hpp"
#include "../temp_dir.hpp"

#include <taskmatrix/viz/graphviz.hpp>
#include <taskmatrix/viz/timeline_svg.hpp>

#include <catch2/catch.hpp>
#include <pugixml.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

using namespace taskmatrix;
using test::params;
using test::Rig;
using test::scripted;

namespace {

// The look-and-roll machine: `look` runs until stopped and says goal-achieved at its 30th tick,
// which (guarded) starts `roll`; when `roll` completes, `look` is terminated and the machine ends.
template <class R>
std::shared_ptr<const MacroTask<R>> look_and_roll() {
  return MacroBuilder<R>("look-and-roll")
      .state("look", scripted<R>("look", "head"))
      .set("ticks", 0L)
      .set("goal-at", 30L)
      .state("roll", scripted<R>("roll", "base"))
      .set("ticks", 60L)
      .final()
      .on_start()
      .execute("look")
      .on("look", "goal-achieved")
      .execute("roll")
      .when("failures < 1")
      .on("roll", "task-complete")
      .terminate("look")
      .build();
}

const std::string odd_name = "wave <&> \"hi\"";

// The `g` of `kind` (run, reservation, message) for task `id` on chain `chain`.
pugi::xml_node group_of(const pugi::xml_document& doc, const char* kind, TaskId id, const std::string& chain) {
  for (const auto& found : doc.select_nodes((std::string("//g[@class='") + kind + "']").c_str())) {
    const pugi::xml_node g = found.node();
    if (g.attribute("data-task").as_uint() == id && chain == g.attribute("data-chain").value()) return g;
  }
  return {};
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEMPLATE_TEST_CASE(
    "the timeline has a row per chain, a bar per run and chain, reservations, end caps and message marks",
    "[viz][timeline]", TASKMATRIX_TEST_ROBOTS) {
  Rig<TestType> rig;
  auto& manager = rig.manager;
  const ChainTable& table = test::model<TestType>().chains;

  // Two tasks at once on different chains, one of which fails; a machine with two states and a
  // goal-achieved message; and a run that never ends.
  const auto wave = manager.request(scripted<TestType>(odd_name, "rightarm"),
                                    params({{"ticks", 120L}, {"say", std::string("hello")}, {"say-at", 40L}}));
  const auto point = manager.request(scripted<TestType>("point", "leftarm"), params({{"ticks", 60L}, {"fail", true}}));
  const auto machine = manager.request(look_and_roll<TestType>());
  const auto hold = manager.request(scripted<TestType>("hold", "righthand"), params({{"ticks", 0L}}));
  REQUIRE(wave);
  REQUIRE(point);
  REQUIRE(machine);
  REQUIRE(hold);
  REQUIRE(rig.run_until(
      [&] {
        return ended(manager.status(wave.id)) && ended(manager.status(point.id)) && ended(manager.status(machine.id));
      },
      2000));
  REQUIRE(manager.status(point.id) == TaskStatus::failed);
  REQUIRE(manager.status(machine.id) == TaskStatus::completed);
  REQUIRE(manager.status(hold.id) == TaskStatus::running);
  const ExecutionLog& log = manager.log();

  const std::string svg = timeline_svg(log, table, {1000, 30, "timeline <test>"});
  write_timeline_svg_file(taskmatrix::test::tmp_dir() + "/timeline_" + std::string(TestType::name) + ".svg", log, table,
                          {1000, 30, "timeline <test>"});

  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_string(svg.c_str());
  INFO(parsed.description());
  REQUIRE(parsed);
  REQUIRE(std::string(doc.document_element().name()) == "svg");

  SECTION("one row label per chain of the robot") {
    std::multiset<std::string> labels, names;
    for (const auto& found : doc.select_nodes("//text[@class='chain-label']"))
      labels.insert(found.node().child_value());
    for (const auto& chain : table.chains()) names.insert(chain.name);
    CHECK(labels == names);
  }

  SECTION(
      "a bar for every admitted run and chain, titled with the task's name; a band for a macro task's reservation") {
    std::set<TaskId> machines;
    log.for_each([&](const LogEntry& e) {
      if (e.parent != 0) machines.insert(e.parent);
    });
    CHECK(machines == std::set<TaskId>{machine.id});
    std::size_t pairs = 0;
    log.for_each([&](const LogEntry& e) {
      if (e.event != LogEvent::admitted) return;
      e.chains.for_each([&](ChainId c) {
        const std::string chain = table[c].name;
        const bool macro = machines.count(e.task) > 0;
        const pugi::xml_node g = group_of(doc, macro ? "reservation" : "run", e.task, chain);
        INFO(e.name.str() << " on " << chain);
        REQUIRE(g);
        CHECK_THAT(g.child("title").child_value(), Catch::Contains(e.name.str()));
        CHECK(g.attribute("data-name").value() == e.name.str());
        if (macro) {
          CHECK(g.find_child_by_attribute("rect", "fill", "url(#tm-hatch)"));
        } else {
          CHECK(g.find_child_by_attribute("rect", "class", "bar"));
          ++pairs;
        }
      });
    });
    CHECK(pairs == doc.select_nodes("//rect[@class='bar']").size());
    CHECK(pairs == 5);  // wave, point, hold and the machine's two states, one chain each
  }

  SECTION("the ending shows: a red cap for failed, a grey one for force-quit, an open bar for a run that never ended") {
    const pugi::xml_node failed = group_of(doc, "run", point.id, table[rig.chain("leftarm")].name);
    REQUIRE(failed);
    CHECK(std::string(failed.attribute("data-status").value()) == "failed");
    CHECK(failed.find_child_by_attribute("rect", "class", "end end-failed"));
    CHECK_THAT(failed.child("title").child_value(), Catch::Contains("scripted failure"));

    TaskId look = 0;
    double last = 0;
    log.for_each([&](const LogEntry& e) {
      if (e.event == LogEvent::admitted && e.name == "look-and-roll/look") look = e.task;
      last = std::max(last, e.time);
    });
    const pugi::xml_node stopped = group_of(doc, "run", look, table[rig.chain("head")].name);
    REQUIRE(stopped);
    CHECK(stopped.find_child_by_attribute("rect", "class", "end end-force-quit"));

    const pugi::xml_node open = group_of(doc, "run", hold.id, table[rig.chain("righthand")].name);
    REQUIRE(open);
    CHECK(std::string(open.attribute("data-status").value()) == "running");
    CHECK(open.attribute("data-end").as_double() == Approx(last).margin(1e-6));
    CHECK_FALSE(open.find_child_by_attribute("rect", "class", "end end-failed"));
  }

  SECTION("a mark for each message on the sender's rows, with a tooltip naming the task, the message and its detail") {
    std::size_t messages = 0;
    bool goal = false, user = false;
    log.for_each([&](const LogEntry& e) {
      if (e.event != LogEvent::message) return;
      e.chains.for_each([&](ChainId c) {
        const pugi::xml_node g = group_of(doc, "message", e.task, table[c].name);
        INFO(e.name.str() << " says " << message_name(e.message));
        REQUIRE(g);
        CHECK(std::string(g.attribute("data-kind").value()) == message_name(e.message));
        CHECK_THAT(g.child("title").child_value(), Catch::Contains(e.name.str()));
        goal = goal || e.message == MessageKind::goal_achieved;
        user = user || (e.message == MessageKind::user &&
                        std::string(g.child("title").child_value()).find("'hello'") != std::string::npos);
        ++messages;
      });
    });
    CHECK(goal);
    CHECK(user);
    CHECK(messages == doc.select_nodes("//g[@class='message']").size());
    CHECK(doc.select_nodes("//g[@class='message'][@data-kind='goal-achieved']/polygon").size() == 1);
    CHECK(doc.select_nodes("//g[@class='message'][@data-kind='user']/circle").size() == 1);
  }

  SECTION("names with XML's special characters are escaped") {
    CHECK(svg.find(odd_name) == std::string::npos);
    CHECK(svg.find("wave &lt;&amp;&gt; &quot;hi&quot;") != std::string::npos);
    CHECK(svg.find("timeline &lt;test&gt;") != std::string::npos);
    const pugi::xml_node g = group_of(doc, "run", wave.id, table[rig.chain("rightarm")].name);
    REQUIRE(g);
    CHECK(std::string(g.attribute("data-name").value()) == odd_name);  // and read back as written
    CHECK_THAT(g.child("title").child_value(), Catch::Contains(odd_name));
  }

  SECTION("a legend and a time axis in seconds") {
    CHECK(doc.select_node("//g[@class='legend']"));
    CHECK(doc.select_nodes("//text[@class='tick']").size() >= 2);
    CHECK(std::stod(doc.select_node("//text[@class='tick']").node().child_value()) == 0.0);  // the log starts at 0 s
    CHECK(doc.select_node("//text[@class='axis-label']"));
  }

  SECTION("the file writer names the path it cannot write") {
    const std::string bad = taskmatrix::test::tmp_dir() + "/no-such-folder/timeline.svg";
    CHECK_THROWS_AS(write_timeline_svg_file(bad, log, table), std::runtime_error);
    CHECK_THROWS_WITH(write_timeline_svg_file(bad, log, table), Catch::Contains(bad));
    std::ostringstream out;
    write_timeline_svg(out, log, table, {1000, 30, "timeline <test>"});
    CHECK(out.str() == svg);
  }
}

TEST_CASE("the timeline stays well-formed for odd logs: empty, overwritten, cut UTF-8 and control characters",
          "[viz][timeline]") {
  using R = test::Humanoid26;
  const ChainTable& table = test::model<R>().chains;
  const auto parses = [](const std::string& svg) {
    pugi::xml_document doc;
    return static_cast<bool>(doc.load_string(svg.c_str()));
  };
  CHECK(parses(timeline_svg(ExecutionLog(4), table)));

  ExecutionLog log(3);  // the first admission is lost to the ring
  auto add = [&](double time, LogEvent event, TaskId task, std::string_view name) -> LogEntry& {
    LogEntry& e = log.append();
    e.time = time;
    e.event = event;
    e.task = task;
    e.name.assign(name);
    return e;
  };
  add(0.0, LogEvent::admitted, 1, "lost").chains = ChainSet::of(table.at("head"));
  LogEntry& said = add(0.5, LogEvent::message, 2, "caf\xC3\xA9 \x01 t\xC3");  // a name cut inside a character
  said.chains = ChainSet::of(table.at("base"));
  said.detail.assign("a < b && c > d");
  add(0.2, LogEvent::admitted, 2, "caf\xC3\xA9 \x01 t\xC3").chains = ChainSet::of(table.at("base"));
  LogEntry& end = add(1.0, LogEvent::ended, 1, "lost");
  end.chains = ChainSet::of(table.at("head"));
  end.status = TaskStatus::preempted;
  REQUIRE(log.overwritten() == 1);

  const std::string svg = timeline_svg(log, table, {});
  pugi::xml_document doc;
  REQUIRE(doc.load_string(svg.c_str()));
  CHECK(svg.find("overwritten") != std::string::npos);
  const auto lost = doc.select_node("//g[@class='run'][@data-task='1']").node();
  REQUIRE(lost);
  CHECK(lost.find_child_by_attribute("rect", "class", "end end-preempted"));
  CHECK_THAT(lost.child("title").child_value(), Catch::Contains("before"));
  CHECK(svg.find("caf\xC3\xA9   t\xEF\xBF\xBD") != std::string::npos);  // control -> space, cut byte -> U+FFFD
  CHECK(svg.find("a &lt; b &amp;&amp; c &gt; d") != std::string::npos);
}

TEST_CASE("a macro task that ended recovered has its own end cap and legend entry, with the failure in its title",
          "[viz][timeline][outcome]") {
  using R = test::Humanoid26;
  Rig<R> rig;
  const ChainTable& table = test::model<R>().chains;
  const auto machine = MacroBuilder<R>("pick")
                           .state("grasp", scripted<R>("grasp", "righthand"))
                           .set("fail", true)
                           .state("retreat", scripted<R>("retreat", "righthand"))
                           .final(FinalOutcome::recovered)
                           .on_start()
                           .execute("grasp")
                           .on("grasp", "task-failed")
                           .execute("retreat")
                           .build();
  const auto a = rig.manager.request(machine);
  REQUIRE(a);
  REQUIRE(rig.run_until([&] { return ended(rig.manager.status(a.id)); }, 200));
  REQUIRE(rig.manager.status(a.id) == TaskStatus::recovered);
  const std::string svg = timeline_svg(rig.manager.log(), table, {1000, 30, "recovered"});
  pugi::xml_document doc;
  REQUIRE(doc.load_string(svg.c_str()));
  const pugi::xml_node band = group_of(doc, "reservation", a.id, table[rig.chain("righthand")].name);
  REQUIRE(band);
  CHECK(std::string(band.attribute("data-status").value()) == "recovered");
  CHECK(band.find_child_by_attribute("rect", "class", "end end-recovered"));
  CHECK_THAT(band.child("title").child_value(), Catch::Contains("recovered at 'retreat' from: state 'grasp' failed"));
  bool listed = false;
  for (const auto& text : doc.select_nodes("//g[@class='legend']//text"))
    listed = listed || std::string(text.node().child_value()) == "recovered";
  CHECK(listed);
  // A log with no recovered run keeps the legend as it was.
  CHECK(timeline_svg(ExecutionLog(4), table).find(">recovered<") == std::string::npos);
}

TEST_CASE("a preemption is marked on the rows the run lost, saying who preempted it", "[viz][timeline][priority]") {
  using R = test::Humanoid26;
  Rig<R> rig;
  const ChainTable& table = test::model<R>().chains;
  const auto low = rig.manager.request(scripted<R>("hold", "rightarm"), params({{"ticks", 0L}}));
  REQUIRE(low);
  rig.run(5);
  RequestOptions options;
  options.priority = 5;
  options.preempt = true;
  const auto high = rig.manager.request(scripted<R>("wave", "rightarm"), params({{"ticks", 5L}}), options);
  REQUIRE(high);
  rig.run(10);
  const std::string svg = timeline_svg(rig.manager.log(), table, {1000, 30, "preemption"});
  pugi::xml_document doc;
  REQUIRE(doc.load_string(svg.c_str()));
  const pugi::xml_node mark = group_of(doc, "preemption", low.id, table[rig.chain("rightarm")].name);
  REQUIRE(mark);
  CHECK_THAT(mark.child("title").child_value(),
             Catch::Contains("hold (#" + std::to_string(low.id) + "): lost these chains") &&
                 Catch::Contains("preempted by run " + std::to_string(high.id) + " 'wave' (priority 5 over 0)"));
  bool listed = false;
  for (const auto& text : doc.select_nodes("//g[@class='legend']//text"))
    listed = listed || std::string(text.node().child_value()).rfind("preempted (", 0) == 0;
  CHECK(listed);
}

TEST_CASE("a macro task as Graphviz DOT: states, final states, execute and terminate edges, guards, nested machines",
          "[viz][graphviz]") {
  using R = test::Humanoid26;
  const auto machine = look_and_roll<R>();
  const std::string dot = graphviz(*machine);
  INFO(dot);
  CHECK_THAT(dot, Catch::StartsWith("digraph \"look-and-roll\" {"));
  CHECK_THAT(dot, Catch::Contains("\"start\" [shape=point"));
  CHECK_THAT(dot, Catch::Contains("\"look\" [label=\"look\\n(look)\""));
  CHECK_THAT(dot, Catch::Contains("\"roll\" [label=\"roll\\n(roll)\", tooltip=\"chains: base\", peripheries=2];"));
  CHECK_THAT(dot, !Catch::Contains("\"look\" [label=\"look\\n(look)\", tooltip=\"chains: head\", peripheries=2"));
  const auto ends_recovered = MacroBuilder<R>("m")
                                  .state("try", scripted<R>("try", "head"))
                                  .state("give-up", scripted<R>("rest", "head"))
                                  .final(FinalOutcome::recovered)
                                  .on_start()
                                  .execute("try")
                                  .on("try", "task-failed")
                                  .execute("give-up")
                                  .build();
  CHECK_THAT(graphviz(*ends_recovered), Catch::Contains("\"give-up\" [label=\"give-up\\n(rest)\\nends: recovered\""));
  CHECK_THAT(dot, Catch::Contains("\"start\" -> \"look\" [label=\"\"];"));
  CHECK_THAT(dot, Catch::Contains("\"look\" -> \"roll\" [label=\"goal-achieved [failures < 1]\"];"));
  CHECK_THAT(dot, Catch::Contains("\"roll\" -> \"look\" [label=\"terminate on task-complete\", style=dashed"));
  std::ostringstream out;
  write_graphviz(out, *machine);
  CHECK(out.str() == dot);
  const auto outer = MacroBuilder<R>("outer")
                         .state("say-hi", scripted<R>("greet \"loudly\"", "rightarm"))
                         .state("inner", machine)
                         .final()
                         .on_start()
                         .execute("say-hi")
                         .on("say-hi", "task-complete")
                         .execute("inner")
                         .on("inner", "task-failed")
                         .terminate("say-hi")
                         .when("t > 2")
                         .build();
  const auto quoting = MacroBuilder<R>("a \"quoted\" machine")
                           .state("say \"hi\"\\", scripted<R>("greet", "head"))
                           .final()
                           .on_start()
                           .execute("say \"hi\"\\")
                           .build();

  SECTION("a C++ guard (when(callable)) is drawn as such, beside the message") {
    const auto guarded = MacroBuilder<R>("guarded")
                             .state("say-hi", scripted<R>("greet", "rightarm"))
                             .state("again", scripted<R>("greet", "rightarm"))
                             .final()
                             .on_start()
                             .execute("say-hi")
                             .on("say-hi", "task-complete")
                             .execute("again")
                             .when([](const GuardVariables& v) { return v.t() > 1; })
                             .build();
    const std::string drawn = graphviz(*guarded);
    INFO(drawn);
    CHECK_THAT(drawn, Catch::Contains("\"say-hi\" -> \"again\" [label=\"task-complete [C++ guard]\"];"));
    CHECK_THAT(drawn, Catch::Contains("\"start\" -> \"say-hi\" [label=\"\"];"));
  }
  SECTION("quotes are escaped, and a nested machine is a cluster with prefixed names") {
    const std::string nested = graphviz(*outer);
    INFO(nested);
    CHECK_THAT(nested, Catch::Contains("\"say-hi\" [label=\"say-hi\\n(greet \\\"loudly\\\")\""));
    CHECK_THAT(nested, Catch::Contains("subgraph \"cluster_inner\" {"));
    CHECK_THAT(nested, Catch::Contains("subgraph \"cluster_inner/final\" {"));  // the final machine's second border
    CHECK_THAT(nested, Catch::Contains("\"inner/look\" [label=\"look\\n(look)\""));
    CHECK_THAT(nested, Catch::Contains("\"inner/roll\" -> \"inner/look\" [label=\"terminate on task-complete\""));
    CHECK_THAT(nested,
               Catch::Contains("\"say-hi\" -> \"inner/start\" [label=\"task-complete\", lhead=\"cluster_inner\"]"));
    CHECK_THAT(nested, Catch::Contains(
                           "\"inner/start\" -> \"say-hi\" [label=\"terminate on task-failed [t > 2]\", style=dashed"));
    CHECK_THAT(nested, Catch::Contains("ltail=\"cluster_inner\""));
    const std::string quoted = graphviz(*quoting);
    CHECK_THAT(quoted, Catch::StartsWith("digraph \"a \\\"quoted\\\" machine\" {"));
    CHECK_THAT(quoted, Catch::Contains("\"say \\\"hi\\\"\\\\\" [label=\"say \\\"hi\\\"\\\\\\n(greet)\""));
  }

  SECTION("dot renders it to SVG when it is installed, and render_graphviz says false when it is not") {
    const std::string dot_path = taskmatrix::test::tmp_dir() + "/look-and-roll.dot";
    const std::string svg_path = taskmatrix::test::tmp_dir() + "/look-and-roll.svg";
    { std::ofstream(dot_path) << dot; }
    std::filesystem::remove(svg_path);
    if (detail::graphviz::find_program("dot").empty()) {
      WARN("Graphviz's dot is not on PATH: skipped rendering the DOT file to SVG");
      CHECK_FALSE(render_graphviz(dot_path, svg_path));
    } else {
      REQUIRE(render_graphviz(dot_path, svg_path));
      const std::string svg = read(svg_path);
      CHECK_FALSE(svg.empty());
      CHECK_THAT(svg, Catch::Contains("<svg"));
      CHECK_THAT(svg, Catch::Contains("look"));
      CHECK_FALSE(render_graphviz(taskmatrix::test::tmp_dir() + "/no-such.dot", svg_path + ".none"));
      // dot reads the nested clusters and the escaped names too.
      for (const auto& [name, text] : {std::pair{"outer", graphviz(*outer)}, std::pair{"quoted", graphviz(*quoting)}}) {
        const std::string base = taskmatrix::test::tmp_dir() + "/" + name;
        { std::ofstream(base + ".dot") << text; }
        std::filesystem::remove(base + ".svg");
        INFO(name);
        CHECK(render_graphviz(base + ".dot", base + ".svg"));
      }
    }
    const char* path = std::getenv("PATH");
    const std::string saved = path ? path : "";
    ::setenv("PATH", "/nonexistent-taskmatrix-path", 1);
    const bool rendered = render_graphviz(dot_path, svg_path);
    ::setenv("PATH", saved.c_str(), 1);
    CHECK_FALSE(rendered);
  }
}
