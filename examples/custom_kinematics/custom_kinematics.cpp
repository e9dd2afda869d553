// A user's own robot with a kinematics policy of its own (docs/adding-a-robot.md, "Policies"):
// a planar three-link arm whose forward kinematics and Jacobians are written here in closed form
// (angles add up; each link origin is the last one plus a rotated offset), its collision model
// FCL's, and no dynamic model. The execution manager runs a postural task (planned by OMPL,
// checked by FCL, both placing the arm through this policy) and then a canned sweep; the program
// counts the policy's calls and checks both tasks complete and the arm ends where it was sent.
#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/motion/path_timing.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/skill/kinematics.hpp>
#include <taskmatrix/task/canned.hpp>
#include <taskmatrix/task/postural.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

using namespace taskmatrix;

/// Calls of the policy, for the report at the end.
struct PolicyCalls {
  long forward = 0, pose = 0, jacobian = 0;
};
inline PolicyCalls policy_calls;

/// Closed-form kinematics of a planar arm: every joint revolute about the vertical (or fixed),
/// every joint origin a pure translation. Data checks that once, from the model.
template <class R>
struct PlanarKinematics {
  using Transform = Eigen::Transform<double, 3, Eigen::Isometry>;
  using Point = Eigen::Vector3d;
  struct Data {
    explicit Data(const RobotModel<R>& model) : link_pose(model.description.links.size(), Transform::Identity()) {
      for (const auto& joint : model.description.joints) {
        const bool about_z =
            joint.axis.template head<2>().norm() < 1e-12 && std::abs(std::abs(joint.axis.z()) - 1) < 1e-12;
        if (!joint.origin.linear().isIdentity(1e-12) ||
            !(joint.type == JointType::fixed || (joint.type == JointType::revolute && about_z)))
          throw ModelError("planar kinematics: joint '" + joint.name +
                           "' is not a revolute joint about z (or a fixed joint) with an unrotated origin");
      }
    }
    std::vector<Transform> link_pose;  ///< world pose of every link at the last forward()
  };

  static void forward(const RobotModel<R>& model, Data& data, const JointVector<R>& q, const BasePose& base) {
    ++policy_calls.forward;
    const auto& links = model.description.links;
    const auto& joints = model.description.joints;
    data.link_pose[0] = base.transform(model.base.height);
    for (std::size_t l = 1; l < links.size(); ++l) {
      const auto& joint = joints[static_cast<std::size_t>(links[l].parent_joint)];
      const Transform& parent = data.link_pose[static_cast<std::size_t>(joint.parent_link)];
      // The heading: the parent's plus this joint's angle; the origin: the parent's plus its offset turned.
      const double angle = joint.type == JointType::revolute ? joint.axis.z() * q(joint.index) : 0.0;
      Transform& pose = data.link_pose[l];
      pose.linear() = parent.linear() * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      pose.translation() = parent.translation() + parent.linear() * joint.origin.translation();
    }
  }
  static const Transform& frame(const Data& data, int link) { return data.link_pose[static_cast<std::size_t>(link)]; }
  static Transform pose(const RobotModel<R>& model, Data& data, int link, const JointVector<R>& q,
                        const BasePose& base) {
    ++policy_calls.pose;
    forward(model, data, q, base);  // four links: the whole pass is the cheapest
    return frame(data, link);
  }
  static void jacobian(const RobotModel<R>& model, const Data& data, int link, const Point& point,
                       LinkJacobian<R>& out) {
    ++policy_calls.jacobian;
    out.setZero();
    const Eigen::Vector3d p = frame(data, link) * point;
    const auto& links = model.description.links;
    for (int l = link; l > 0;) {
      const auto& joint =
          model.description.joints[static_cast<std::size_t>(links[static_cast<std::size_t>(l)].parent_joint)];
      if (joint.type == JointType::revolute) {
        // z x (p - o), with the joint's sign: the point turns about the vertical through the joint.
        const Eigen::Vector3d r = p - frame(data, joint.child_link).translation();
        const double s = joint.axis.z();
        out.col(joint.index) << -s * r.y(), s * r.x(), 0, 0, 0, s;
      }
      l = joint.parent_link;
    }
  }
  static Transform pose_and_jacobian(const RobotModel<R>& model, Data& data, int link, const Point& point,
                                     const JointVector<R>& q, const BasePose& base, LinkJacobian<R>& out) {
    forward(model, data, q, base);
    jacobian(model, data, link, point, out);
    return frame(data, link);
  }
};

/// The arm's traits: its own kinematics, FCL collision, no dynamic model.
struct Planar3 {
  using scalar = double;
  static constexpr int dof = 3;
  static constexpr std::string_view name = "planar3";
  static constexpr std::array<std::string_view, dof> joint_names = {"joint1", "joint2", "joint3"};
  using kinematics_policy = PlanarKinematics<Planar3>;
  using collision_policy = collision::CollisionModel<Planar3>;
  using dynamics_policy = no_dynamics;
};

namespace {
// Runs `task` through the manager until it ends; returns its final status.
TaskStatus run(ExecutionManager<Planar3>& manager, KinematicSimulator<Planar3>& sim,
               std::shared_ptr<const Task<Planar3>> task, const Parameters& parameters) {
  const std::string name = task->name();
  const Admission admission = manager.request(std::move(task), parameters);
  if (!admission) {
    std::printf("refused: %s\n", admission.reason.c_str());
    return TaskStatus::failed;
  }
  auto command = sim.hold();
  const double start = sim.time();
  while (sim.time() - start < 20 && !ended(manager.status(admission.id))) {
    manager.service();
    manager.tick(sim.time(), command);
    sim.step(command);
  }
  manager.service();
  std::printf("  %s: %s after %.2f s%s%s\n", name.c_str(), status_name(manager.status(admission.id)),
              sim.time() - start, manager.reason(admission.id).empty() ? "" : ": ",
              manager.reason(admission.id).c_str());
  return manager.status(admission.id);
}
}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string folder = argc > 1 ? argv[1] : TASKMATRIX_CUSTOM_KINEMATICS_DIR;
    static_assert(std::is_same_v<robot_kinematics<Planar3>, PlanarKinematics<Planar3>>);
    const auto model = io::load_robot_model<Planar3>(folder + "/planar3.chains.xml");
    const ChainId arm = model.chains.at("arm");
    KinematicSimulator<Planar3> sim(model, 0.005);
    WorldState world;
    ExecutionManager<Planar3> manager(model, sim, world, ManagerOptions{16, 1024});

    // A postural task: the arm folded to a ready posture, planned around its own links.
    auto planner =
        std::make_shared<planning::PlanningSkill<Planar3>>(model, collision::adjacent_link_pairs(model.description));
    Posture<Planar3> ready{"ready", ChainSet::of(arm), {0, 1, 2}, JointVector<Planar3>(0.6, -1.2, 0.9)};
    auto postural = std::make_shared<PosturalTask<Planar3>>("to-ready", "singlearm", ready, planner);
    std::printf("planar3 with its own kinematics policy:\n");
    const TaskStatus first = run(manager, sim, postural, Parameters{});

    // A canned task: a sweep from the ready posture and back, timed to the joint limits.
    const JointVector<Planar3> swept(-0.6, 1.0, -0.4);
    auto sweep = std::make_shared<TrajectorySet<Planar3>>(
        "sweep",
        std::vector<JointTrajectory<Planar3>>{time_path(
            model, ChainSet::of(arm), std::vector<JointVector<Planar3>>{ready.position, swept, ready.position})});
    auto canned = std::make_shared<CannedTask<Planar3>>("sweep", sweep, false);
    Parameters duration;
    duration.set("duration", 3.0);
    const TaskStatus second = run(manager, sim, canned, duration);

    // Where the tool is, by this policy; and where the closed form says it must be.
    robot_kinematics_data<Planar3> data(model);
    const auto& q = sim.state().position;
    const Eigen::Vector3d tool =
        robot_kinematics<Planar3>::pose(model, data, *model.description.find_link("tool"), q, BasePose{}).translation();
    const double a = q(0), b = a + q(1), c = b + q(2);
    const Eigen::Vector3d expected(0.4 * std::cos(a) + 0.3 * std::cos(b) + 0.2 * std::cos(c),
                                   0.4 * std::sin(a) + 0.3 * std::sin(b) + 0.2 * std::sin(c), 0.6);
    const double off = (tool - expected).norm();
    const double from_ready = (q - ready.position).cwiseAbs().maxCoeff();
    std::printf("  tool at %.4f %.4f %.4f (closed form: %.1e m off); joints %.1e rad from the ready posture\n",
                tool.x(), tool.y(), tool.z(), off, from_ready);
    std::printf("  the policy was called: forward %ld, pose %ld, jacobian %ld\n", policy_calls.forward,
                policy_calls.pose, policy_calls.jacobian);
    const bool ok = first == TaskStatus::completed && second == TaskStatus::completed && off < 1e-12 &&
                    from_ready < 1e-3 && policy_calls.forward > 0;
    std::printf("%s\n", ok ? "ok" : "FAILED");
    return ok ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 1;
  }
}
