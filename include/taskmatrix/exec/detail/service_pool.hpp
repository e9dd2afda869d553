#pragma once
/// \file service_pool.hpp
/// The execution manager's planning workers: the threads that do the long work runs ask for
/// (TaskRun::needs_service: planning, IK searches) off the control thread, when
/// ManagerOptions::planning_threads is not 0.
///
/// The manager hands a run over in service() as a ServiceJob: the run itself (which the manager
/// neither steps nor stops nor frees until the job comes back) and copies of what the run reads,
/// the measured state and the world as they were, so the worker never reads anything the control
/// thread writes. A worker calls the run's service() with them; the manager takes the finished job
/// back in a later service() and acts on its result then, or drops it when the run ended
/// meanwhile. Jobs go in and out through two queues under one mutex, which only service() and the
/// workers take: tick() never touches the pool.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/exec/detail/safety.hpp>
#include <taskmatrix/exec/execution_log.hpp>
#include <taskmatrix/task/task.hpp>

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace taskmatrix::detail::manager {

// One run's long work, handed to a worker: the run, the copies its service() reads, and what
// it answered.
template <class R>
struct ServiceJob {
  ServiceJob(TaskRun<R>& run_, TaskId id_, int slot_, const RobotState<R>& robot_, const WorldState& world_)
      : run(&run_), id(id_), slot(slot_), robot(robot_), world(world_) {}
  TaskRun<R>* run;      // owned by the manager's slot, which keeps it until the job is back
  TaskId id;            // the run's id: the slot is not reused while its job is out, but check anyway
  int slot;             // where it lives
  RobotState<R> robot;  // the measured state when it was handed over
  WorldState world;     // the world then (service() may read it; what it writes there is lost)
  double time = 0, step = 0;
  ChainSet granted;
  std::array<ChainId, max_request_terms> resolved{};
  Outbox outbox;      // what service() posted, delivered when the job is taken back
  StepResult result;  // what service() returned
  double took = 0;    // s the worker spent on it
};

// A fixed set of worker threads running ServiceJobs, started with the manager and joined with
// it (a job in progress is finished first: a plan runs to its budget).
template <class R>
class ServicePool {
public:
  // `threads` workers for runs of `model` (0: none; the manager then serves runs itself).
  ServicePool(const RobotModel<R>& model, std::size_t threads) : model_(&model) {
    workers_.reserve(threads);
    for (std::size_t i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
  }
  ~ServicePool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_all();
    for (auto& worker : workers_) worker.join();
  }
  ServicePool(const ServicePool&) = delete;
  ServicePool& operator=(const ServicePool&) = delete;

  // True when there are workers.
  bool enabled() const noexcept { return !workers_.empty(); }

  // Hands `job` to the next free worker.
  void submit(std::unique_ptr<ServiceJob<R>> job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      todo_.push_back(std::move(job));
    }
    ready_.notify_one();
  }

  // The jobs finished since the last call, oldest first.
  std::deque<std::unique_ptr<ServiceJob<R>>> take_finished() {
    std::deque<std::unique_ptr<ServiceJob<R>>> finished;
    std::lock_guard<std::mutex> lock(mutex_);
    finished.swap(done_);
    return finished;
  }

private:
  void work() {
    for (;;) {
      std::unique_ptr<ServiceJob<R>> job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return stopping_ || !todo_.empty(); });
        if (stopping_) return;  // jobs not started are dropped with the manager
        job = std::move(todo_.front());
        todo_.pop_front();
      }
      TaskContext<R> context{*model_, job->robot, job->world, job->time, job->step, job->granted, job->resolved};
      const auto began = std::chrono::steady_clock::now();
      job->result = contained("service", [&] { return job->run->service(context, job->outbox); });
      job->took = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
      std::lock_guard<std::mutex> lock(mutex_);
      done_.push_back(std::move(job));
    }
  }

  const RobotModel<R>* model_;
  std::mutex mutex_;
  std::condition_variable ready_;
  bool stopping_ = false;
  std::deque<std::unique_ptr<ServiceJob<R>>> todo_, done_;
  std::vector<std::thread> workers_;  // last: started once everything they use exists
};

}  // namespace taskmatrix::detail::manager
