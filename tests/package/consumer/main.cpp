// Loads the project's humanoid from the installed (or source) robots folder and checks its
// forward kinematics against its Simbody model.
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/simbody/dynamic_model.hpp>

#include <humanoid26/humanoid26.hpp>

#include <cstdio>

int main() {
  using taskmatrix::robots::Humanoid26;
  const auto model = taskmatrix::io::load_robot_model<Humanoid26>();
  taskmatrix::KinematicsData<Humanoid26> data(model);
  taskmatrix::simbody::DynamicModel<Humanoid26> dynamics(model);
  auto q = model.constant(0.1).cwiseMax(model.lower).cwiseMin(model.upper);
  taskmatrix::forward_kinematics(model, data, q, {});
  dynamics.set_positions(q, {});
  const int hand = *model.description.find_link("r_hand");
  const double error =
      (dynamics.link_pose(hand).translation() - data.link_pose[static_cast<std::size_t>(hand)].translation()).norm();
  std::printf("consumer: %s has %d joints, %.1f kg; right hand FK vs Simbody differ by %.2e m\n", model.name.c_str(),
              model.dof(), dynamics.total_mass(), error);
  return model.dof() == 26 && error < 1e-9 ? 0 : 1;
}
