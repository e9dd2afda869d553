// The imitative mode (issue 17; docs/motion-capture.md, "The imitative mode"). A BVH clip, the
// project's captured wave, plays on a thread of its own at its frame rate, as a live capture feed
// would arrive: each frame retargeted onto the humanoid's right arm through its mapping file and
// published into a JointStream. An ImitationTask run, admitted by the execution manager on a
// ControlLoop at 2 ms over the kinematic simulator, follows the stream in the tick within the
// arm's velocity and acceleration limits. The clip plays twice: at half speed to its end (the run
// completes), then cut after half a second without ending (the feed stalls: the run comes to rest
// and fails, saying so). The program prints what it measured and exits 0 when all checks hold.
//   imitate [capture.bvh mapping.xml]
#include <taskmatrix/exec/control_loop.hpp>
#include <taskmatrix/io/bvh_mapping_file.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/motion/bvh_player.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/task/imitation.hpp>

#include <humanoid26/humanoid26.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

using namespace taskmatrix;
using R = robots::Humanoid26;
using Robot = SimulatedRobot<KinematicSimulator<R>>;

namespace {

// Runs the loop until run `id` ends (checking while the loop is stopped, as the manager requires).
TaskStatus until_ended(ControlLoop<R, Robot>& loop, TaskId id) {
  for (int i = 0; i < 500; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    loop.stop();
    const TaskStatus status = loop.manager().status(id);
    if (ended(status)) return status;  // unknown until the loop took the posted request
    loop.start();
  }
  loop.stop();
  return loop.manager().status(id);
}

bool check(bool ok, const char* what) {
  std::printf("  %s %s\n", ok ? "ok  " : "FAIL", what);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string robots = io::robots_directory();
    const std::string capture = argc > 2 ? argv[1] : robots + "/capture/wave.bvh";
    const std::string mapping_file = argc > 2 ? argv[2] : robots + "/humanoid26/capture/wave.mapping.xml";
    const RobotModel<R> model = io::load_robot_model<R>();
    const BvhMotion clip = io::read_bvh(capture);
    const BvhMapping<R> mapping = io::read_bvh_mapping(model, mapping_file);
    const BvhFrameMapper<R> mapper(model, clip, mapping);

    RobotState<R> start(model);
    start.position = model.constant(0);
    io::read_posture(model, robots + "/humanoid26/postures/wave-posture.xml").apply_to(start.position);
    KinematicSimulator<R> sim(model, 0.002, start);
    Robot robot(sim);
    WorldState world;
    ControlLoopOptions options;
    options.max_state_age = 0.050;
    ControlLoop<R, Robot> loop(model, robot, world, options);
    const int elbow = model.joint_index("r_elbow");

    bool ok = true;
    for (const bool stall : {false, true}) {
      auto stream = std::make_shared<JointStream>(mapper.joints().size());
      auto task = std::make_shared<ImitationTask<R>>("imitate", model, stream, mapper.joints());
      BvhPlayer<R> player(clip, mapper, stream);
      const TaskId id = loop.manager().post(task);
      loop.start();
      BvhPlayOptions play;
      play.speed = 0.5;  // the captured elbow needs twice the humanoid's acceleration limit at full speed
      if (stall) {
        play.frames = 15;
        play.finish = false;
      }
      const double before = sim.state().position(elbow);
      player.start(play);
      player.join();
      const TaskStatus status = until_ended(loop, id);
      const ControlLoopStats stats = loop.stats();
      std::printf("%s: %llu frames at %.0f fps x %.1f; run %s%s%s\n", stall ? "stalled feed" : "whole clip",
                  static_cast<unsigned long long>(stream->published()), 1 / clip.frame_time, play.speed,
                  status_name(status), loop.manager().reason(id).empty() ? "" : ": ",
                  loop.manager().reason(id).c_str());
      std::printf("  loop: %ld periods, %ld missed, worst tick %.0f us; elbow %.3f -> %.3f rad\n", stats.periods,
                  stats.missed, stats.worst_tick * 1e6, before, sim.state().position(elbow));
      if (stall) {
        ok &= check(status == TaskStatus::failed, "the stalled feed ended the run as failed");
        ok &= check(loop.manager().reason(id).find("stalled") != std::string::npos, "the reason says it stalled");
      } else {
        ok &= check(status == TaskStatus::completed, "the run completed with the clip");
      }
      ok &= check(!loop.tripped(), "the watchdog did not trip");
      ok &= check(std::abs(sim.state().velocity(elbow)) < 1e-9, "the arm is at rest");
    }
    std::printf(ok ? "all checks passed\n" : "some checks FAILED\n");
    return ok ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "imitate: %s\n", error.what());
    return 1;
  }
}
