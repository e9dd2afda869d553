// A task written in C++ (see docs/writing-a-task.md): turn the head to look at a person, on any
// robot that has a head chain. It runs on both project robots through run_task.
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/skill/kinematics.hpp>
#include <taskmatrix/task/run_task.hpp>

#include "look_at.hpp"

#include <dualarm/dualarm.hpp>
#include <humanoid26/humanoid26.hpp>

#include <cmath>
#include <cstdio>

using namespace taskmatrix;

template <class R>
int run() {
  const auto model = io::load_robot_model<R>();
  KinematicSimulator<R> sim(model, 0.01);
  WorldState world;
  world.people.push_back({"alice", Eigen::Vector3d(1.0, 1.0, 1.7)});
  Parameters parameters;
  parameters.set("duration", 2.0);
  parameters.set("who", std::string("alice"));
  const auto report = run_task(examples::LookAt<R>(), sim, world, parameters, 5.0);
  std::printf("%s: look-at %s after %.2f s (%s); head pan at %.3f rad; messages:", model.name.c_str(),
              report.completed() ? "completed" : "failed", report.ended - report.started, report.reason.c_str(),
              sim.state().position(model.chains[model.chains.at("head")].joints.front()));
  for (const auto& message : report.messages) std::printf(" %s@%.2f", message_name(message.kind), message.time);
  std::printf("\n");
  return report.completed() ? 0 : 1;
}

int main() {
  try {
    return run<robots::Humanoid26>() | run<robots::DualArm>();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 1;
  }
}
