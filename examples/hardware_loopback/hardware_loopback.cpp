// A robot in another process, driven as a real one is (issue 15; docs/execution.md, "On a real
// robot"). The program forks: the child is "the robot", a kinematic simulation of the dual-arm
// robot on its own 2 ms clock that takes the newest command packet each period and sends a state
// packet over a local socket (socketpair(AF_UNIX, SOCK_SEQPACKET)), stamped with the time it was
// measured; the parent
// is the controller: a robot interface over that socket (a receiving thread keeps the latest
// state in a seqlock, so read() never blocks; write() sends without waiting) and the
// ControlLoop running the wave on it at 2 ms.
//
// After 2 s of waving the robot process is frozen (SIGSTOP), as a hung driver would be: no state
// arrives any more, the watchdog stops every task and the loop holds. The program checks that the
// arm moved in the robot process, that the loop kept its period (at most 1% of deadlines missed:
// this machine misses some even for a thread that only sleeps), and that the watchdog tripped
// saying why; it prints the figures and exits 0 when all hold (ctest runs it).
#include <taskmatrix/exec/control_loop.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/task/canned.hpp>

#include <dualarm/dualarm.hpp>

#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

using namespace taskmatrix;
using R = robots::DualArm;

namespace {

constexpr int max_joints = 64;
constexpr std::uint32_t state_magic = 0x54535441, command_magic = 0x54434d44;  // "TSTA", "TCMD"

// What the robot sends: its measured state and when it was measured (steady clock, s).
struct StatePacket {
  std::uint32_t magic = state_magic;
  std::uint32_t dof = 0;
  double stamp = 0;
  double position[max_joints] = {}, velocity[max_joints] = {};
  double base[3] = {};
};
// What the controller sends: one period's set-points.
struct CommandPacket {
  std::uint32_t magic = command_magic;
  std::uint32_t dof = 0;
  double position[max_joints] = {}, velocity[max_joints] = {}, acceleration[max_joints] = {};
  double base_velocity[3] = {};
};

void put_state(const RobotState<R>& s, StatePacket& p) {
  p.dof = static_cast<std::uint32_t>(s.position.size());
  for (int i = 0; i < s.position.size(); ++i) {
    p.position[i] = s.position(i);
    p.velocity[i] = s.velocity(i);
  }
  p.base[0] = s.base.x;
  p.base[1] = s.base.y;
  p.base[2] = s.base.yaw;
}

// The robot: runs on its own clock, as a robot's controller does. Every period it takes the
// newest command that came in (or keeps the last one), steps its simulation and sends the state.
[[noreturn]] void robot_process(int fd, const RobotModel<R>& m, const RobotState<R>& initial, double period) {
  sched_param param{};  // a robot's controller runs real-time; when that is refused, it runs anyway
  param.sched_priority = 70;
  pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  KinematicSimulator<R> sim(m, period, initial);
  RobotCommand<R> command = sim.hold();
  StatePacket state;
  CommandPacket packet;
  auto next = std::chrono::steady_clock::now();
  for (;;) {
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(period));
    for (;;) {  // commands until the period is over, the newest kept
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(next - std::chrono::steady_clock::now());
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(std::max<long>(0, left.count()))) <= 0) break;
      const ssize_t got = recv(fd, &packet, sizeof packet, MSG_DONTWAIT);
      if (got == 0 || (got < 0 && errno != EAGAIN)) _exit(0);  // the controller went away
      if (got != static_cast<ssize_t>(sizeof packet) || packet.magic != command_magic ||
          packet.dof != static_cast<std::uint32_t>(m.dof()))
        continue;
      for (int i = 0; i < m.dof(); ++i) {
        command.position(i) = packet.position[i];
        command.velocity(i) = packet.velocity[i];
        command.acceleration(i) = packet.acceleration[i];
      }
      command.base_velocity = BaseVelocity{packet.base_velocity[0], packet.base_velocity[1], packet.base_velocity[2]};
    }
    std::this_thread::sleep_until(next);
    sim.step(command);
    put_state(sim.state(), state);
    state.stamp = steady_seconds();
    send(fd, &state, sizeof state, MSG_DONTWAIT);  // a full socket drops a state: the next is newer
  }
}

// The controller's robot interface over the socket. A thread receives state packets into a
// seqlock; read() copies the latest out without blocking; write() sends without waiting.
class SocketRobot {
public:
  SocketRobot(int fd, const RobotModel<R>& m, double period) : fd_(fd), m_(&m), period_(period) {
    receiver_ = std::thread([this] { receive(); });
  }
  ~SocketRobot() {
    stop_ = true;
    receiver_.join();
  }
  double period() const noexcept { return period_; }
  bool read(RobotState<R>& state, double& stamp) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      const unsigned before = sequence_.load(std::memory_order_acquire);
      if (before == 0) return false;  // nothing received yet
      if (before % 2 == 1) continue;  // being written
      StatePacket copy;
      std::memcpy(&copy, &latest_, sizeof copy);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (sequence_.load(std::memory_order_relaxed) != before) continue;
      for (int i = 0; i < m_->dof(); ++i) {
        state.position(i) = copy.position[i];
        state.velocity(i) = copy.velocity[i];
        state.acceleration(i) = 0;
      }
      state.base = BasePose{copy.base[0], copy.base[1], copy.base[2]};
      stamp = copy.stamp;
      return true;
    }
    return false;
  }
  bool write(const RobotCommand<R>& command) {
    CommandPacket packet;
    packet.dof = static_cast<std::uint32_t>(m_->dof());
    for (int i = 0; i < m_->dof(); ++i) {
      packet.position[i] = command.position(i);
      packet.velocity[i] = command.velocity.size() ? command.velocity(i) : 0.0;
      packet.acceleration[i] = command.acceleration.size() ? command.acceleration(i) : 0.0;
    }
    packet.base_velocity[0] = command.base_velocity.forward;
    packet.base_velocity[1] = command.base_velocity.left;
    packet.base_velocity[2] = command.base_velocity.turn;
    // A frozen robot stops reading: the socket fills and writes fail, which the watchdog sees too.
    return send(fd_, &packet, sizeof packet, MSG_DONTWAIT) == static_cast<ssize_t>(sizeof packet);
  }
  // Waits (not in the loop) until the first state has arrived.
  bool wait_for_state(double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (sequence_.load() == 0 && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return sequence_.load() != 0;
  }

private:
  void receive() {
    StatePacket packet;
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      if (recv(fd_, &packet, sizeof packet, 0) != static_cast<ssize_t>(sizeof packet) || packet.magic != state_magic)
        continue;
      sequence_.fetch_add(1, std::memory_order_acq_rel);  // odd: writing
      std::atomic_thread_fence(std::memory_order_release);
      std::memcpy(&latest_, &packet, sizeof packet);
      sequence_.fetch_add(1, std::memory_order_release);  // even: done
    }
  }

  int fd_;
  const RobotModel<R>* m_;
  double period_;
  StatePacket latest_;
  std::atomic<unsigned> sequence_{0};
  std::atomic<bool> stop_{false};
  std::thread receiver_;
};

}  // namespace

int main() {
  const RobotModel<R> m = io::load_robot_model<R>();
  if (m.dof() > max_joints) return std::fprintf(stderr, "hardware_loopback: too many joints\n"), 1;
  const double period = 0.002;
  RobotState<R> initial(m);
  const std::string postures = io::robots_directory() + "/dualarm/postures/";
  io::read_posture(m, postures + "rest.xml").apply_to(initial.position);
  io::read_posture(m, postures + "wave-posture.xml").apply_to(initial.position);

  int fds[2];
  if (socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) != 0) return std::perror("socketpair"), 1;
  const pid_t robot_pid = fork();
  if (robot_pid < 0) return std::perror("fork"), 1;
  if (robot_pid == 0) {
    close(fds[0]);
    robot_process(fds[1], m, initial, period);
  }
  close(fds[1]);

  int failures = 0;
  auto check = [&](bool ok, const std::string& what) {
    std::printf("  [%s] %s\n", ok ? "ok" : "FAILED", what.c_str());
    failures += ok ? 0 : 1;
  };
  {
    SocketRobot robot(fds[0], m, period);
    if (!robot.wait_for_state(5.0)) return std::fprintf(stderr, "hardware_loopback: the robot sent no state\n"), 1;
    WorldState world;
    ControlLoopOptions options;
    options.max_state_age = 0.050;  // well above the stalls a loaded machine gives the robot process
    ControlLoop<R, SocketRobot> loop(m, robot, world, options);
    auto wave = std::make_shared<CannedTask<R>>("wave",
                                                std::make_shared<const TrajectorySet<R>>(io::read_trajectory_set(
                                                    m, io::robots_directory() + "/dualarm/motions/wave.xml")),
                                                true, "rightarm");
    Parameters waving;
    waving.set("duration", 30.0);
    waving.set("period", 1.0);
    const TaskId id = loop.manager().post(wave, waving);
    RobotState<R> before(m);
    double stamp = 0;
    robot.read(before, stamp);
    loop.start();
    std::printf("hardware_loopback: the robot is process %d; the loop runs %s\n", static_cast<int>(robot_pid),
                loop.realtime().c_str());
    std::this_thread::sleep_for(std::chrono::seconds(2));
    const ControlLoopStats waving_stats = loop.stats();
    RobotState<R> moved(m);
    robot.read(moved, stamp);
    kill(robot_pid, SIGSTOP);  // the robot's driver hangs
    const auto frozen = std::chrono::steady_clock::now();
    while (!loop.tripped() && std::chrono::steady_clock::now() - frozen < std::chrono::seconds(2))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const double noticed = std::chrono::duration<double>(std::chrono::steady_clock::now() - frozen).count();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    loop.stop();
    const ControlLoopStats stats = loop.stats();

    double most = 0;
    for (int joint : m.chains[m.chains.at("rightarm")].joints)
      most = std::max(most, std::abs(moved.position(joint) - before.position(joint)));
    std::printf("  waving: %ld periods, %ld missed, worst tick %.1f us, worst period %.3f ms\n", waving_stats.periods,
                waving_stats.missed, waving_stats.worst_tick * 1e6, waving_stats.worst_period * 1e3);
    std::printf("  the robot froze: the watchdog noticed after %.1f ms: %s\n", noticed * 1e3, loop.watchdog().c_str());
    std::printf("  in all: %ld periods, p99.9 between wake-ups %.3f ms\n", stats.periods, stats.p999_period * 1e3);
    check(waving_stats.periods >= 800, "the loop ran at its period against the robot process");
    check(most > 0.05, "the wave moved the arm in the robot process (" + std::to_string(most) + " rad)");
    // Not 0: on a kernel without full preemption the machine itself wakes a real-time thread a
    // period late now and then (docs/benchmarks.md, the control loop's floor row).
    check(waving_stats.missed * 100 <= waving_stats.periods,
          "at most 1% of deadlines missed while waving (" + std::to_string(waving_stats.missed) + ")");
    check(loop.tripped() && loop.watchdog().find("ms old") != std::string::npos,
          "the watchdog tripped on the stale state, saying so");
    check(noticed < 0.25, "within 250 ms of the robot freezing");
    check(loop.manager().status(id) == TaskStatus::force_quit, "the wave was stopped");
  }
  kill(robot_pid, SIGKILL);
  waitpid(robot_pid, nullptr, 0);
  close(fds[0]);
  std::printf("hardware_loopback: %s\n", failures == 0 ? "all checks passed" : "some checks FAILED");
  return failures == 0 ? 0 : 1;
}
