// "Must not compile" cases for the robot traits front door. Every TASKMATRIX_FAILTEST value from 1
// is compiled once, all in one compilation (robot_traits_failtests_all.cpp, tests/failtest/CMakeLists.txt),
// which must fail with each case's static_assert exactly once. TASKMATRIX_FAILTEST=0 is the control:
// the complete traits type, which must compile.
#include <taskmatrix/condition/condition.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/robot_traits.hpp>
#include <taskmatrix/io/robot_loader.hpp>

#include <array>
#include <string_view>

#ifndef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 0
#endif
#define CASE(n)                        (TASKMATRIX_FAILTEST == (n))
#define TASKMATRIX_FAILTEST_CAT2(a, b) a##b
#define TASKMATRIX_FAILTEST_CAT(a, b)  TASKMATRIX_FAILTEST_CAT2(a, b)

// Each case in a namespace of its own, so that all of them fit in one translation unit.
#define TASKMATRIX_TRAITS_FAILTEST_NAMESPACE TASKMATRIX_FAILTEST_CAT(traits_case_, TASKMATRIX_FAILTEST)
namespace TASKMATRIX_TRAITS_FAILTEST_NAMESPACE {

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

int check() {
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
}  // namespace TASKMATRIX_TRAITS_FAILTEST_NAMESPACE

#ifndef TASKMATRIX_TRAITS_FAILTESTS_ALL
int main() { return TASKMATRIX_TRAITS_FAILTEST_NAMESPACE::check(); }
#endif
