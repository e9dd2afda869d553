// The paper's pick-and-place demonstration (Figs. 4-5) on the humanoid in the kinematic
// simulator, with obstacles on the table, every period checked with FCL:
//
//   pick_and_place [output-directory] [near|far|holding|too-large] [--dynamic]
//                  [--urdf U --chains C --robot-dir D --exclusions E]
//     near       the cup is within reach: reach, grasp, carry it to the place, release
//     far        the cup is 1.5 m further away: the reach walks first
//     holding    the robot starts with a pen in its hand: it lets go of it first
//     too-large  the cup is too large for the hand: the grasp fails and the recovery path
//                lets go and brings the arm back to rest
//     --dynamic  the Simbody dynamic simulator (computed-torque tracking) instead of the kinematic one
//     --urdf ... another robot, loaded at run time (near only; the Unitree G1 in scripts/demo.sh)
//
// The table stands where the robot's arm can take the cup (scenario::table_world_in_reach: the
// humanoid's at the usual height, a shorter robot's raised).
#include <taskmatrix_demo/instances.hpp>  // first: the compiled instances (declared extern)

#include <taskmatrix/scenario/scenario.hpp>
#include <taskmatrix_demo/demo_output.hpp>

#include <humanoid26/humanoid26.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string_view>

using namespace taskmatrix;

namespace {
#if defined(__SANITIZE_ADDRESS__)
constexpr bool under_address_sanitizer = true;
#else
constexpr bool under_address_sanitizer = false;
#endif

template <class R, class Simulator>
int run(const RobotModel<R>& model, const scenario::Library<R>& lib, Simulator& sim, const std::string& out,
        const std::string& scenario, const std::string& label) {
  {
    const auto machine = lib.machine("pick-and-place", installed_robots_directory() + "/demos.matrix.xml");
    if (!lib.grasping) throw std::runtime_error("the robot cannot grasp: " + lib.grasping_unavailable);
    double raised = 0;
    WorldState world =
        scenario::table_world_in_reach(model, sim.state().position, scenario == "far" ? 1.5 : 0.0, *lib.grasping,
                                       *lib.planner, scenario == "too-large" ? 0.08 : 0.014, &raised);
    if (raised > 0) std::printf("  the table raised %.2f m, to where the arm takes the cup\n", raised);
    if (scenario == "holding") scenario::hold_pen(model, lib.allowed, sim.state().position, world);
    ExecutionManager<R> manager(model, sim, world, ManagerOptions{64, 16384});
    Parameters parameters;
    parameters.set("object", std::string("cup"));
    const Eigen::Vector3d place = scenario::place_for(world);
    parameters.set("place", place);
    Recording<R> recording;  // for the replay page and the plot of the arm's joints against their limits
    scenario::RunSetup<R> setup;
    setup.support = "table";
    setup.record = &recording;
    setup.allowed = &lib.allowed;
    const auto outcome = scenario::run(manager, sim, world, machine, parameters, 120.0, setup);

    demo::print_trace(manager.log(), model.chains);
    const WorldObject& cup = *world.find_object("cup");
    std::printf("pick-and-place (%s) %s after %.2f s%s%s\n", scenario.c_str(), status_name(outcome.status),
                outcome.time, outcome.reason.empty() ? "" : ": ", outcome.reason.c_str());
    std::printf("  the cup is %.3f m from the place, %s; collisions: %d%s%s; chains held: %s\n",
                (cup.pose.translation() - place).norm(), cup.held_by ? "still held" : "not held", outcome.collisions,
                outcome.first_collision.empty() ? "" : ", first: ", outcome.first_collision.c_str(),
                manager.chains_in_use().empty() ? "none" : "some");
    demo::write_pictures(out, "pick-and-place-" + label, manager.log(), model.chains, *machine);
    demo::write_arm_plot(out, "pick-and-place-" + label, model, recording.joints);
    demo::write_replay(out, "pick-and-place-" + label, model, recording, manager.log());

    // Under AddressSanitizer (long-checks.sh) everything runs several times slower, and a reach
    // among a robot's meshes (the G1's) can use up the planner's 2 s of wall time: said, not failed.
    if (under_address_sanitizer && outcome.status == TaskStatus::recovered &&
        outcome.reason.find("no path found within") != std::string::npos && outcome.collisions == 0) {
      std::printf("SKIPPED: the planner ran out of time under AddressSanitizer: %s\n", outcome.reason.c_str());
      return 0;
    }
    demo::Checks check;
    const auto& log = manager.log();
    auto ended_as = [&](const char* state) {
      const LogEntry* e = demo::find_entry(log, LogEvent::ended, std::string("pick-and-place/") + state);
      return e ? e->status : TaskStatus::unknown;
    };
    if (scenario == "too-large")
      check(outcome.status == TaskStatus::recovered &&
                outcome.reason.find("recovered at 'retreat' from: state '") != std::string::npos,
            "the machine ended recovered (not completed), saying what failed");
    else
      check(outcome.status == TaskStatus::completed, "the machine completed");
    if (scenario == "holding")
      check(ended_as("let-go-first") == TaskStatus::completed && !world.find_object("pen")->held_by,
            "the pen it held at the start was let go first");
    else
      check(ended_as("let-go-first") == TaskStatus::unknown,
            "nothing was held at the start, so nothing was let go first");
    if (scenario == "too-large") {
      const LogEntry* failed = demo::find_entry(log, LogEvent::ended, "pick-and-place/reach-object");
      const bool refused = failed && failed->status == TaskStatus::failed &&
                           failed->detail.view().find("does not fit") != std::string_view::npos;
      check(refused || ended_as("grasp") == TaskStatus::failed,
            std::string("the cup could not be grasped: ") + (failed ? failed->detail.c_str() : "?"));
      check(ended_as("let-go") == TaskStatus::completed && ended_as("retreat") == TaskStatus::completed,
            "the recovery path let go and brought the arm back to rest");
      check(!cup.held_by, "nothing is left holding the cup");
    } else {
      check(ended_as("reach-object") == TaskStatus::completed && ended_as("grasp") == TaskStatus::completed &&
                ended_as("reach-place") == TaskStatus::completed && ended_as("release") == TaskStatus::completed,
            "reach, grasp, reach the place and release all completed");
      check((cup.pose.translation() - place).norm() < 0.03 && !cup.held_by,
            "the cup stands released within 3 cm of the place");
      if (scenario == "far")
        check(std::hypot(sim.state().base.x, sim.state().base.y) > 1.0, "the robot walked to the table first");
    }
    check(outcome.collisions == 0,
          "no collision with the table, the vase or itself, nor of the carried cup with the vase (FCL, every period)");
    check(manager.chains_in_use().empty(), "every chain released at the end");
    return check.exit_code();
  }
}
}  // namespace

// The demo on robot `R` with the files `files`; `label` names its pictures.
template <class R>
int demo_on(const RobotResources& files, const demo::Arguments& args, const std::string& scenario,
            const std::string& label) {
  const RobotModel<R> model = io::load_robot_model<R>(files);
  const scenario::Library<R> lib(model, files);
  std::printf("pick-and-place (%s) on %s ", scenario.c_str(), model.name.c_str());
  return scenario::with_simulator(args.dynamic, model, lib, [&](auto& sim, const std::string& suffix) {
    return run(model, lib, sim, args.output, scenario, label + suffix);
  });
}

int main(int argc, char** argv) try {
  const demo::Arguments args(argc, argv);
  // With --urdf the word names the robot in the pictures, and the scenario is `near`.
  const std::string scenario = args.word.empty() || args.runtime_robot() ? "near" : args.word;
  if (scenario != "near" && scenario != "far" && scenario != "too-large" && scenario != "holding") {
    std::fprintf(stderr, "pick_and_place: unknown scenario '%s' (near, far, too-large or holding)\n", scenario.c_str());
    return 2;
  }
  try {
    if (args.runtime_robot())
      return demo_on<RuntimeRobot>(args.robot, args, scenario, args.word.empty() ? "robot" : args.word);
    return demo_on<robots::Humanoid26>(installed_robot(robots::Humanoid26::name), args, scenario,  // robots/humanoid26/
                                       scenario);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "pick_and_place: %s\n", error.what());
    return 1;
  }
} catch (const std::exception& error) {  // the command line
  std::fprintf(stderr, "pick_and_place: %s\n", error.what());
  return 2;
}
