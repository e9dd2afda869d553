// Loads a task plugin by path, lists what it offers, and runs its look-at task on both project
// robots: one plugin binary, two robots of different structure.
//   load_plugin path/to/look_at_plugin.so
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/task/plugin.hpp>
#include <taskmatrix/task/run_task.hpp>

#include <dualarm/dualarm.hpp>
#include <humanoid26/humanoid26.hpp>

#include <cstdio>

using namespace taskmatrix;

template <class R>
bool run(const std::shared_ptr<const PluginLibrary>& library) {
  const auto model = io::load_robot_model<R>();
  PluginTask<R> look_at(library, "look-at", model);
  look_at.require(plugin_condition<R>(library, "anyone-here", model));
  KinematicSimulator<R> sim(model, 0.01);
  WorldState world;
  world.people.push_back({"bob", Eigen::Vector3d(1.0, -1.0, 1.7)});
  Parameters parameters;
  parameters.set("duration", 1.5);
  parameters.set("who", std::string("bob"));
  const auto report = run_task(look_at, sim, world, parameters, 5.0);
  std::printf("%s: %s %s\n", model.name.c_str(), report.completed() ? "completed" : "failed", report.reason.c_str());
  return report.completed();
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: load_plugin path/to/plugin.so\n");
    return 2;
  }
  try {
    const auto library = PluginLibrary::open(argv[1]);
    std::printf("plugin '%s':", library->descriptor().name);
    for (const auto& name : library->task_names()) std::printf(" task %s", name.c_str());
    for (const auto& name : library->condition_names()) std::printf(" condition %s", name.c_str());
    std::printf("\n");
    const bool ok = run<robots::Humanoid26>(library) && run<robots::DualArm>(library);
    return ok ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 1;
  }
}
