// "Must not compile" cases for the robot traits front door. Built once per TASKMATRIX_FAILTEST
// value by tests/failtest/CMakeLists.txt; each build must fail with the named static_assert.
// TASKMATRIX_FAILTEST=0 is the control: the complete traits type, which must compile.
#include <taskmatrix/condition/condition.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/robot_traits.hpp>
#include <taskmatrix/io/robot_loader.hpp>

#include <array>
#include <string_view>

#ifndef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 0
#endif
#define CASE(n) (TASKMATRIX_FAILTEST == (n))

struct Kinematics {};
struct Collision {};
struct Dynamics {};

struct Robot {
#if !CASE(1)
#if CASE(2)
  using scalar = int;
#else
  using scalar = double;
#endif
#endif
#if !CASE(3)
#if CASE(4)
  static constexpr int dof = -3;
#else
  static constexpr int dof = 2;
#endif
#endif
#if !CASE(5)
  static constexpr std::string_view name = "two-joint";
#endif
#if !CASE(6)
#if CASE(7)
  static constexpr std::array<std::string_view, 3> joint_names = {"a", "b", "c"};
#else
  static constexpr std::array<std::string_view, 2> joint_names = {"shoulder", "elbow"};
#endif
#endif
#if !CASE(8)
  using kinematics_policy = Kinematics;
#endif
#if !CASE(9)
  using collision_policy = Collision;
#endif
#if !CASE(10)
  using dynamics_policy = Dynamics;
#endif
};

int main() {
  // Instantiating a library template with the robot runs the front-door check.
  taskmatrix::RobotModel<Robot> model;
#if CASE(11)
  auto bad = taskmatrix::make_condition<Robot>("bad", [](int) { return true; });
  (void)bad;
#endif
#if CASE(12)
  auto loaded = taskmatrix::io::load_robot_model<Robot>();  // its traits name no chain map file
  (void)loaded;
#endif
  return model.dof();
}
