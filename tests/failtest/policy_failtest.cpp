// "Must not compile" cases for the robot policies: each case leaves one member out of (or gets one
// type wrong in) a complete hand-written kinematics, collision or dynamics policy, and naming the
// checked policy (robot_kinematics<R>, robot_collision<R>, robot_dynamics<R>) must then fail with
// the one static_assert that names it. TASKMATRIX_FAILTEST=0 is the control: the complete
// policies, which must compile (a policy need not use Eigen's, FCL's or Simbody's code).
// Each case is a namespace of its own, so policy_failtests_all.cpp includes this file once per
// case and one compilation proves them all: one error per case, each identifier exactly once.
#include <taskmatrix/collision/policy.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/simbody/policy.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#ifndef TASKMATRIX_FAILTEST
#define TASKMATRIX_FAILTEST 0
#endif
#define CASE(n)                        (TASKMATRIX_FAILTEST == (n))
#define TASKMATRIX_FAILTEST_CAT2(a, b) a##b
#define TASKMATRIX_FAILTEST_CAT(a, b)  TASKMATRIX_FAILTEST_CAT2(a, b)

#define TASKMATRIX_FAILTEST_NAMESPACE TASKMATRIX_FAILTEST_CAT(policy_case_, TASKMATRIX_FAILTEST)
namespace TASKMATRIX_FAILTEST_NAMESPACE {
using namespace taskmatrix;

template <class R>
struct Kinematics {
  using Transform = Eigen::Transform<double, 3, Eigen::Isometry>;
  using Point = Eigen::Vector3d;
  struct Work {
#if CASE(102)
    Work() = default;  // not made from the model
#else
    explicit Work(const RobotModel<R>&) {}
#endif
    Transform pose = Transform::Identity();
  };
#if !CASE(101)
  using Data = Work;
#endif
#if !CASE(103)
  static void forward(const RobotModel<R>&, Work&, const JointVector<R>&, const BasePose&) {}
#endif
#if CASE(105)
  static Eigen::Matrix4d frame(const Work&, int) { return Eigen::Matrix4d::Identity(); }
#elif !CASE(104)
  static const Transform& frame(const Work& work, int) { return work.pose; }
#endif
#if CASE(107)
  static Eigen::Vector3d pose(const RobotModel<R>&, Work&, int, const JointVector<R>&, const BasePose&) { return {}; }
#elif !CASE(106)
  static Transform pose(const RobotModel<R>&, Work& work, int, const JointVector<R>&, const BasePose&) {
    return work.pose;
  }
#endif
#if !CASE(108)
  static void jacobian(const RobotModel<R>&, const Work&, int, const Point&, LinkJacobian<R>&) {}
#endif
#if CASE(110)
  static void pose_and_jacobian(const RobotModel<R>&, Work&, int, const Point&, const JointVector<R>&, const BasePose&,
                                LinkJacobian<R>&) {}
#elif !CASE(109)
  static Transform pose_and_jacobian(const RobotModel<R>&, Work& work, int, const Point&, const JointVector<R>&,
                                     const BasePose&, LinkJacobian<R>&) {
    return work.pose;
  }
#endif
};

template <class R>
struct Collision {
#if CASE(202)
  explicit Collision(const RobotModel<R>&) {}
#else
  Collision(const RobotModel<R>&, const collision::AllowedCollisions&) {}
#endif
#if !CASE(203)
  void update(const JointVector<R>&, const BasePose&) {}
#endif
#if !CASE(204)
  void update(const robot_kinematics_data<R>&) {}
#endif
#if !CASE(205)
  void set_world(const WorldState&) {}
#endif
#if !CASE(206)
  bool in_collision() const { return false; }
#endif
#if !CASE(207)
  std::string collisions() const { return {}; }
#endif
#if !CASE(208)
  bool self_collision(std::vector<std::pair<int, int>>*) const { return false; }
#endif
#if !CASE(209)
  bool world_collision(std::vector<collision::WorldContact>*) const { return false; }
#endif
#if !CASE(210)
  double distance(int, std::string_view) const { return 1; }
#endif
#if !CASE(211)
  std::vector<int> hand_links(ChainId) const { return {}; }
#endif
#if !CASE(212)
  std::string describe(const std::vector<std::pair<int, int>>&) const { return {}; }
  std::string describe(const std::vector<collision::WorldContact>&) const { return {}; }
#endif
};

template <class R>
struct Dynamics {
#if CASE(302)
  Dynamics() = default;
#else
  explicit Dynamics(const RobotModel<R>&) {}
#endif
#if !CASE(303)
  void set_state(const RobotState<R>&);
#endif
#if !CASE(304)
  void inverse_dynamics(const JointVector<R>&, const JointVector<R>&, const JointVector<R>&, JointVector<R>&);
#endif
#if !CASE(305)
  SimTK::MultibodySystem& system();
#endif
#if !CASE(306)
  SimTK::GeneralForceSubsystem& forces();
#endif
#if !CASE(307)
  SimTK::State& state();
#endif
#if !CASE(308)
  SimTK::State& realize_topology();
#endif
#if !CASE(309)
  const SimTK::MobilizedBody& joint_body(int) const;
#endif
#if !CASE(310)
  const SimTK::MobilizedBody& base_body() const;
#endif
};

struct Robot {
  using scalar = double;
  static constexpr int dof = 2;
  static constexpr std::string_view name = "two-joint";
  static constexpr std::array<std::string_view, 2> joint_names = {"shoulder", "elbow"};
  using kinematics_policy = Kinematics<Robot>;
#if CASE(201)
  using collision_policy = no_collision;
#else
  using collision_policy = Collision<Robot>;
#endif
#if CASE(301)
  using dynamics_policy = no_dynamics;
#else
  using dynamics_policy = Dynamics<Robot>;
#endif
};

// Naming each checked policy runs its check.
inline int check() {
  using K = robot_kinematics<Robot>;
  using C = robot_collision<Robot>;
  using D = robot_dynamics<Robot>;
  static_assert(std::is_same_v<K, Kinematics<Robot>> || TASKMATRIX_FAILTEST != 0, "the control's own policy");
  return (sizeof(K*) + sizeof(C*) + sizeof(D*)) > 0 ? 0 : 1;
}
}  // namespace TASKMATRIX_FAILTEST_NAMESPACE

#ifndef TASKMATRIX_POLICY_FAILTESTS_ALL
int main() { return TASKMATRIX_FAILTEST_NAMESPACE::check(); }
#endif
