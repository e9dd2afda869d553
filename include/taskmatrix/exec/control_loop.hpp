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
/// A **supervisor** thread guards the loop itself: when one tick() or service() has taken longer
/// than ControlLoopOptions::max_busy (a task's step() that hangs, say), it takes the robot over,
/// writing the last set-points the loop wrote every period (holding still), and says who was
/// stepping (watchdog()); the loop, when its call returns, ends every task and writes no more. C++
/// cannot stop a function from outside: a step() that never returns keeps the loop's thread, but
/// the robot is held. The manager's step budget (ManagerOptions::step_budget, max_busy unless
/// set) also ends a task whose step() took longer than that, once it returns.
///
/// While it runs the loop's thread is the manager's control thread. Other threads may call the
/// manager's request(), post(), preempt(), force_quit() and its queries (status(), reason(),
/// outputs(), running(), queued(), idle(), holder(), chains_in_use(), for_each_running()), which
/// read what the loop published at its last tick, and the loop's own accessors; tick() and
/// service() are the loop's. After stop() the thread that stopped it is the control thread again.

#include <taskmatrix/exec/detail/interval_histogram.hpp>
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
  /// s one tick() or service() may take before the supervisor takes the robot over and every
  /// task is stopped (0: twenty periods, at least 20 ms: above a loaded machine's stalls); also
  /// the manager's step budget unless that is set.
  double max_busy = 0;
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
  long supervised = 0;         ///< periods the supervisor held the robot (the loop was stuck)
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
        manager_(model, measured_, world, options_.manager) {
    double stamp = 0;
    if (!robot.read(measured_, stamp)) throw ModelError("ControlLoop: the robot interface gave no state to start from");
    command_ = RobotCommand<R>{measured_.position, model.constant(0), model.constant(0), {}};
    held_ = command_;
    last_written_ = command_;
    supervised_hold_ = command_;
  }
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;
  /// Stops the loop (see stop()).
  ~ControlLoop() { stop(); }

  /// The manager: requests, stops and queries from any thread at any time (see the file's
  /// comment); tick() and service() never while the loop runs.
  ExecutionManager<R>& manager() noexcept { return manager_; }
  /// The control period, s.
  double period() const noexcept { return options_.manager.period; }

  /// Starts the loop's thread (no effect when it runs). After stop(), the manager's clock goes on
  /// from where it stopped (a run keeps its timing; the manager never sees time go back).
  void start() {
    if (thread_.joinable()) return;
    running_ = true;
    busy_since_ = 0;  // a supervisor that held the robot before stop() gave it back to the (holding) loop
    thread_ = std::thread([this] { loop(); });
    {
      std::unique_lock<std::mutex> lock(mutex_);
      started_.wait(lock, [this] { return ready_; });  // the scheduling outcome is known on return
    }
    supervisor_ = std::thread([this] { supervise(); });
  }
  /// Stops the loop after its current period and joins its thread; unlocks memory it locked.
  void stop() {
    if (!thread_.joinable()) return;
    running_ = false;
    thread_.join();
    supervisor_.join();
    manager_.claim_control_thread();  // the loop's thread is gone: queries read the slots again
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
    out.supervised = supervised_.load(std::memory_order_relaxed);
    if (running_ || thread_.joinable()) return out;  // the histogram is the loop's until it stops
    out.p999_period = histogram_.quantile(0.999);
    out.mean_period = histogram_.mean();
    return out;
  }
  /// The set-points last written (published as stats() are).
  RobotCommand<R> command() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return written_;
  }

private:
  static ControlLoopOptions with_defaults(ControlLoopOptions options, double period) {
    if (!(period > 0)) throw ModelError("ControlLoop: the robot interface's period must be positive");
    options.manager = detail::manager::with_source_period(options.manager, period);
    options.manager.planning_threads = std::max<std::size_t>(options.manager.planning_threads, 1);
    if (!(options.max_state_age > 0)) options.max_state_age = 3 * period;
    if (!(options.max_busy > 0)) options.max_busy = std::max(20 * period, 0.020);
    if (!(options.manager.step_budget > 0)) options.manager.step_budget = options.max_busy;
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
    manager_.claim_control_thread();  // before start() returns: other threads' calls read the board from now on
    std::lock_guard<std::mutex> lock(mutex_);
    realtime_ = what;
    ready_ = true;
    started_.notify_all();
  }

  // Makes `to` the command that holds `from`'s set-points standing still: no feed-forward, the base
  // still. Both are sized once (in the constructor), so nothing is allocated.
  static void hold_still(RobotCommand<R>& to, const RobotCommand<R>& from) noexcept {
    to.position = from.position;
    to.velocity.setZero();
    to.acceleration.setZero();
    to.base_velocity = BaseVelocity{};
  }

  // Stops every task and holds: the watchdog (the loop's thread).
  void trip(const std::string& why) {
    tripped_ = true;
    stop_every_task();
    std::lock_guard<std::mutex> lock(mutex_);  // once, on the way to holding still
    if (watchdog_.empty()) watchdog_ = why;
  }
  void stop_every_task() {
    manager_.for_each_running([&](TaskId id, const std::string&, ChainSet, TaskId parent) {
      if (parent == 0) manager_.force_quit(id);
    });
  }

  // Runs `call` (a tick or service) marked busy from `from` (ns) for the supervisor; false when the
  // supervisor took the robot over meanwhile (the loop must not touch the robot again).
  template <class F>
  bool guarded(long long from, F&& call) {
    busy_since_.store(from, std::memory_order_release);  // after what the loop last wrote: see supervise()
    call();
    long long expected = from;
    return busy_since_.compare_exchange_strong(expected, 0, std::memory_order_acq_rel);
  }

  // The loop's thread, back from a call the supervisor gave up on: one tick (never written) ends
  // every task; what the loop holds if it is started again is what the supervisor held.
  void end_supervised() {
    stop_every_task();
    manager_.tick(static_cast<double>(++ticks_) * options_.manager.period, command_);
    hold_still(held_, last_written_);
  }

  // The supervisor's thread: every period, whether the loop has been busy longer than max_busy;
  // if so it wins busy_since_ (so the loop's own write can no longer come) and from then on writes
  // the last written set-points, standing still, every period.
  void supervise() {
    if (fifo_) {
      sched_param param{};
      param.sched_priority = std::min(options_.priority + 1, sched_get_priority_max(SCHED_FIFO));
      pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);  // above the loop, so a spinning step cannot starve it
    }
    const long long period = static_cast<long long>(std::llround(options_.manager.period * 1e9));
    const long long limit = static_cast<long long>(std::llround(options_.max_busy * 1e9));
    long long wake = now_ns();
    bool holding = false;
    while (running_) {
      wake += period;
      const timespec at = to_timespec(wake);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {}
      if (!holding) {
        long long since = busy_since_.load(std::memory_order_acquire);
        if (since <= 0 || now_ns() - since <= limit ||
            !busy_since_.compare_exchange_strong(since, -1, std::memory_order_acq_rel))
          continue;
        holding = true;
        take_over(static_cast<double>(now_ns() - since) * 1e-9);
      }
      robot_->write(supervised_hold_);
      supervised_.fetch_add(1, std::memory_order_relaxed);
    }
  }

  // The supervisor wins the robot: what it holds, and why.
  void take_over(double busy) {
    hold_still(supervised_hold_, last_written_);  // the loop wrote it before it went busy (busy_since_ orders it)
    const TaskId culprit = manager_.stepping();
    std::string who = "the loop's tick or service()";
    if (culprit != 0)
      manager_.for_each_running([&](TaskId id, const std::string& name, ChainSet, TaskId) {
        if (id == culprit) who = "task '" + name + "' (#" + std::to_string(id) + ") in its step() or start()";
      });
    char why[96];
    std::snprintf(why, sizeof why, " has been busy %.1f ms (the limit is %.1f ms)", busy * 1e3,
                  options_.max_busy * 1e3);
    tripped_ = true;
    std::lock_guard<std::mutex> lock(mutex_);
    if (watchdog_.empty())
      watchdog_ =
          who + why + ": the supervisor holds the robot at its last set-points; every task stops when it returns";
  }

  void loop() {
    schedule();
    const long long period = static_cast<long long>(std::llround(options_.manager.period * 1e9));
    long long wake = now_ns();
    long long last_wake = 0;
    bool held = tripped_;     // restarted after a trip: still holding
    bool supervised = false;  // the supervisor has the robot: the loop touches it no more
    while (running_) {
      wake += period;
      const timespec at = to_timespec(wake);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {}
      if (supervised) continue;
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
      if (!held && !guarded(ticked_from,
                            [&] { manager_.tick(static_cast<double>(ticks_) * options_.manager.period, command_); })) {
        supervised = held = true;  // stuck past max_busy: end every task, unwritten; the supervisor holds
        end_supervised();
        continue;
      }
      if (tripped_ && !held) {  // the tick ended every run, leaving its joints at their safe set-points
        held = true;
        hold_still(held_, command_);
      }
      const long long ticked = now_ns();
      const RobotCommand<R>& out = held ? held_ : command_;
      const bool wrote = robot_->write(out);
      last_written_.position = out.position;  // sized once: no allocation
      const long long written = now_ns();
      if (!wrote && !tripped_) trip("the command could not be written: every task stopped, holding");
      long long served = written;
      if (!tripped_) {
        if (!guarded(written, [&] { manager_.service(); })) {
          supervised = held = true;
          end_supervised();
          continue;
        }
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
        histogram_.add(interval);
      }
      last_wake = woke;
      // Published for other threads when nobody is reading: the loop never waits for a reader.
      if (mutex_.try_lock()) {
        stats_ = own_;
        written_.position = out.position;  // sized once: no allocation
        mutex_.unlock();
      }
      ++ticks_;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    stats_ = own_;
    written_.position = (supervised ? last_written_ : held ? held_ : command_).position;
  }

  Interface* robot_;
  ControlLoopOptions options_;
  RobotState<R> measured_;  // what the manager reads: refreshed every period
  ExecutionManager<R> manager_;
  long long ticks_ = 0;  // periods ticked: the manager's clock, kept across stop() and start()
  RobotCommand<R> command_, held_, written_;
  detail::IntervalHistogram histogram_;   // the times between wake-ups
  RobotCommand<R> last_written_;          // what the loop wrote last: the supervisor holds it
  RobotCommand<R> supervised_hold_;       // the supervisor's: what it writes once it holds
  std::atomic<long long> busy_since_{0};  // ns the loop's tick or service began; 0 outside; -1 taken over
  std::atomic<long> supervised_{0};       // periods the supervisor wrote
  std::thread supervisor_;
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
