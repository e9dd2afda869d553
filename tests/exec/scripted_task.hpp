#pragma once
// A task whose behaviour is set by its parameters, for testing the execution manager and macro
// tasks without planning: it runs `ticks` control periods (0: until stopped) writing its joints,
// sends goal-achieved and a user message when told, then completes or fails. Its output `value`
// is its parameter `value` + 1, and `object` is passed through.

#include <taskmatrix/task/task.hpp>

#include <algorithm>
#include <string>

namespace taskmatrix::test {

template <class R>
class ScriptedTask : public Task<R> {
public:
  ScriptedTask(std::string name, std::string chains)
      : Task<R>(std::move(name), TaskClass::procedural, std::move(chains), schema()) {}

  static ParameterSchema schema() {
    ParameterSchema s;
    s.add({"ticks", ParameterType::integer, ParameterValue(5L)});
    s.add({"fail", ParameterType::boolean, ParameterValue(false)});
    s.add({"goal-at", ParameterType::integer, ParameterValue(-1L)});
    s.add({"say", ParameterType::text, ParameterValue(std::string())});
    s.add({"say-at", ParameterType::integer, ParameterValue(-1L)});
    s.add({"value", ParameterType::floating, ParameterValue(0.0)});
    s.add({"object", ParameterType::text, ParameterValue(std::string())});
    s.add({"stray", ParameterType::integer, ParameterValue(-1L)});  // a joint it writes without holding it
    return s;
  }

  class Run final : public TaskRun<R> {
  public:
    explicit Run(const Parameters& p)
        : ticks_(p.get<long>("ticks")),
          fail_(p.get<bool>("fail")),
          goal_at_(p.get<long>("goal-at")),
          say_(p.get<std::string>("say")),
          say_at_(p.get<long>("say-at")),
          value_(p.number("value")),
          object_(p.get<std::string>("object")),
          stray_(p.get<long>("stray")) {
      // Outputs are declared here, off the tick: setting them again in step() does not allocate.
      this->outputs_.set("value", ParameterValue(0.0));
      if (!object_.empty()) this->outputs_.set("object", ParameterValue(object_));
    }
    StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox& outbox) override {
      ++count_;
      context.granted.for_each([&](ChainId id) {
        for (int joint : context.model.chains[id].joints)  // a small wiggle inside the joint's limits
          command.set(joint, std::clamp(0.01 * static_cast<double>(count_ % 10),
                                        static_cast<double>(context.model.lower(joint)),
                                        static_cast<double>(context.model.upper(joint))));
      });
      if (stray_ >= 0) command.set(static_cast<int>(stray_), 0.1);
      if (count_ == goal_at_) outbox.post(MessageKind::goal_achieved, context.time);
      if (count_ == say_at_) {
        Message m;
        m.kind = MessageKind::user;
        m.name.assign(say_);
        m.time = context.time;
        outbox.post(m);
      }
      if (ticks_ > 0 && count_ >= ticks_) {
        if (fail_) return StepResult::failed("scripted failure");
        this->outputs_.set("value", ParameterValue(value_ + 1));
        return StepResult::completed();
      }
      return StepResult::running();
    }
    void stop() override { stopped_ = true; }
    long count_ = 0;
    bool stopped_ = false;

  private:
    long ticks_;
    bool fail_;
    long goal_at_;
    std::string say_;
    long say_at_;
    double value_;
    std::string object_;
    long stray_;
  };

  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>&, const Parameters& parameters) const override {
    return std::make_unique<Run>(parameters);
  }
};

template <class R>
std::shared_ptr<ScriptedTask<R>> scripted(std::string name, std::string chains) {
  return std::make_shared<ScriptedTask<R>>(std::move(name), std::move(chains));
}

// Parameters from name=value pairs.
inline Parameters params(std::initializer_list<std::pair<const char*, ParameterValue>> values) {
  Parameters p;
  for (const auto& [name, value] : values) p.set(name, value);
  return p;
}

}  // namespace taskmatrix::test
