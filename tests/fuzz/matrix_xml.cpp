/// \file matrix_xml.cpp
/// libFuzzer target: io::load_matrix_string into a TaskMatrix<Humanoid26> that already holds known
/// entries. Contract: the load succeeds, or throws LoadError with a message and the matrix is
/// unchanged (same snapshot pointer, same version, the known entries still there). After a
/// successful load, what save_matrix writes must load again into an empty matrix.
///
/// No skills are given; planner_unavailable and grasping_unavailable are set, so the tasks that
/// need them are kept (not applicable) and the loader goes on to the rest of the file. Inputs
/// naming files outside the robot's folders (an absolute path or `..`) are fuzzed too: the loader
/// refuses them before touching the file (docs/matrix-format.md, "Files the loaders read").

#include "fuzz_common.hpp"

#include <taskmatrix/io/matrix_file.hpp>

#include <memory>
#include <sstream>

namespace {

using namespace taskmatrix;
using fuzz::Robot;

constexpr const char* target = "matrix_xml";
// A folder that does not exist: plugin libraries named relative to the "file" are never found.
constexpr const char* input_name = "/nonexistent-taskmatrix-fuzz/input.matrix.xml";

const char* const known_entries = R"(<task-matrix>
  <conditions>
    <chains-free name="fuzz-known-free" chains="singlearm"/>
    <postural name="fuzz-known-rest" posture="rest.xml"/>
  </conditions>
  <tasks>
    <procedural name="fuzz-known-facing" library="facing.so" kinematic-chain="base"/>
  </tasks>
</task-matrix>)";

const io::MatrixContext<Robot>& context() {
  static const io::MatrixContext<Robot>* const made = [] {
    auto* c = new io::MatrixContext<Robot>(fuzz::model(), taskmatrix::installed_robot(fuzz::model().name));
    io::add_builtin_procedures(*c);
    c->planner_unavailable = "the fuzzer gives no motion planner";
    c->grasping_unavailable = "the fuzzer gives no grasping skill";
    return c;
  }();
  return *made;
}

std::unique_ptr<TaskMatrix<Robot>> fresh_matrix(bool with_known) {
  auto matrix = std::make_unique<TaskMatrix<Robot>>(fuzz::model());
  if (with_known) {
    try {
      io::load_matrix_string(*matrix, "fuzz-known-entries", known_entries, context());
    } catch (const std::exception& error) {
      fuzz::finding(target, std::string("the known entries do not load: ") + error.what());
    }
  }
  return matrix;
}

bool known_entries_present(const MatrixSnapshot<Robot>& snapshot) {
  return snapshot.task("fuzz-known-facing") != nullptr && snapshot.condition("fuzz-known-free") != nullptr &&
         snapshot.condition("fuzz-known-rest") != nullptr;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::unique_ptr<TaskMatrix<Robot>> matrix = fresh_matrix(true);
  const std::string text = fuzz::text_of(data, size);

  const auto before = matrix->snapshot();
  const auto version = matrix->version();
  bool loaded = false;
  try {
    io::load_matrix_string(*matrix, input_name, text, context());
    loaded = true;
  } catch (const LoadError& error) {
    fuzz::check_message(target, error);
  } catch (const std::exception& error) {
    fuzz::finding(target, std::string("an exception other than LoadError escaped load_matrix_string: ") + error.what());
  } catch (...) {
    fuzz::finding(target, "a non-std::exception escaped load_matrix_string");
  }

  if (!loaded) {
    const auto after = matrix->snapshot();
    if (after.get() != before.get() || matrix->version() != version || !known_entries_present(*after))
      fuzz::finding(target, "a failed load changed the matrix");
    return 0;
  }

  fuzz::accepted(target, std::to_string(matrix->snapshot()->tasks().size()) + " tasks");
  // Loaded: what save_matrix writes must load back into an empty matrix.
  std::ostringstream saved;
  io::save_matrix(*matrix->snapshot(), saved);
  auto reloaded = fresh_matrix(false);
  try {
    io::load_matrix_string(*reloaded, input_name, saved.str(), context());
  } catch (const std::exception& error) {
    fuzz::finding(
        target, std::string("a saved matrix does not load again: ") + error.what() + "\n--- saved ---\n" + saved.str());
  }
  if (!known_entries_present(*reloaded->snapshot())) fuzz::finding(target, "a saved matrix lost the known entries");
  matrix = fresh_matrix(true);  // the next input starts from the known entries only
  return 0;
}
