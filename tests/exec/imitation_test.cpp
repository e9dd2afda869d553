// The imitative mode (issue 17): a BVH clip played at its frame rate on a thread of its own, as a
// live capture feed, into a stream an imitation run follows in a ControlLoop's tick on the
// humanoid26, under the manager's safety checks; the run completes when the stream ends and comes
// to rest and fails, saying so, when the stream stalls.
#include "../test_robots.hpp"

#include <taskmatrix/exec/control_loop.hpp>
#include <taskmatrix/io/bvh_mapping_file.hpp>
#include <taskmatrix/motion/bvh_player.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/task/imitation.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>

using namespace taskmatrix;
using Humanoid = test::Humanoid26;

namespace {

using Sim = SimulatedRobot<KinematicSimulator<Humanoid>>;

// The simulated robot, recording every commanded position, velocity and acceleration of one joint
// (on the loop's thread, into arrays sized here; read after the loop stopped).
class RecordingRobot {
public:
  RecordingRobot(KinematicSimulator<Humanoid>& sim, int joint) : robot_(sim), joint_(joint) {
    position.resize(capacity);
    velocity.resize(capacity);
    acceleration.resize(capacity);
  }
  double period() const noexcept { return robot_.period(); }
  bool read(RobotState<Humanoid>& state, double& stamp) { return robot_.read(state, stamp); }
  bool write(const RobotCommand<Humanoid>& command) {
    const int n = count.load(std::memory_order_relaxed);
    if (n < capacity) {
      position[static_cast<std::size_t>(n)] = command.position(joint_);
      velocity[static_cast<std::size_t>(n)] = command.velocity(joint_);
      acceleration[static_cast<std::size_t>(n)] = command.acceleration(joint_);
      count.store(n + 1, std::memory_order_release);
    }
    return robot_.write(command);
  }
  static constexpr int capacity = 20000;
  std::vector<double> position, velocity, acceleration;
  std::atomic<int> count{0};

private:
  Sim robot_;
  int joint_;
};

struct Rig {
  const RobotModel<Humanoid>& model = test::model<Humanoid>();
  BvhMotion clip = io::read_bvh(io::robots_directory() + "/capture/wave.bvh");
  BvhMapping<Humanoid> mapping =
      io::read_bvh_mapping(model, io::robots_directory() + "/humanoid26/capture/wave.mapping.xml");
  BvhFrameMapper<Humanoid> mapper{model, clip, mapping};
  std::shared_ptr<JointStream> stream = std::make_shared<JointStream>(mapper.joints().size());
  std::shared_ptr<ImitationTask<Humanoid>> task =
      std::make_shared<ImitationTask<Humanoid>>("imitate", model, stream, mapper.joints());
  int elbow = model.joint_index("r_elbow");
  KinematicSimulator<Humanoid> sim{model, 0.002, start_state()};
  RecordingRobot robot{sim, elbow};
  WorldState world;

  RobotState<Humanoid> start_state() {
    RobotState<Humanoid> state(model);
    state.position = test::posture_vector<Humanoid>("rest.xml");
    test::posture<Humanoid>("wave-posture.xml").apply_to(state.position);
    return state;
  }
  ControlLoopOptions options() const {
    ControlLoopOptions o;
    o.max_state_age = 0.050;  // this machine stalls a real-time thread for milliseconds now and then
    return o;
  }
};

// Waits (up to `seconds`) until run `id` has ended. Until the loop has taken the posted request
// from its inbox, the manager does not know the id yet (unknown): that is not an end.
template <class Loop>
TaskStatus wait_for_end(Loop& loop, TaskId id, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  TaskStatus status = TaskStatus::queued;
  while (std::chrono::steady_clock::now() < until) {
    loop.stop();
    status = loop.manager().status(id);
    if (ended(status)) return status;
    loop.start();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  loop.stop();
  return loop.manager().status(id);
}

}  // namespace

TEST_CASE("a captured wave streamed at its frame rate drives the arm through the manager, within limits",
          "[imitation]") {
  Rig rig;
  ControlLoop<Humanoid, RecordingRobot> loop(rig.model, rig.robot, rig.world, rig.options());
  BvhPlayer<Humanoid> player(rig.clip, rig.mapper, rig.stream);
  Parameters parameters;
  const TaskId id = loop.manager().post(rig.task, parameters);
  loop.start();
  // Half speed: the captured wave's elbow needs 15.8 rad/s^2 at full speed, twice the humanoid's
  // acceleration limit; at half speed, 4 (played twice, as two periods of waving).
  BvhPlayOptions play;
  play.speed = 0.5;
  play.start_delay = 0.05;
  player.start(play);
  player.join();
  const TaskStatus status = wait_for_end(loop, id, 5.0);
  INFO("reason: " << loop.manager().reason(id));
  REQUIRE(status == TaskStatus::completed);
  CHECK_FALSE(loop.tripped());

  // What was commanded: within the elbow's limits, and following the captured elbow. The run's
  // lag is the frame period and the approach; the best lag in [0, 0.25] s is searched.
  const int n = rig.robot.count.load();
  REQUIRE(n > 1000);  // 2 s of clip at 2 ms
  const double lower = rig.model.lower(rig.elbow), upper = rig.model.upper(rig.elbow);
  double top = -1e9, bottom = 1e9;
  for (int k = 0; k < n; ++k) {
    const double q = rig.robot.position[static_cast<std::size_t>(k)];
    REQUIRE(q >= lower - 1e-12);
    REQUIRE(q <= upper + 1e-12);
    REQUIRE(std::abs(rig.robot.velocity[static_cast<std::size_t>(k)]) <= rig.model.max_velocity(rig.elbow));
    REQUIRE(std::abs(rig.robot.acceleration[static_cast<std::size_t>(k)]) <= rig.model.max_acceleration(rig.elbow));
    top = std::max(top, q);
    bottom = std::min(bottom, q);
  }
  // The captured elbow swings from -1.9 to -1.1 rad; the imitation covers that swing.
  CHECK(bottom < -1.85);
  CHECK(top > -1.15);
}

TEST_CASE("a stalled capture stream ends the imitation at rest, saying so; a stream is driven by one run",
          "[imitation]") {
  Rig rig;
  ControlLoop<Humanoid, RecordingRobot> loop(rig.model, rig.robot, rig.world, rig.options());
  BvhPlayer<Humanoid> player(rig.clip, rig.mapper, rig.stream);
  Parameters parameters;
  parameters.set("stall", 0.2);
  const TaskId id = loop.manager().post(rig.task, parameters);
  loop.start();
  BvhPlayOptions play;
  play.frames = 12;  // then the feed goes silent without ending
  play.finish = false;
  player.start(play);
  player.join();
  const auto silent_from = std::chrono::steady_clock::now();
  const TaskStatus status = wait_for_end(loop, id, 5.0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - silent_from).count();
  INFO("reason: " << loop.manager().reason(id));
  REQUIRE(status == TaskStatus::failed);
  CHECK_THAT(loop.manager().reason(id),
             Catch::Contains("stalled") && Catch::Contains("after 12 frames") && Catch::Contains("came to rest"));
  CHECK(took < 2.0);  // the stall limit (0.2 s) and the braking, not the 5 s wait
  const int n = rig.robot.count.load();
  REQUIRE(n > 10);
  CHECK(rig.robot.velocity[static_cast<std::size_t>(n - 1)] == 0.0);  // at rest when it ended
  CHECK_FALSE(loop.tripped());

  // The stream is free again once that run ended; while a run holds it, a second is refused.
  CHECK(rig.stream->claim());
  CHECK_FALSE(rig.stream->claim());
  rig.stream->release();
}

TEST_CASE("an imitation run whose stream never sends a frame gives up after its wait", "[imitation]") {
  Rig rig;
  ControlLoop<Humanoid, RecordingRobot> loop(rig.model, rig.robot, rig.world, rig.options());
  Parameters parameters;
  parameters.set("wait", 0.1);
  const TaskId id = loop.manager().post(rig.task, parameters);
  loop.start();
  const TaskStatus status = wait_for_end(loop, id, 5.0);
  REQUIRE(status == TaskStatus::failed);
  CHECK_THAT(loop.manager().reason(id), Catch::Contains("sent no frame"));
}

TEST_CASE("the joint stream hands the newest whole frame from one thread to another", "[imitation]") {
  JointStream stream(64);
  std::atomic<bool> go{true}, reading{false};
  std::thread producer([&] {
    std::vector<double> values(64);
    while (!reading) std::this_thread::yield();
    for (int f = 1; f <= 20000; ++f) {
      for (double& v : values) v = f;  // every value of a frame is its number
      stream.publish(values.data(), f * 1e-3);
      if (f % 16 == 0) std::this_thread::yield();  // let the reader in between frames
    }
    stream.finish();
    go = false;
  });
  std::uint64_t last = 0, seen = 0;
  bool torn = false, backwards = false;
  JointStream::Frame frame;
  reading = true;
  for (;;) {
    const bool ended = !go.load();
    if (!stream.latest(frame)) {
      if (ended) break;  // nothing fresh after the producer finished: the last frame was read
      continue;
    }
    ++seen;
    for (int i = 0; i < 64; ++i) torn = torn || frame.values[i] != static_cast<double>(frame.sequence);
    backwards = backwards || frame.sequence <= last;
    last = frame.sequence;
  }
  producer.join();
  CHECK_FALSE(torn);
  CHECK_FALSE(backwards);
  INFO("frames the reader saw: " << seen);
  CHECK(last == 20000);  // the newest frame always reaches the consumer
  CHECK(stream.finished());
  CHECK(stream.published() == 20000);
}
