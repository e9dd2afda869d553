#pragma once
// The look-at task of the examples (docs/writing-a-task.md): turn the head's pan joint towards a
// person for `duration` seconds, sending goal-achieved when on target. Written once over any
// robot `R`: compiled into look_at_task for the project's robots, and into look_at_plugin for the
// run-time robot view, where one binary serves them all.
#include <taskmatrix/task/task.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace taskmatrix::examples {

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
    Run(const RobotModel<R>& m, double duration, std::string who)
        : model(&m), duration(duration), who(std::move(who)) {}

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
      const double target =
          std::clamp(bearing, static_cast<double>(model->lower(pan)), static_cast<double>(model->upper(pan)));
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

}  // namespace taskmatrix::examples
