// The paper's facing-and-waving demonstration (Figs. 6-7) on the humanoid in the kinematic
// simulator: the robot keeps facing a person who walks past, and, once it faces them, gets ready
// to wave and waves while facing goes on; when the wave completes, facing is terminated.
//
//   facing_and_waving [output-directory] [NAME] [--dynamic] [--urdf U --chains C --robot-dir D --exclusions E]
//     output-directory  where the pictures go (default: the current directory)
//     --dynamic         the Simbody dynamic simulator (computed-torque tracking) instead of the
//                       kinematic one
//     --urdf ...        another robot, loaded at run time, NAME in its pictures' names
//                       (scripts/demo.sh --robot g1: the Unitree G1 from ../shared, its files in tests/data)
#include <taskmatrix_demo/instances.hpp>  // first: the compiled instances (declared extern)

#include <taskmatrix/scenario/scenario.hpp>
#include <taskmatrix_demo/demo_output.hpp>

#include <humanoid26/humanoid26.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace taskmatrix;

namespace {
template <class R, class Simulator>
int run(const RobotModel<R>& model, const scenario::Library<R>& lib, Simulator& sim, const std::string& out,
        const std::string& label) {
  {
    const auto machine = lib.machine("facing-and-waving", installed_robots_directory() + "/demos.matrix.xml");
    WorldState world;
    world.people.push_back({"alice", Eigen::Vector3d(2.0, 2.5, 1.7)});
    ExecutionManager<R> manager(model, sim, world, ManagerOptions{64, 16384});
    // Alice walks across in front of the robot, from its left to its right, at 0.25 m/s; the
    // facing error is sampled as she goes.
    std::vector<std::pair<double, double>> errors;
    Recording<R> recording;  // for the replay page and the plot of the arm's joints against their limits
    scenario::RunSetup<R> setup;
    setup.each = [&](double t) {
      world.people[0].position = Eigen::Vector3d(2.0, 2.5 - 0.25 * t, 1.7);
      errors.emplace_back(t, std::abs(facing_error(sim.state().base, world.people[0].position.head<2>())));
    };
    setup.record = &recording;
    setup.allowed = &lib.allowed;
    Parameters parameters;
    parameters.set("person", std::string("alice"));
    const auto outcome = scenario::run(manager, sim, world, machine, parameters, 60.0, setup);

    demo::print_trace(manager.log(), model.chains);
    std::printf("facing-and-waving %s after %.2f s; collisions: %d%s%s\n", status_name(outcome.status), outcome.time,
                outcome.collisions,
                outcome.first_collision.empty() ? "" : ", first: ", outcome.first_collision.c_str());
    demo::write_pictures(out, label, manager.log(), model.chains, *machine);
    demo::write_arm_plot(out, label, model, recording.joints);
    demo::write_replay(out, label, model, recording, manager.log());

    demo::Checks check;
    const auto& log = manager.log();
    const LogEntry* facing_start = demo::find_entry(log, LogEvent::admitted, "facing-and-waving/facing");
    const LogEntry* facing_end = demo::find_entry(log, LogEvent::ended, "facing-and-waving/facing");
    const LogEntry* ready = demo::find_entry(log, LogEvent::admitted, "facing-and-waving/get-ready-to-wave");
    const LogEntry* wave_start = demo::find_entry(log, LogEvent::admitted, "facing-and-waving/wave");
    const LogEntry* wave_end = demo::find_entry(log, LogEvent::ended, "facing-and-waving/wave");
    check(outcome.status == TaskStatus::completed, "the machine completed");
    check(facing_start && ready && wave_start && wave_end && facing_end, "facing, get-ready-to-wave and wave all ran");
    if (facing_start && ready && wave_start && wave_end && facing_end) {
      check(ready->time > facing_start->time && wave_start->time < facing_end->time,
            "the arm tasks ran while facing went on");
      check(wave_end->status == TaskStatus::completed && facing_end->status == TaskStatus::force_quit &&
                facing_end->time == wave_end->time,
            "facing was terminated when the wave completed");
      check(!facing_start->chains.intersects(wave_start->chains), "facing and waving held disjoint chains");
      double worst = 0;
      for (const auto& [t, e] : errors)
        if (t >= wave_start->time && t <= wave_end->time) worst = std::max(worst, e);
      std::printf("  worst facing error while waving: %.3f rad\n", worst);
      check(worst < 0.1, "it kept facing the walking person while waving (within 0.1 rad)");
    }
    check(outcome.collisions == 0, "no collision (FCL, every period)");
    check(manager.chains_in_use().empty(), "every chain released at the end");
    return check.exit_code();
  }
}

// The demo on robot `R` with the files `files`.
template <class R>
int demo_on(const RobotResources& files, const demo::Arguments& args, const std::string& label) {
  const RobotModel<R> model = io::load_robot_model<R>(files);
  const scenario::Library<R> lib(model, files);
  std::printf("facing-and-waving on %s ", model.name.c_str());
  return scenario::with_simulator(args.dynamic, model, lib, [&](auto& sim, const std::string& suffix) {
    return run(model, lib, sim, args.output, label + suffix);
  });
}
}  // namespace

int main(int argc, char** argv) {
  try {
    const demo::Arguments args(argc, argv);
    if (args.runtime_robot())
      return demo_on<RuntimeRobot>(args.robot, args, "facing-and-waving-" + (args.word.empty() ? "robot" : args.word));
    return demo_on<robots::Humanoid26>(installed_robot(robots::Humanoid26::name), args,  // robots/humanoid26/
                                       "facing-and-waving");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "facing_and_waving: %s\n", error.what());
    return 1;
  }
}
