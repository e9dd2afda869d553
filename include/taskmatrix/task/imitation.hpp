#pragma once
/// \file imitation.hpp
/// The imitative mode (paper VII, "an imitative mode"): a task whose run follows a live stream of
/// joint positions (a capture feed, a BVH clip played at its frame rate: motion/bvh_player.hpp)
/// on its granted chains, in the control tick. Each step reads the newest frame (wait-free) and
/// moves each joint toward it no faster than its velocity limit and with no more than its
/// acceleration limit, braking so as never to pass the target or a position limit: what the run
/// commands always passes the manager's safety checks. When the stream ends the run comes to rest
/// and completes; when it stalls (no frame for `stall` seconds) the run comes to rest and fails,
/// saying so. step() allocates nothing, takes no lock and does no I/O.

#include <taskmatrix/motion/joint_stream.hpp>
#include <taskmatrix/task/task.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace taskmatrix {

/// A task that imitates a JointStream on the joints it names.
template <class R>
class ImitationTask : public Task<R> {
public:
  /// A task `name` driving `joints` (joint-vector indices, in the order of the stream's values)
  /// of `model` from `stream`; it declares the chains those joints are in. Parameters: `stall`
  /// (s, default 0.25): the longest gap between frames before the run stops; `wait` (s, default
  /// 2): how long the run waits for the first frame. Throws ModelError when a joint is not the
  /// robot's or the stream's frames are not one value per joint.
  ImitationTask(std::string name, const RobotModel<R>& model, std::shared_ptr<JointStream> stream,
                std::vector<int> joints)
      : Task<R>(std::move(name), TaskClass::procedural, chains_of(model, joints), make_schema()),
        stream_(std::move(stream)),
        joints_(std::move(joints)) {
    if (!stream_) throw ModelError("imitation task '" + this->name() + "' needs a stream");
    if (stream_->size() != joints_.size())
      throw ModelError("imitation task '" + this->name() + "': the stream's frames have " +
                       std::to_string(stream_->size()) + " values for " + std::to_string(joints_.size()) + " joints");
  }

  /// The joints it drives, in the stream's order.
  const std::vector<int>& joints() const noexcept { return joints_; }
  /// The stream it follows.
  const std::shared_ptr<JointStream>& stream() const noexcept { return stream_; }

  std::unique_ptr<TaskRun<R>> instantiate(const RobotModel<R>& model, const Parameters& parameters) const override;

private:
  static std::string chains_of(const RobotModel<R>& model, const std::vector<int>& joints) {
    ChainSet chains;
    for (int joint : joints) {
      if (joint < 0 || joint >= model.dof()) throw ModelError("imitation: joint index " + std::to_string(joint));
      chains |= model.chains.chains_of_joint(joint);
    }
    if (chains.size() == 0) throw ModelError("imitation: the joints are in no chain");
    return model.chains.names(chains);
  }
  static ParameterSchema make_schema() {
    ParameterSchema s;
    s.add({"stall", ParameterType::floating, 0.25, 1e-3, 60.0});
    s.add({"wait", ParameterType::floating, 2.0, 1e-3, 3600.0});
    return s;
  }

  std::shared_ptr<JointStream> stream_;
  std::vector<int> joints_;
};

namespace detail {

/// One step of a joint following `target` from (`q`, `v`) at period `dt`: the velocity that
/// brakes to the target in time (sqrt(2 a e)), within `max_velocity`, reached with at most
/// `max_acceleration`. Returns the acceleration used. Allocation-free.
inline double follow_limited(double target, double& q, double& v, double dt, double max_velocity,
                             double max_acceleration) noexcept {
  const double error = target - q;
  const double reachable = std::sqrt(2 * max_acceleration * std::abs(error));
  const double wanted = std::copysign(std::min({max_velocity, reachable, std::abs(error) / dt}), error);
  const double a = std::clamp((wanted - v) / dt, -max_acceleration, max_acceleration);
  v += a * dt;
  q += v * dt;
  return a;
}

template <class R>
class ImitationRun final : public TaskRun<R> {
public:
  ImitationRun(const RobotModel<R>& model, std::shared_ptr<JointStream> stream, const std::vector<int>& joints,
               double stall, double wait)
      : stream_(std::move(stream)),
        joints_(joints),
        stall_(stall),
        wait_(wait),
        target_(joints.size(), 0.0),
        q_(joints.size(), 0.0),
        v_(joints.size(), 0.0),
        lower_(joints.size()),
        upper_(joints.size()),
        max_velocity_(joints.size()),
        max_acceleration_(joints.size()) {
    // 2% inside the limits the manager checks (1% over is refused): the braking law's last step
    // rounds, this does not.
    for (std::size_t j = 0; j < joints.size(); ++j) {
      lower_[j] = static_cast<double>(model.lower(joints[j]));
      upper_[j] = static_cast<double>(model.upper(joints[j]));
      max_velocity_[j] = 0.98 * static_cast<double>(model.max_velocity(joints[j]));
      max_acceleration_[j] = 0.98 * static_cast<double>(model.max_acceleration(joints[j]));
    }
  }
  ~ImitationRun() override { stream_->release(); }

  StepResult start(TaskContext<R>& context, Outbox&) override {
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      q_[j] = target_[j] = std::clamp(static_cast<double>(context.robot.position(joints_[j])), lower_[j], upper_[j]);
      v_[j] = 0;
    }
    last_frame_ = context.time;
    return StepResult::running();
  }

  StepResult step(TaskContext<R>& context, GuardedCommand<R>& command, Outbox&) override {
    if (ending_ == Ending::none) {
      JointStream::Frame frame;
      bool fresh = stream_->latest(frame);
      const bool finished = stream_->finished();
      if (finished && !fresh) fresh = stream_->latest(frame);  // the last frame, published just before
      if (fresh) {
        for (std::size_t j = 0; j < joints_.size(); ++j)
          target_[j] = std::isfinite(frame.values[j]) ? std::clamp(frame.values[j], lower_[j], upper_[j]) : target_[j];
        last_frame_ = context.time;
        frames_ = frame.sequence;
      }
      const double silent = context.time - last_frame_;
      if (finished)
        ending_ = Ending::finished;
      else if (silent > (frames_ == 0 ? wait_ : stall_))
        ending_ = Ending::silent;
      stalled_for_ = silent;
    }
    bool still = true;
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      double a = 0;
      if (ending_ != Ending::none) {  // come to rest where the joint is, as fast as its limit allows
        a = std::clamp(-v_[j] / context.step, -max_acceleration_[j], max_acceleration_[j]);
        v_[j] += a * context.step;
        q_[j] += v_[j] * context.step;
      } else {
        a = follow_limited(target_[j], q_[j], v_[j], context.step, max_velocity_[j], max_acceleration_[j]);
      }
      if (q_[j] < lower_[j] || q_[j] > upper_[j]) {  // never past a limit (the braking law keeps it off)
        q_[j] = std::clamp(q_[j], lower_[j], upper_[j]);
        v_[j] = 0;
      }
      still = still && v_[j] == 0.0;
      command.set(joints_[j], q_[j], v_[j], a);
    }
    if (ending_ == Ending::none || !still) return StepResult::running();
    if (ending_ == Ending::finished) return StepResult::completed();
    StepResult failed = StepResult::failed("");
    failed.reason.format("%s: no frame for %.3f s after %llu frames (the limit is %.3f s); the joints came to rest",
                         frames_ ? "the capture stream stalled" : "the capture stream sent no frame", stalled_for_,
                         static_cast<unsigned long long>(frames_), frames_ ? stall_ : wait_);
    return failed;
  }

private:
  std::shared_ptr<JointStream> stream_;
  std::vector<int> joints_;
  double stall_, wait_;
  std::vector<double> target_, q_, v_, lower_, upper_, max_velocity_, max_acceleration_;
  double last_frame_ = 0, stalled_for_ = 0;
  std::uint64_t frames_ = 0;
  // Following; the stream finished (come to rest, complete); or it went silent (come to rest, fail).
  enum class Ending { none, finished, silent };
  Ending ending_ = Ending::none;
};

}  // namespace detail

template <class R>
std::unique_ptr<TaskRun<R>> ImitationTask<R>::instantiate(const RobotModel<R>& model,
                                                          const Parameters& parameters) const {
  if (!stream_->claim())
    throw ModelError("imitation task '" + this->name() +
                     "': its stream already drives a run (one run per stream: end that run first)");
  try {
    return std::make_unique<detail::ImitationRun<R>>(model, stream_, joints_, parameters.number("stall"),
                                                     parameters.number("wait"));
  } catch (...) {
    stream_->release();
    throw;
  }
}

}  // namespace taskmatrix
