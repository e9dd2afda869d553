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
#include <taskmatrix/matrix/task_matrix.hpp>
#include <taskmatrix/planning/planning_skill.hpp>

#include <humanoid26/humanoid26.hpp>

#include <benchmark/benchmark.h>
#include <pugixml.hpp>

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
    io::MatrixContext<R> out(model());
    out.planner = std::make_shared<taskmatrix::planning::PlanningSkill<R>>(model());
    out.grasping = std::make_shared<taskmatrix::collision::GraspSkill<R>>(model());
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

std::string matrix_text(const std::string& which) {
  if (which == "generated") return generated_matrix();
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

TASKMATRIX_BENCHMARK_MAIN()
