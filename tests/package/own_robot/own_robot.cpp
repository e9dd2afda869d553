// A user's own robot, as a new user writes it against an installed TaskMatrix: its traits (here)
// and its files (the folder given as the first argument: mybot.urdf, mybot.chains.xml,
// mybot.collision.xml written by `taskmatrix exclusions`, postures/, motions/). The paper's two
// demonstrations run on it from the installed demos.matrix.xml, through the scenario layer, once
// with compile-time traits and once as a RuntimeRobot, each checking its outcome and its timing.
//   own_robot ROBOT_FOLDER
#include <taskmatrix/collision/fwd.hpp>
#include <taskmatrix/runtime_robot.hpp>
#include <taskmatrix/scenario/scenario.hpp>
#include <taskmatrix/simbody/fwd.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <array>
#include <cstdio>
#include <string>
#include <string_view>

using namespace taskmatrix;

// The traits: joint order of our own (legs first), the library's policies.
struct MyBot {
  using scalar = double;
  static constexpr int dof = 26;
  static constexpr std::string_view name = "mybot";
  static constexpr std::array<std::string_view, dof> joint_names = {
      "r_hip_yaw", "r_hip_roll",       "r_hip_pitch",      "r_knee",          "r_ankle_pitch",  "r_ankle_roll",
      "l_hip_yaw", "l_hip_roll",       "l_hip_pitch",      "l_knee",          "l_ankle_pitch",  "l_ankle_roll",
      "neck_pan",  "neck_tilt",        "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow",
      "r_wrist",   "l_shoulder_pitch", "l_shoulder_roll",  "l_shoulder_yaw",  "l_elbow",        "l_wrist",
      "r_gripper", "l_gripper"};
  using kinematics_policy = EigenKinematics<MyBot>;
  using collision_policy = collision::CollisionModel<MyBot>;
  using dynamics_policy = simbody::DynamicModel<MyBot>;
};

namespace {

int failures = 0;
void check(bool ok, const std::string& what) {
  std::printf("  [%s] %s\n", ok ? "ok" : "FAIL", what.c_str());
  if (!ok) ++failures;
}

template <class R>
void demos(const char* label, const RobotResources& files) {
  const auto model = io::load_robot_model<R>(files);
  std::printf("%s: robot '%s', %d joints\n", label, model.name.c_str(), model.dof());
  const scenario::Library<R> lib(model, files);
  const std::string matrix = installed_robots_directory() + "/demos.matrix.xml";
  {  // Facing-and-waving: alice stands ahead and to the left; the robot turns to her, then waves 3 s.
    KinematicSimulator<R> sim(model, 0.005, lib.rest_state());
    WorldState world;
    world.people.push_back({"alice", Eigen::Vector3d(2.0, 2.5, 1.7)});
    ExecutionManager<R> manager(model, sim, world);  // its period is the simulator's
    scenario::RunSetup<R> setup;
    setup.allowed = &lib.allowed;
    Parameters who;
    who.set("person", std::string("alice"));
    const auto outcome = scenario::run(manager, sim, world, lib.machine("facing-and-waving", matrix), who, 60.0, setup);
    std::printf("  facing-and-waving: %s after %.2f s%s%s\n", status_name(outcome.status), outcome.time,
                outcome.reason.empty() ? "" : ": ", outcome.reason.c_str());
    check(outcome.status == TaskStatus::completed, "facing-and-waving completed");
    // Timing: the 3 s wave plus turning and getting ready; a manager at the wrong period takes minutes.
    check(outcome.time > 3.0 && outcome.time < 15.0, "it took the time the motions take (3 to 15 s)");
    check(outcome.collisions == 0,
          "no collision (FCL, every period)" + (outcome.first_collision.empty() ? "" : ": " + outcome.first_collision));
  }
  {  // Pick-and-place: the cup from the table to 25 cm further along.
    KinematicSimulator<R> sim(model, 0.005, lib.rest_state());
    WorldState world = scenario::table_world(model, lib.posture("rest.xml"), 0.0);
    ExecutionManager<R> manager(model, sim, world);
    scenario::RunSetup<R> setup;
    setup.allowed = &lib.allowed;
    setup.support = "table";
    const Eigen::Vector3d place = scenario::place_for(world);
    Parameters task;
    task.set("object", std::string("cup"));
    task.set("place", place);
    const auto outcome = scenario::run(manager, sim, world, lib.machine("pick-and-place", matrix), task, 120.0, setup);
    std::printf("  pick-and-place: %s after %.2f s%s%s\n", status_name(outcome.status), outcome.time,
                outcome.reason.empty() ? "" : ": ", outcome.reason.c_str());
    check(outcome.status == TaskStatus::completed, "pick-and-place completed");
    const auto* cup = world.find_object("cup");
    check(cup && !cup->held_by && (cup->pose.translation() - place).norm() < 0.03,
          "the cup stands released within 3 cm of the place");
    check(outcome.collisions == 0,
          "no collision (FCL, every period)" + (outcome.first_collision.empty() ? "" : ": " + outcome.first_collision));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: own_robot ROBOT_FOLDER\n");
    return 2;
  }
  try {
    const RobotResources files = RobotResources::in_folder(argv[1], "mybot");
    demos<MyBot>("compile-time traits", files);
    demos<RuntimeRobot>("RuntimeRobot", files);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "own_robot: %s\n", error.what());
    return 1;
  }
  std::printf("own_robot: %s\n", failures == 0 ? "all checks passed" : "FAILED");
  return failures == 0 ? 0 : 1;
}
