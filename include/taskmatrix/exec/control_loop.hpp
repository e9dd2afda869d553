#pragma once
/// \file control_loop.hpp
/// ControlLoop: the execution manager run against a robot interface (exec/robot_interface.hpp)
/// on a thread of its own at a fixed period, as on a real robot.
///
/// Every period the loop wakes on an absolute clock (clock_nanosleep, CLOCK_MONOTONIC, so a late
/// period does not shift the next ones), reads the measured state, ticks the manager, writes the
/// command, and then, in what is left of the period, calls service() (admissions, and handing
/// long work to the planning workers, which the loop's manager always has). When permitted it
/// runs under SCHED_FIFO with its memory locked (mlockall); when not, it runs anyway and
/// realtime() says why not. It measures every period: how late it woke, how long the tick and
/// service() took, the time between wake-ups, and the periods whose command was written after
/// the period had ended (missed deadlines).
///
/// A **watchdog** guards the robot: a state older than ControlLoopOptions::max_state_age, a read
/// that fails or a write that fails stops every task (force-quit), holds the last safe set-points
/// (standing still) and says why (watchdog()); the loop then only holds, until it is stopped.
///
/// While it runs, other threads may call manager().post(), preempt() and force_quit() (any
/// thread, always) and the loop's own accessors; everything else on the manager only while the
/// loop is stopped.

#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/exec/robot_interface.hpp>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace taskmatrix {

/// How a ControlLoop runs.
struct ControlLoopOptions {
  /// The manager's sizes and limits (its period is the interface's; its planning_threads at least 1).
  ManagerOptions manager;
  /// s; a measured state older than this stops every task (0: three periods).
  double max_state_age = 0;
  bool realtime = true;  ///< ask for SCHED_FIFO and locked memory (run anyway when refused)
  int priority = 80;     ///< the SCHED_FIFO priority
};

/// What a ControlLoop measured, s unless said otherwise.
struct ControlLoopStats {
  long periods = 0;            ///< periods run
  long missed = 0;             ///< periods whose command was written after the period had ended
  double worst_tick = 0;       ///< the longest tick()
  double worst_service = 0;    ///< the longest service() in a period's slack
  double worst_wake_late = 0;  ///< the latest wake-up after its scheduled time
  double worst_period = 0;     ///< the longest time between two wake-ups
  double p999_period = 0;      ///< 99.9% of the times between wake-ups were at most this (1 us bins)
  double mean_period = 0;      ///< the mean time between wake-ups
};

/// The execution manager of robot `R` run against the robot interface `Interface` on a thread of
/// its own (see the file's comment).
template <class R, class Interface>
class ControlLoop {
  static_assert(is_robot_interface<Interface, R>::value,
                "ControlLoop: Interface must have period(), read(RobotState<R>&, double&) and "
                "write(const RobotCommand<R>&) (exec/robot_interface.hpp)");

public:
  /// A loop for `model` on `robot` (both must outlive it) in `world`. Reads the robot once to
  /// start from its state; throws ModelError when it cannot.
  ControlLoop(const RobotModel<R>& model, Interface& robot, WorldState& world, ControlLoopOptions options = {})
      : robot_(&robot),
        options_(with_defaults(options, robot.period())),
        measured_(model),
        manager_(model, measured_, world, options_.manager),
        histogram_(histogram_bins, 0) {
    double stamp = 0;
    if (!robot.read(measured_, stamp)) throw ModelError("ControlLoop: the robot interface gave no state to start from");
    command_ = RobotCommand<R>{measured_.position, model.constant(0), model.constant(0), {}};
    held_ = command_;
  }
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;
  /// Stops the loop (see stop()).
  ~ControlLoop() { stop(); }

  /// The manager: post(), preempt() and force_quit() from any thread at any time; the rest only
  /// while the loop is stopped.
  ExecutionManager<R>& manager() noexcept { return manager_; }
  /// The control period, s.
  double period() const noexcept { return options_.manager.period; }

  /// Starts the loop's thread (no effect when it runs). After stop(), the manager's clock goes on
  /// from where it stopped (a run keeps its timing; the manager never sees time go back).
  void start() {
    if (thread_.joinable()) return;
    running_ = true;
    thread_ = std::thread([this] { loop(); });
    std::unique_lock<std::mutex> lock(mutex_);
    started_.wait(lock, [this] { return ready_; });  // the scheduling outcome is known on return
  }
  /// Stops the loop after its current period and joins its thread; unlocks memory it locked.
  void stop() {
    if (!thread_.joinable()) return;
    running_ = false;
    thread_.join();
    if (locked_) munlockall();
    locked_ = false;
  }
  /// True while the loop's thread runs.
  bool running() const noexcept { return running_; }

  /// How the loop is scheduled: "SCHED_FIFO priority 80, memory locked", or why it is not.
  std::string realtime() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return realtime_;
  }
  /// True when the loop got SCHED_FIFO.
  bool fifo() const noexcept { return fifo_; }
  /// Empty, or why the watchdog stopped every task.
  std::string watchdog() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return watchdog_;
  }
  /// True once the watchdog has tripped.
  bool tripped() const noexcept { return tripped_; }
  /// What the loop measured: while it runs, the counts and worst times of a recent period
  /// (p999_period and mean_period 0); once it is stopped, all of it.
  ControlLoopStats stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    ControlLoopStats out = stats_;
    if (running_ || thread_.joinable()) return out;  // the histogram is the loop's until it stops
    long seen = 0;
    const long wanted = static_cast<long>(std::ceil(0.999 * static_cast<double>(intervals_)));
    for (std::size_t bin = 0; bin < histogram_.size() && intervals_ > 0; ++bin) {
      seen += histogram_[bin];
      if (seen >= wanted) {
        out.p999_period = std::min((static_cast<double>(bin) + 1) * 1e-6, out.worst_period);  // the bin's top
        break;
      }
    }
    if (intervals_ > 0 && seen < wanted) out.p999_period = out.worst_period;
    out.mean_period = intervals_ > 0 ? interval_sum_ / static_cast<double>(intervals_) : 0;
    return out;
  }
  /// The set-points last written (published as stats() are).
  RobotCommand<R> command() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return written_;
  }

private:
  static constexpr std::size_t histogram_bins = 100000;  // 1 us bins to 100 ms

  static ControlLoopOptions with_defaults(ControlLoopOptions options, double period) {
    if (!(period > 0)) throw ModelError("ControlLoop: the robot interface's period must be positive");
    options.manager = detail::manager::with_source_period(options.manager, period);
    options.manager.planning_threads = std::max<std::size_t>(options.manager.planning_threads, 1);
    if (!(options.max_state_age > 0)) options.max_state_age = 3 * period;
    return options;
  }

  static timespec to_timespec(long long ns) {
    timespec t{};
    t.tv_sec = static_cast<time_t>(ns / 1000000000LL);
    t.tv_nsec = static_cast<long>(ns % 1000000000LL);
    return t;
  }
  static long long now_ns() noexcept {
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<long long>(t.tv_sec) * 1000000000LL + t.tv_nsec;
  }

  // SCHED_FIFO and mlockall, when asked and permitted; says what it got.
  void schedule() {
    std::string what;
    if (!options_.realtime) {
      what = "SCHED_OTHER (ControlLoopOptions::realtime is off)";
    } else {
      sched_param param{};
      param.sched_priority = options_.priority;
      const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
      if (error == 0) {
        fifo_ = true;
        what = "SCHED_FIFO priority " + std::to_string(options_.priority);
      } else {
        what = std::string("SCHED_OTHER: SCHED_FIFO was refused (") + std::strerror(error) +
               "): run as root, or give the user an rtprio limit (/etc/security/limits.conf) or CAP_SYS_NICE";
      }
      if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
        locked_ = true;
        what += ", memory locked";
      } else {
        what += std::string(", memory not locked (mlockall: ") + std::strerror(errno) +
                "; raise the memlock limit or give CAP_IPC_LOCK)";
      }
    }
    // Touch the stack the loop will use, so its pages are there before the first period.
    volatile char stack[64 * 1024];
    for (std::size_t i = 0; i < sizeof stack; i += 4096) stack[i] = 0;
    std::lock_guard<std::mutex> lock(mutex_);
    realtime_ = what;
    ready_ = true;
    started_.notify_all();
  }

  // Stops every task and holds: the watchdog.
  void trip(const std::string& why) {
    tripped_ = true;
    manager_.for_each_running([&](TaskId id, const std::string&, ChainSet, TaskId parent) {
      if (parent == 0) manager_.force_quit(id);
    });
    std::lock_guard<std::mutex> lock(mutex_);  // once, on the way to holding still
    watchdog_ = why;
  }

  void loop() {
    schedule();
    const long long period = static_cast<long long>(std::llround(options_.manager.period * 1e9));
    long long wake = now_ns();
    long long last_wake = 0;
    bool held = tripped_;  // restarted after a trip: still holding
    while (running_) {
      wake += period;
      const timespec at = to_timespec(wake);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {}
      const long long woke = now_ns();
      double stamp = 0;
      const bool read = robot_->read(measured_, stamp);
      const double age = steady_seconds() - stamp;
      if (!tripped_ && !read) trip("the robot interface gave no state: every task stopped, holding");
      if (!tripped_ && age > options_.max_state_age) {
        char why[160];
        std::snprintf(why, sizeof why,
                      "the measured state is %.1f ms old (the limit is %.1f ms): every task stopped, holding",
                      age * 1e3, options_.max_state_age * 1e3);
        trip(why);
      }
      const long long ticked_from = now_ns();
      if (!held) manager_.tick(static_cast<double>(ticks_) * options_.manager.period, command_);
      if (tripped_ && !held) {  // the tick ended every run, leaving its joints at their safe set-points
        held = true;
        held_ = command_;
        held_.velocity.setZero();
        held_.acceleration.setZero();
        held_.base_velocity = BaseVelocity{};
      }
      const long long ticked = now_ns();
      const bool wrote = robot_->write(held ? held_ : command_);
      const long long written = now_ns();
      if (!wrote && !tripped_) trip("the command could not be written: every task stopped, holding");
      long long served = written;
      if (!tripped_) {
        manager_.service();
        served = now_ns();
      }
      ++own_.periods;
      if (written > wake + period) ++own_.missed;
      own_.worst_tick = std::max(own_.worst_tick, static_cast<double>(ticked - ticked_from) * 1e-9);
      own_.worst_service = std::max(own_.worst_service, static_cast<double>(served - written) * 1e-9);
      own_.worst_wake_late = std::max(own_.worst_wake_late, static_cast<double>(woke - wake) * 1e-9);
      if (last_wake != 0) {
        const long long interval = woke - last_wake;
        own_.worst_period = std::max(own_.worst_period, static_cast<double>(interval) * 1e-9);
        const auto bin = static_cast<std::size_t>(std::clamp<long long>(interval / 1000, 0, histogram_bins - 1));
        ++histogram_[bin];
        ++intervals_;
        interval_sum_ += static_cast<double>(interval) * 1e-9;
      }
      last_wake = woke;
      // Published for other threads when nobody is reading: the loop never waits for a reader.
      if (mutex_.try_lock()) {
        stats_ = own_;
        written_.position = (held ? held_ : command_).position;  // sized once: no allocation
        mutex_.unlock();
      }
      ++ticks_;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    stats_ = own_;
    written_.position = (held ? held_ : command_).position;
  }

  Interface* robot_;
  ControlLoopOptions options_;
  RobotState<R> measured_;  // what the manager reads: refreshed every period
  ExecutionManager<R> manager_;
  long long ticks_ = 0;  // periods ticked: the manager's clock, kept across stop() and start()
  RobotCommand<R> command_, held_, written_;
  std::vector<long> histogram_;
  long intervals_ = 0;
  double interval_sum_ = 0;
  ControlLoopStats own_;      // the loop's
  ControlLoopStats stats_;    // published: under mutex_
  mutable std::mutex mutex_;  // stats_, the strings and written_; the loop only try_locks it
  std::condition_variable started_;
  bool ready_ = false;
  std::string realtime_, watchdog_;
  std::atomic<bool> running_{false}, fifo_{false}, tripped_{false};
  bool locked_ = false;
  std::thread thread_;
};

}  // namespace taskmatrix
