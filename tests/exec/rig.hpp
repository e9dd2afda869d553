#pragma once
// A simulator, a world and an execution manager, stepped together: service, tick, simulate.

#include "../test_robots.hpp"

#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>

#include <string>
#include <vector>

namespace taskmatrix::test {

template <class R>
struct Rig {
  explicit Rig(double step = 0.002, ManagerOptions options = {})
      : sim(model<R>(), step, rest_state()),
        manager(model<R>(), sim.state(), world, with_period(options, step)),
        command(sim.hold()) {}

  static RobotState<R> rest_state() {
    RobotState<R> state(model<R>());
    state.position = posture_vector<R>("rest.xml");
    return state;
  }
  static ManagerOptions with_period(ManagerOptions options, double step) {
    options.period = step;
    return options;
  }
  // One control period.
  void cycle() {
    manager.service();
    manager.tick(sim.time(), command);
    sim.step(command);
  }
  void run(int periods) {
    for (int i = 0; i < periods; ++i) cycle();
  }
  // Cycles until `done()` or `limit` periods; true when done.
  template <class F>
  bool run_until(F&& done, int limit = 100000) {
    for (int i = 0; i < limit; ++i) {
      if (done()) return true;
      cycle();
    }
    return done();
  }
  ChainId chain(const char* name) const { return model<R>().chains.at(name); }

  WorldState world;
  KinematicSimulator<R> sim;
  ExecutionManager<R> manager;
  RobotCommand<R> command;
};

// One running run, as ExecutionManager::for_each_running tells it.
struct Running {
  TaskId id;
  ChainSet granted;
  TaskId parent;
};

// Every running run of `manager` (the stress tests check them after each tick).
template <class R>
std::vector<Running> running_runs(const ExecutionManager<R>& manager) {
  std::vector<Running> running;
  manager.for_each_running([&](TaskId id, const std::string&, ChainSet granted, TaskId parent) {
    running.push_back({id, granted, parent});
  });
  return running;
}

}  // namespace taskmatrix::test
