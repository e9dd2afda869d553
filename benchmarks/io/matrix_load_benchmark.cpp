// Loading a task matrix file: io::load_matrix_string into a fresh TaskMatrix<Humanoid26> each
// iteration, against the floor, a raw pugi::xml_document::load_string of the same text (parsing
// only, with the parse options ours uses). Same binary, same flags, the text in memory for both.
//
// Three matrices:
// - demos: robots/demos.matrix.xml, the paper's two demonstrations (7 task programs, 2 macro tasks
//   with guards, 1 condition);
// - figure2: robots/paper-figure2.matrix.xml, the paper's Figure 2 as printed;
// - generated: 1,000 procedural tasks (facing.so) with kinds, tags, a precondition and an
//   incondition each, over 100 conditions (40 chains-free, 30 not, 30 all), made here.
//
// And the large inputs of issue 19, which must load in linear time (under 1 s each): a macro task
// of 50,000 states in a row (BM_TaskMatrix_LoadLargeMacro), and io::read_urdf of a 10,000-link
// chain and a 10,000-link star (BM_ReadUrdf_Large), each checked after loading.
//
// What ours does that the floor does not: the same pugixml parse (with parse_ws_pcdata_single),
// then every element's attributes checked, tasks made by their libraries (reach.so, grasp.so
// with the closed-hand posture, postural tasks with their postures, canned tasks with their
// trajectory sets read and retimed from robots/humanoid26), macro machines built (guards compiled
// by muParser), references checked, indexes built and the snapshot published. The postures and
// motions are read from disk on every load (a load reads the files it names once).
//
// reach.so, grasp.so and postural tasks refuse to load without skills, so the context has real
// ones (planning::PlanningSkill, collision::GraspSkill), made once outside the timed loop; nothing is
// planned while loading.
#include <taskmatrix_bench/common.hpp>

#include <taskmatrix/collision/grasp_skill.hpp>
#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/io/urdf.hpp>
#include <taskmatrix/matrix/task_matrix.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/planning/planning_skill.hpp>

#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>
#include <pugixml.hpp>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

using namespace taskmatrix;
using R = robots::Humanoid26;

namespace {

const RobotModel<R>& model() { return bench::model<R>(); }

// The context every load uses: the robot's folders, real skills, the built-in libraries.
const io::MatrixContext<R>& context() {
  static const io::MatrixContext<R> c = [] {
    io::MatrixContext<R> out(model(), installed_robot(model().name));
    out.planner =
        std::make_shared<taskmatrix::planning::PlanningSkill<R>>(model(), taskmatrix::installed_robot(model().name));
    out.grasping =
        std::make_shared<taskmatrix::collision::GraspSkill<R>>(model(), taskmatrix::installed_robot(model().name));
    io::add_builtin_procedures(out);
    return out;
  }();
  return c;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// 1,000 facing tasks over 100 conditions.
std::string generated_matrix() {
  const char* chains[] = {"base", "head", "singlearm", "rightarm", "leftarm", "singlehand", "righthand", "lefthand"};
  std::ostringstream x;
  x << "<task-matrix>\n  <conditions>\n";
  for (int i = 0; i < 40; ++i) x << "    <chains-free name=\"free-" << i << "\" chains=\"" << chains[i % 8] << "\"/>\n";
  for (int i = 0; i < 30; ++i) x << "    <not name=\"not-" << i << "\" of=\"free-" << (i + 3) % 40 << "\"/>\n";
  for (int i = 0; i < 30; ++i)
    x << "    <all name=\"all-" << i << "\" of=\"free-" << i % 40 << " not-" << (i + 7) % 30 << "\"/>\n";
  x << "  </conditions>\n  <tasks>\n";
  for (int i = 0; i < 1000; ++i)
    x << "    <procedural name=\"face-" << i << "\" kind=\"face-kind-" << i % 50
      << "\" library=\"facing.so\" kinematic-chain=\"base\""
      << " tags=\"social group-" << i % 20 << "\" preconditions=\"all-" << i % 30 << "\" inconditions=\"free-" << i % 40
      << "\"/>\n";
  x << "  </tasks>\n</task-matrix>\n";
  return x.str();
}

// One macro task of `states` states in a row (start -> s0 -> s1 -> ... final), each running facing.so
// at the machine's parameter `who`.
std::string macro_matrix(int states) {
  std::ostringstream x;
  x << "<tasks>\n  <procedural name=\"face\" library=\"facing.so\" kinematic-chain=\"base\"/>\n"
    << "  <macro name=\"row\">\n    <parameter name=\"who\" type=\"person\"/>\n";
  for (int i = 0; i < states; ++i)
    x << "    <state name=\"s" << i << "\" task=\"face\"" << (i + 1 == states ? " final=\"true\"" : "")
      << "><wire parameter=\"person\" from-parameter=\"who\"/></state>\n";
  x << "    <transition from=\"start\" execute=\"s0\"/>\n";
  for (int i = 1; i < states; ++i)
    x << "    <transition from=\"s" << i - 1 << "\" on=\"task-complete\" execute=\"s" << i << "\"/>\n";
  x << "  </macro>\n</tasks>\n";
  return x.str();
}

std::string matrix_text(const std::string& which) {
  if (which == "generated") return generated_matrix();
  if (which == "macro-50000") return macro_matrix(50000);
  return read_text(io::robots_directory() + "/" + which);
}

void BM_TaskMatrix_LoadMatrix(benchmark::State& state, const std::string& which) {
  const std::string text = matrix_text(which);
  const auto& c = context();
  std::size_t tasks = 0, conditions = 0;
  try {
    for (auto _ : state) {
      TaskMatrix<R> matrix(model());
      io::load_matrix_string(matrix, which, text, c);
      const auto snapshot = matrix.snapshot();
      tasks = snapshot->tasks().size();
      conditions = snapshot->conditions().size();
      benchmark::DoNotOptimize(snapshot.get());
    }
  } catch (const std::exception& error) {
    bench::fail(state, error.what());
    return;
  }
  state.counters["tasks"] = static_cast<double>(tasks);
  state.counters["conditions"] = static_cast<double>(conditions);
  state.counters["bytes"] = static_cast<double>(text.size());
}

// The 50,000-state macro task (issue 19: linear time): loaded, one task of 50,000 states and
// 50,000 transitions, its last state final.
void BM_TaskMatrix_LoadLargeMacro(benchmark::State& state) {
  const std::string text = matrix_text("macro-50000");
  const auto& c = context();
  for (auto _ : state) {
    TaskMatrix<R> matrix(model());
    try {
      io::load_matrix_string(matrix, "macro-50000.matrix.xml", text, c);
    } catch (const std::exception& error) {
      bench::fail(state, error.what());
      return;
    }
    const auto* entry = matrix.snapshot()->task("row");
    const auto* macro = entry ? dynamic_cast<const MacroTask<R>*>(entry->task.get()) : nullptr;
    if (!macro || macro->states().size() != 50000 || macro->transitions().size() != 50000 ||
        !macro->states().back().final || macro->state_index("s49999") != 49999) {
      bench::fail(state, "the 50,000-state macro task was not loaded whole");
      return;
    }
  }
  state.counters["states"] = 50000;
  state.counters["bytes"] = static_cast<double>(text.size());
}

// A URDF of `links` links: a chain (each link the child of the one before) or a star (every link
// a child of the root), revolute joints.
std::string urdf_text(int links, bool star) {
  std::ostringstream x;
  x << "<robot name=\"" << (star ? "star" : "chain") << "\">\n";
  for (int i = 0; i < links; ++i) x << "  <link name=\"l" << i << "\"/>\n";
  for (int i = 1; i < links; ++i)
    x << "  <joint name=\"j" << i << "\" type=\"revolute\"><parent link=\"l" << (star ? 0 : i - 1)
      << "\"/><child link=\"l" << i << "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
      << "velocity=\"1\"/></joint>\n";
  x << "</robot>\n";
  return x.str();
}

// io::read_urdf of a 10,000-link chain or star (issue 19: linear time), written to a scratch
// file once; checked: every link, every joint in file order, each link's parent.
void BM_ReadUrdf_Large(benchmark::State& state, bool star) {
  const int links = 10000;
  const std::string path = std::string("/tmp/taskmatrix_bench_") + (star ? "star" : "chain") + ".urdf";
  const std::string text = urdf_text(links, star);
  std::ofstream(path, std::ios::binary) << text;
  for (auto _ : state) {
    RobotDescription description;
    try {
      description = io::read_urdf(path);
    } catch (const std::exception& error) {
      bench::fail(state, error.what());
      return;
    }
    const auto& last = description.joints.back();
    if (description.links.size() != static_cast<std::size_t>(links) ||
        description.joints.size() != static_cast<std::size_t>(links - 1) || last.name != "j9999" ||
        description.links[static_cast<std::size_t>(last.parent_link)].name != (star ? "l0" : "l9998")) {
      bench::fail(state, "the generated URDF was not read whole, in file order");
      return;
    }
  }
  std::remove(path.c_str());
  state.counters["links"] = links;
}

void BM_RawPugixml_Parse(benchmark::State& state, const std::string& which) {
  const std::string text = matrix_text(which);
  std::size_t elements = 0;
  for (auto _ : state) {
    pugi::xml_document document;
    // The options ours parses with (XmlDocument): pugixml's defaults and single whitespace PCDATA kept.
    const pugi::xml_parse_result result =
        document.load_string(text.c_str(), pugi::parse_default | pugi::parse_ws_pcdata_single);
    if (!result) {
      bench::fail(state, result.description());
      return;
    }
    elements = static_cast<std::size_t>(std::distance(document.first_child().begin(), document.first_child().end()));
    benchmark::DoNotOptimize(document.first_child().internal_object());
  }
  state.counters["bytes"] = static_cast<double>(text.size());
  state.counters["top_children"] = static_cast<double>(elements);
}

}  // namespace

BENCHMARK_CAPTURE(BM_TaskMatrix_LoadMatrix, demos, std::string("demos.matrix.xml"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_RawPugixml_Parse, demos, std::string("demos.matrix.xml"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TaskMatrix_LoadMatrix, figure2, std::string("paper-figure2.matrix.xml"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_RawPugixml_Parse, figure2, std::string("paper-figure2.matrix.xml"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TaskMatrix_LoadMatrix, generated, std::string("generated"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_RawPugixml_Parse, generated, std::string("generated"))->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_TaskMatrix_LoadLargeMacro)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadUrdf_Large, chain_10000, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadUrdf_Large, star_10000, true)->Unit(benchmark::kMillisecond);

TASKMATRIX_BENCHMARK_MAIN()
