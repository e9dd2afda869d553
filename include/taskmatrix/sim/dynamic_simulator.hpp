#pragma once
/// \file dynamic_simulator.hpp
/// A dynamic simulator: the robot's Simbody multibody system integrated by a Simbody integrator,
/// driven by a discrete computed-torque controller at the control period (torques saturated at
/// the effort limits). Same command interface as the kinematic simulator, so skills and tasks do
/// not know which one they drive. Needs TaskMatrix::simbody.

#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/simbody/dynamic_model.hpp>
#include <taskmatrix/simbody/policy.hpp>

#include <memory>

namespace taskmatrix {

/// Controller gains of the dynamic simulator (per joint, critically damped by default).
struct ComputedTorqueGains {
  double natural_frequency = 40.0;  ///< rad/s of the error dynamics
  double damping_ratio = 1.0;       ///< 1 = critically damped
};

namespace detail {
// Applies the controller's torques, held constant over a control period, as mobility forces.
template <class R>
class HeldTorques : public SimTK::Force::Custom::Implementation {
public:
  HeldTorques(const robot_dynamics<R>& plant, const JointVector<R>& torque) : plant_(&plant), torque_(&torque) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    for (int i = 0; i < torque_->size(); ++i)
      plant_->joint_body(i).applyOneMobilityForce(state, 0, static_cast<double>((*torque_)(i)), mobility_forces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
  const robot_dynamics<R>* plant_;
  const JointVector<R>* torque_;
};
}  // namespace detail

/// Simulates robot `R` dynamically. Joint limits are stiff stops. The planar base is not part of
/// the multibody system: it is locked there (the paper ignores balance as well: the legs do not
/// hold the robot up) and moves kinematically by its velocity commands, as a walking or wheeled
/// base controller would, with the same integration as the kinematic simulator. Its motion is
/// planar and turns only about the vertical, so gravity acts on the joints as it would; what is
/// neglected is the inertial push of base accelerations on the arms (at most 0.5 m/s and 1 rad/s
/// on the project's robots).
template <class R>
class DynamicSimulator {
public:
  /// A simulator of `model` with control period `step`, starting at `initial` (at rest).
  DynamicSimulator(const RobotModel<R>& model, double step, const RobotState<R>& initial,
                   ComputedTorqueGains gains = {})
      : model_(&model),
        step_(step),
        state_(initial),
        gains_(gains),
        plant_(std::make_unique<robot_dynamics<R>>(model)),
        controller_(std::make_unique<robot_dynamics<R>>(model)),
        torque_(model.constant(0)),
        reference_(model.constant(0)) {
    if (!(step > 0)) throw ModelError("dynamic simulator: the step must be positive");
    SimTK::Force::Custom(plant_->forces(), new detail::HeldTorques<R>(*plant_, torque_));
    // Joint limits are hard stops on the real robot: stiff springs with dissipation here.
    for (int i = 0; i < model.dof(); ++i)
      if (std::isfinite(static_cast<double>(model.lower(i))) && std::isfinite(static_cast<double>(model.upper(i))))
        SimTK::Force::MobilityLinearStop(plant_->forces(), plant_->joint_body(i), SimTK::MobilizerQIndex(0), 1e4, 1.0,
                                         static_cast<double>(model.lower(i)), static_cast<double>(model.upper(i)));
    plant_->realize_topology();
    model.follow_mimics(state_.position);  // a mimic joint starts where its linkage (constraint) holds it
    for (const auto& mimic : model.mimics)
      state_.velocity(mimic.follower) = static_cast<robot_scalar<R>>(mimic.multiplier) * state_.velocity(mimic.leader);
    plant_->set_state(state_);
    plant_->base_body().lock(plant_->state(), SimTK::Motion::Position);
    integrator_ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(plant_->system());
    integrator_->setAccuracy(1e-6);
    integrator_->setAllowInterpolation(false);  // steps end exactly at control instants
    integrator_->initialize(plant_->state());
    controller_->set_state(state_);
  }

  DynamicSimulator(const DynamicSimulator&) = delete;  // Simbody's force refers to this object's torques
  DynamicSimulator& operator=(const DynamicSimulator&) = delete;

  /// A command that holds the current position (and the base still).
  RobotCommand<R> hold() const { return {state_.position, model_->constant(0), model_->constant(0), {}}; }

  /// Computes the torques for `command` from the measured state, holds them for one control period
  /// and integrates the multibody system over it.
  void step(const RobotCommand<R>& command) {
    const auto& m = *model_;
    if (command.position.size() != m.dof())
      throw ModelError("dynamic simulator: the command has " + std::to_string(command.position.size()) +
                       " set-points for " + std::to_string(m.dof()) + " joints; start from hold()");
    const bool velocity_given = command.velocity.size() == m.dof();
    const bool acceleration_given = command.acceleration.size() == m.dof();
    const double kp = gains_.natural_frequency * gains_.natural_frequency;
    const double kd = 2 * gains_.damping_ratio * gains_.natural_frequency;
    for (int i = 0; i < m.dof(); ++i) {
      const double target = std::clamp(static_cast<double>(command.position(i)), static_cast<double>(m.lower(i)),
                                       static_cast<double>(m.upper(i)));
      const double velocity = velocity_given ? static_cast<double>(command.velocity(i)) : 0.0;
      const double acceleration = acceleration_given ? static_cast<double>(command.acceleration(i)) : 0.0;
      reference_(i) = static_cast<robot_scalar<R>>(acceleration + kp * (target - state_.position(i)) +
                                                   kd * (velocity - state_.velocity(i)));
    }
    controller_->inverse_dynamics(state_.position, state_.velocity, reference_, torque_);
    torque_ = torque_.cwiseMax(-m.max_effort).cwiseMin(m.max_effort);
    // The torques live outside the State: tell Simbody its cached forces are stale.
    integrator_->updAdvancedState().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    time_ += step_;
    integrator_->stepTo(time_);
    integrate_base(m.base, command.base_velocity, step_, state_.base, state_.base_velocity);
    const SimTK::State& s = integrator_->getState();
    plant_->system().realize(s, SimTK::Stage::Acceleration);
    for (int i = 0; i < m.dof(); ++i) {
      const auto& body = plant_->joint_body(i);
      state_.position(i) = static_cast<robot_scalar<R>>(body.getOneQ(s, 0));
      state_.velocity(i) = static_cast<robot_scalar<R>>(body.getOneU(s, 0));
      state_.acceleration(i) = static_cast<robot_scalar<R>>(body.getOneUDot(s, 0));
    }
  }

  /// The measured state.
  const RobotState<R>& state() const noexcept { return state_; }
  /// The torques applied over the last control period.
  const JointVector<R>& torque() const noexcept { return torque_; }
  /// Simulated time, s.
  double time() const noexcept { return time_; }
  /// The control period, s.
  double step_size() const noexcept { return step_; }
  /// The robot.
  const RobotModel<R>& model() const noexcept { return *model_; }

private:
  const RobotModel<R>* model_;
  double step_;
  RobotState<R> state_;
  ComputedTorqueGains gains_;
  std::unique_ptr<robot_dynamics<R>> plant_;       // the simulated robot
  std::unique_ptr<robot_dynamics<R>> controller_;  // the controller's model of it
  JointVector<R> torque_;
  JointVector<R> reference_;
  std::unique_ptr<SimTK::RungeKuttaMersonIntegrator> integrator_;
  double time_ = 0;
};

}  // namespace taskmatrix
