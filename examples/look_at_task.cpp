// A task written in C++ (see docs/writing-a-task.md): turn the head to look at a person, on any
// robot that has a head chain. It runs on both project robots through run_task.
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/skill/kinematics.hpp>
#include <taskmatrix/task/run_task.hpp>

#include <dualarm/dualarm.hpp>
#include <humanoid26/humanoid26.hpp>

#include <cmath>
#include <cstdio>

using namespace taskmatrix;

/// Points the head's first (pan) joint at a person for `duration` seconds; goal-achieved when on target.
template <class R>
class LookAt : public Task<R> {
public:
  LookAt() : Task<R>("look-at", TaskClass::procedural, "head", ParameterSchema::parse("duration=float who=person")) {}

  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& p) const override {
    return std::make_unique<Run>(model, p.number("duration"), p.get<std::string>("who"));
  }

private:
  struct Run final : TaskRun<R> {
    Run(const RobotModel<R>& m, double duration, std::string who) : model(&m), duration(duration), who(std::move(who)) {}

    StepResult start(TaskContext<R>& context, Outbox&) override {
      if (!context.world.find_person(who)) return StepResult::failed("nobody called '" + who + "' is here");
      pan = model->chains[context.resolved[0]].joints.front();
      started = context.time;
      return StepResult::running();
    }

    StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox& outbox) override {
      const Eigen::Vector3d person = context.world.find_person(who)->position;
      const auto& base = context.robot.base;
      const double bearing = std::remainder(std::atan2(person.y() - base.y, person.x() - base.x) - base.yaw, 2 * M_PI);
      const double target = std::clamp(bearing, static_cast<double>(model->lower(pan)), static_cast<double>(model->upper(pan)));
      command.set(pan, target);
      const bool on_target = std::abs(static_cast<double>(context.robot.position(pan)) - target) < 0.02;
      if (on_target && !announced) outbox.post(MessageKind::goal_achieved, context.time);
      announced = announced || on_target;
      return context.time - started >= duration ? StepResult::completed() : StepResult::running();
    }

    const RobotModel<R>* model;
    double duration;
    std::string who;
    int pan = -1;
    double started = 0;
    bool announced = false;
  };
};

template <class R>
int run() {
  const auto model = io::load_robot_model<R>();
  KinematicSimulator<R> sim(model, 0.01);
  WorldState world;
  world.people.push_back({"alice", Eigen::Vector3d(1.0, 1.0, 1.7)});
  Parameters parameters;
  parameters.set("duration", 2.0);
  parameters.set("who", std::string("alice"));
  const auto report = run_task(LookAt<R>(), sim, world, parameters, 5.0);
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
