/// \file guard.cpp
/// libFuzzer target: a guard expression (muParser) on a macro task. The input is the guard of the
/// machine's start transition and, from its second line on, of a transition on the first state's
/// completion. Contract: MacroBuilder::build() gives the machine or throws ModelError with a
/// message; a machine that builds can be instantiated and run through begin() and the states'
/// messages (where the guards are evaluated), without anything escaping.

#include "fuzz_common.hpp"

#include <taskmatrix/mdm/macro_task.hpp>

#include <memory>

namespace {

using namespace taskmatrix;
using fuzz::Robot;
constexpr const char* target = "guard";

// A state task that does nothing: the machine's runs are driven by hand below.
class Idle final : public Task<Robot> {
public:
  explicit Idle(std::string name) : Task<Robot>(std::move(name), TaskClass::canned_aperiodic, "rightarm", {}) {}
  std::unique_ptr<TaskRun<Robot>> instantiate(const RobotModel<Robot>&, const Parameters&) const override {
    return nullptr;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto& model = fuzz::model();
  static const auto get_ready = std::make_shared<const Idle>("get-ready");
  static const auto wave = std::make_shared<const Idle>("wave");

  const std::string text = fuzz::text_of(data, size);
  const std::size_t newline = text.find('\n');
  const std::string first = text.substr(0, newline);
  const std::string second = newline == std::string::npos ? std::string() : text.substr(newline + 1);

  std::shared_ptr<const MacroTask<Robot>> machine;
  try {
    MacroBuilder<Robot> builder("fuzz-guard");
    builder.parameter("speed", ParameterType::floating, ParameterValue(0.5))
        .parameter("count", ParameterType::integer, ParameterValue(2L))
        .parameter("loud", ParameterType::boolean, ParameterValue(true))
        .variable("distance", [](const MacroView<Robot>& view) { return 1.0 + view.elapsed; })
        .state("get-ready", get_ready)
        .state("wave", wave)
        .final()
        .on_start()
        .execute("get-ready")
        .when(first)
        .on_start()
        .execute("wave")
        .when("not(get_ready_active)");
    builder.on("get-ready", "task-complete").execute("wave");
    if (!second.empty()) builder.when(second);
    builder.on("get-ready", "task-failed").terminate("wave").when("failures > 0");
    machine = builder.build();
  } catch (const ModelError& error) {
    fuzz::check_message(target, error);
    return 0;
  } catch (const std::exception& error) {
    fuzz::finding(target, std::string("an exception other than ModelError escaped build(): ") + error.what());
  } catch (...) {
    fuzz::finding(target, "a non-std::exception escaped build()");
  }

  try {
    Parameters given;
    const Parameters bound = machine->schema().bind(machine->name(), given);
    auto run = machine->instantiate(model, bound);
    auto* macro = dynamic_cast<MacroRun<Robot>*>(run.get());
    if (!macro) fuzz::finding(target, "a macro task's run is not a MacroRun");
    WorldState world;
    MacroView<Robot> view{world, model.chains.set_of("rightarm"), 0.0, 0};
    macro->begin(0.0, view);  // the start transitions fire: the guards are evaluated
    MacroAction action;
    int started = -1;
    while (macro->next_action(action))
      if (action.execute && started < 0) started = action.state;
    if (started >= 0) {
      macro->on_started(started);
      view.elapsed = 1.0;
      Message done;
      done.kind = MessageKind::task_complete;
      done.time = 1.0;
      macro->on_ended(started, done, view);  // the state's transitions fire
      while (macro->next_action(action)) {}
    }
    fuzz::accepted(target, std::string("outcome ") + std::to_string(static_cast<int>(macro->outcome())));
  } catch (const std::exception& error) {
    fuzz::finding(target, std::string("a machine that built could not be run: ") + error.what());
  } catch (...) {
    fuzz::finding(target, "a non-std::exception escaped running a machine that built");
  }
  return 0;
}
