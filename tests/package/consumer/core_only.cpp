// Uses only TaskMatrix::taskmatrix: a robot described in C++, a condition, the simulator.
#include <taskmatrix/taskmatrix.hpp>

#include <cstdio>

namespace {
struct Kinematics {};
struct Collision {};
struct Dynamics {};
struct Pendulum {
  using scalar = double;
  static constexpr int dof = 1;
  static constexpr std::string_view name = "pendulum";
  static constexpr std::array<std::string_view, 1> joint_names = {"hinge"};
  using kinematics_policy = Kinematics;
  using collision_policy = Collision;
  using dynamics_policy = Dynamics;
};
}  // namespace

int main() {
  taskmatrix::RobotModel<Pendulum> model;
  model.name = "pendulum";
  model.joint_names = {"hinge"};
  model.joint_of_index = {0};
  model.lower << -1;
  model.upper << 1;
  model.max_velocity << 2;
  model.max_acceleration << 10;
  model.max_effort << 5;
  model.mirror = taskmatrix::MirrorMap(1);
  model.chains.add({"arm", "rightarm", taskmatrix::Side::right, {0}, false, "", {}});
  model.validate();
  const auto up = taskmatrix::make_posture(model, "up", model.chains.set_of("arm"), {{"hinge", 0.5}});
  const auto at_up = taskmatrix::postural_condition<Pendulum>("at-up", up);
  taskmatrix::KinematicSimulator<Pendulum> sim(model, 0.01);
  auto command = sim.hold();
  command.position(0) = 0.5;
  const taskmatrix::WorldState world;
  for (int i = 0; i < 200; ++i) sim.step(command);
  const bool ok = at_up.holds({model, sim.state(), world});
  std::printf("core-only consumer: pendulum at 'up': %s\n", ok ? "yes" : "no");
  return ok ? 0 : 1;
}
