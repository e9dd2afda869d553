#pragma once
/// \file scenario.hpp
/// The scenario layer (docs/scenarios.md): the paper's two demonstrations as macro tasks run by
/// the execution manager (paper Figs. 4-7) on any robot given by its files (RobotResources), with
/// the run loop that checks the world with FCL every period. The demos, their tests and the
/// `taskmatrix` program use it, and so can a user's program for their own robot. The machines come
/// from a matrix file (the installed `demos.matrix.xml`, `Library::machine`); the same machines
/// are built here in C++ too (`pick_and_place`, `facing_and_waving`), and a test checks the two
/// agree:
///
//// - pick-and-place: if already holding something, release it; reach the object (walking when it
////   is out of reach), grasp it, reach the place, release it. When the object cannot be grasped,
////   the recovery path lets go and brings the arm back to rest.
/// - facing-and-waving: face a person who keeps walking (recurrent); when facing, get ready to wave
////   while facing goes on; then wave; when the wave completes, stop facing.
//
/// The world is checked with FCL at every control period: no link may touch an obstacle, and the
/// robot may not touch itself.
///
/// Needs TaskMatrix::scenario (exec, io, collision, planning and simbody together).

#include <taskmatrix/core/robot_resources.hpp>
#include <taskmatrix/scenario/table_world.hpp>

#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/collision/grasp.hpp>
#include <taskmatrix/collision/grasp_skill.hpp>
#include <taskmatrix/exec/execution_manager.hpp>
#include <taskmatrix/io/matrix_file.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/mdm/macro_task.hpp>
#include <taskmatrix/planning/planning_skill.hpp>
#include <taskmatrix/sim/dynamic_simulator.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/sim/recording.hpp>
#include <taskmatrix/skill/grasping.hpp>
#include <taskmatrix/task/canned.hpp>
#include <taskmatrix/task/facing.hpp>
#include <taskmatrix/task/grasp_release.hpp>
#include <taskmatrix/task/postural.hpp>
#include <taskmatrix/task/reach.hpp>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

namespace taskmatrix::scenario {

/// The robot's task programs the demos combine, with the skills behind them, for the robot whose
/// files `files` names: its collision exclusions (required: a LoadError when it names none), its
/// postures (rest, wave-posture, ungrasp-posture and those the matrix file names) and motions
/// (wave.xml). A robot whose hands the grasp skill cannot use (a hand of many joints without a
/// `<hand>` in its chain map) gets no `grasping` and no `grasp` task, `grasping_unavailable` saying
/// why; its machines that grasp are then not applicable (machine() says so) and the others run.
template <class R>
struct Library {
  /// The library of `m` (it must outlive the library), its files in `robot_files`.
  Library(const RobotModel<R>& m, RobotResources robot_files)
      : model(&m),
        files(std::move(robot_files)),
        allowed(collision::read_collision_exclusions(m, files)),
        planner(std::make_shared<planning::PlanningSkill<R>>(m, allowed)),
        grasping(make_grasping(m, allowed, grasping_unavailable)),
        reach(std::make_shared<ReachTask<R>>(planner, "reach", grasping)),
        grasp(grasping ? std::make_shared<GraspTask<R>>(grasping) : nullptr),
        release(std::make_shared<ReleaseTask<R>>(posture("ungrasp-posture.xml"))),
        rest_arm(std::make_shared<PosturalTask<R>>("arm-to-rest", "singlearm", arm_part(posture("rest.xml")), planner)),
        get_ready(
            std::make_shared<PosturalTask<R>>("get-ready-to-wave", "singlearm", posture("wave-posture.xml"), planner)),
        wave(std::make_shared<CannedTask<R>>("wave", motion("wave.xml"), true, "singlearm")),
        facing(std::make_shared<FacingTask<R>>()) {
    wave->require(postural_condition<R>("ready-to-wave", posture("wave-posture.xml")));
  }

  /// The macro task `name` of the matrix file `matrix_file` (the demos' machines are in the
  /// installed `demos.matrix.xml`: `installed_robots_directory() + "/demos.matrix.xml"`), loaded
  /// with this library's skills and the robot's postures and motions.
  std::shared_ptr<const MacroTask<R>> machine(const std::string& name, const std::string& matrix_file) const {
    io::MatrixContext<R> context(*model, files);
    context.planner = planner;
    context.grasping = grasping;
    context.grasping_unavailable = grasping_unavailable;
    if (!grasping) context.missing_parts = io::MissingParts::keep;  // what grasps loads as not applicable
    io::add_builtin_procedures(context);
    TaskMatrix<R> matrix(*model);
    io::load_matrix(matrix, matrix_file, context);
    auto task = std::dynamic_pointer_cast<const MacroTask<R>>(matrix.snapshot()->at(name).task);
    if (!task) throw ModelError("'" + name + "' in " + matrix_file + " is not a macro task");
    return task;
  }

  /// The robot's posture file `file` (in files.postures).
  Posture<R> posture(const std::string& file) const { return io::read_posture(*model, files.postures + "/" + file); }
  /// The robot's trajectory set `file` (in files.motions).
  std::shared_ptr<const TrajectorySet<R>> motion(const std::string& file) const {
    return std::make_shared<const TrajectorySet<R>>(io::read_trajectory_set(*model, files.motions + "/" + file));
  }
  /// The robot standing at its rest posture (rest.xml; joints it does not set at 0).
  RobotState<R> rest_state() const {
    RobotState<R> state(*model);
    state.position = model->constant(0);
    posture("rest.xml").apply_to(state.position);
    return state;
  }
  // The grasp skill, or null with the reason in `why` (the skill refuses hands it cannot use).
  static std::shared_ptr<collision::GraspSkill<R>> make_grasping(const RobotModel<R>& m,
                                                                 const collision::AllowedCollisions& allowed,
                                                                 std::string& why) {
    try {
      return std::make_shared<collision::GraspSkill<R>>(m, allowed);
    } catch (const ModelError& error) {
      why = error.what();
      return nullptr;
    }
  }
  // The right-arm part of a whole-body posture (it is mirrored when the left arm is granted).
  Posture<R> arm_part(Posture<R> whole) const {
    const ChainId arm = model->chains.at("rightarm");
    whole.chains = ChainSet::of(arm);
    whole.joints = model->chains[arm].joints;
    whole.name += "-arm";
    return whole;
  }

  const RobotModel<R>* model;            ///< the robot
  RobotResources files;                  ///< its files
  collision::AllowedCollisions allowed;  ///< its self-collision exclusions (from files.exclusions)
  std::string grasping_unavailable;      ///< why `grasping` is null (set before it, see make_grasping())
  std::shared_ptr<planning::PlanningSkill<R>> planner;
  std::shared_ptr<collision::GraspSkill<R>> grasping;  ///< null when the robot's hands cannot grasp
  std::shared_ptr<ReachTask<R>> reach;
  std::shared_ptr<GraspTask<R>> grasp;
  std::shared_ptr<ReleaseTask<R>> release;
  std::shared_ptr<PosturalTask<R>> rest_arm, get_ready;
  std::shared_ptr<CannedTask<R>> wave;
  std::shared_ptr<FacingTask<R>> facing;
};

/// Makes the robot's simulator, the robot at rest: kinematic (5 ms periods) or, when `dynamic`,
/// Simbody's (2 ms periods, computed-torque tracking). Calls `f(simulator, label suffix)` and
/// returns what it returns.
template <class R, class F>
int with_simulator(bool dynamic, const RobotModel<R>& model, const Library<R>& lib, F&& f) {
  const RobotState<R> start = lib.rest_state();
  std::printf("in the %s simulator\n", dynamic ? "dynamic (Simbody)" : "kinematic");
  if (dynamic) {
    DynamicSimulator<R> sim(model, 0.002, start);
    return f(sim, std::string("-dynamic"));
  }
  KinematicSimulator<R> sim(model, 0.005, start);
  return f(sim, std::string());
}

/// Pick-and-place (paper Fig. 4), with its recovery path. Throws ModelError, saying why, for a
/// robot without a grasp skill (Library::grasping_unavailable).
template <class R>
std::shared_ptr<const MacroTask<R>> pick_and_place(const Library<R>& lib) {
  if (!lib.grasp)
    throw ModelError("pick-and-place needs a grasp skill, and robot '" + lib.model->name +
                     "' has none: " + lib.grasping_unavailable);
  return MacroBuilder<R>("pick-and-place")
      .chains("singlearm singlehand base?")
      .parameter("object", ParameterType::object)
      .parameter("place", ParameterType::vector3)
      .state("let-go-first", lib.release)
      .state("reach-object", lib.reach)
      .wire("object", from_parameter("object"))
      .state("grasp", lib.grasp)
      .wire("object", from_parameter("object"))
      .state("reach-place", lib.reach)
      .wire("place", from_parameter("place"))
      .state("release", lib.release)
      .final()
      .state("let-go", lib.release)
      .state("retreat", lib.rest_arm)
      .final(FinalOutcome::recovered)  // the object was not moved: the caller must know
      // The paper's figure 4, one line per arrow:
      .on_start()
      .execute("let-go-first")
      .when("holding > 0")
      .on_start()
      .execute("reach-object")
      .when("holding == 0")
      .on("let-go-first", "task-complete")
      .execute("reach-object")
      .on("reach-object", "task-complete")
      .execute("grasp")
      .on("grasp", "task-complete")
      .execute("reach-place")
      .on("reach-place", "task-complete")
      .execute("release")
      // Recovery: when the object cannot be grasped (the reach for its grasp pose finds none, or
      // the closing hand does not hold it), let go and bring the arm back to rest.
      .on("reach-object", "task-failed")
      .execute("let-go")
      .on("grasp", "task-failed")
      .execute("let-go")
      .on("let-go", "task-complete")
      .execute("retreat")
      .build();
}

/// Facing-and-waving (paper Fig. 6).
template <class R>
std::shared_ptr<const MacroTask<R>> facing_and_waving(const Library<R>& lib) {
  return MacroBuilder<R>("facing-and-waving")
      .chains("base singlearm")
      .parameter("person", ParameterType::person)
      .parameter("waves", ParameterType::floating, ParameterValue(3.0))
      .state("facing", lib.facing)
      .wire("person", from_parameter("person"))
      .state("get-ready-to-wave", lib.get_ready)
      .state("wave", lib.wave)
      .wire("duration", from_parameter("waves"))
      .set("period", 1.0)
      .final()
      .on_start()
      .execute("facing")
      // Facing says goal-achieved each time it comes round to the person: get ready only once.
      .on("facing", "goal-achieved")
      .execute("get-ready-to-wave")
      .when("get_ready_to_wave_done == 0 && not(get_ready_to_wave_active)")
      .on("get-ready-to-wave", "task-complete")
      .execute("wave")
      .on("wave", "task-complete")
      .terminate("facing")
      .build();
}

/// What a demo run found.
struct Outcome {
  TaskId id = 0;                            ///< the macro task's run
  TaskStatus status = TaskStatus::unknown;  ///< how it ended
  std::string reason;                       ///< why, when it failed; what it recovered from
  double time = 0;                          ///< simulated seconds it took
  int collisions = 0;                       ///< control periods in which the robot touched an obstacle or itself
  std::string first_collision;              ///< what touched what, first
  double worst_facing_error = 0;            ///< facing-and-waving: while waving, how far off facing (rad)
};

/// What run() does besides running the task.
template <class R>
struct RunSetup {
  std::string support;               ///< a held object may rest on this object (the table)
  std::function<void(double)> each;  ///< called every period, before the tick (people walk there)
  /// the robot's self-collision exclusions (required: `&library.allowed`, or the robot's own)
  const collision::AllowedCollisions* allowed = nullptr;
  Recording<R>* record = nullptr;  ///< when set, every period is appended here (for the replay page)
};

namespace detail {
// T itself, in a context where no template argument is deduced (R comes from the manager alone, so
// a MacroTask pointer converts to a Task pointer).
template <class T>
struct same {
  using type = T;
};
template <class T>
using same_t = typename same<T>::type;

// True when `now` differs from `before` in what the collision world holds: the objects, which
// hand holds each, and where those that stand still stand (a held one moves with its hand).
inline bool collision_world_changed(const WorldState& before, const WorldState& now) {
  if (before.objects.size() != now.objects.size()) return true;
  for (std::size_t i = 0; i < now.objects.size(); ++i) {
    const auto& a = before.objects[i];
    const auto& b = now.objects[i];
    if (a.name != b.name || a.held_by != b.held_by || a.shape.kind != b.shape.kind) return true;
    if (!b.held_by && !a.pose.isApprox(b.pose, 0)) return true;
  }
  return false;
}
}  // namespace detail

/// Runs `task` with `parameters` on `sim` in `world` until it ends or `limit` seconds pass (the
/// manager must have been made from `sim`, so that its period is the simulator's):
/// service, tick, simulate, carry held objects, check collisions with FCL, and record. Every robot
/// link is checked against itself and every world object, and a held object against every other
/// one, except that a held object may rest on `setup.support` (the table it is picked from and
/// put down on). The FCL world is rebuilt only when the world changes (an object is taken or let
/// go), not every period.
template <class R, class Simulator>
Outcome run(ExecutionManager<R>& manager, Simulator& sim, WorldState& world,
            detail::same_t<std::shared_ptr<const Task<R>>> task, const Parameters& parameters, double limit,
            const detail::same_t<RunSetup<R>>& setup = {}) {
  const auto& model = sim.model();
  Outcome outcome;
  if (!setup.allowed)
    throw ModelError(
        "scenario::run: RunSetup::allowed is not set: give the robot's self-collision exclusions "
        "(&library.allowed, or collision::read_collision_exclusions(model, resources))");
  robot_collision<R> collision(model, *setup.allowed);
  robot_kinematics_data<R> kinematics(model);
  auto command = sim.hold();
  const Admission admission = manager.request(std::move(task), parameters);
  outcome.id = admission.id;
  if (!admission) {
    outcome.status = admission.status;
    outcome.reason = admission.reason;
    return outcome;
  }
  const double start = sim.time();
  if (setup.record) setup.record->add(sim.time(), sim.state(), world);
  WorldState checked = world;
  collision.set_world(world);
  std::vector<collision::WorldContact> contacts;
  std::vector<std::pair<int, int>> self;
  while (sim.time() - start < limit && !ended(manager.status(admission.id))) {
    if (setup.each) setup.each(sim.time());
    manager.service();
    manager.tick(sim.time(), command);
    sim.step(command);
    robot_kinematics<R>::forward(model, kinematics, sim.state().position, sim.state().base);
    carry_held_objects(model, kinematics, world);
    if (setup.record) setup.record->add(sim.time(), sim.state(), world);
    // FCL: the robot against itself and the world, held objects against the world.
    if (detail::collision_world_changed(checked, world)) {
      collision.set_world(world);
      checked = world;
    }
    collision.update(kinematics);
    contacts.clear();
    self.clear();
    collision.world_collision(&contacts);
    collision.self_collision(&self);
    contacts.erase(
        std::remove_if(contacts.begin(), contacts.end(),
                       [&](const collision::WorldContact& c) { return !c.held.empty() && c.object == setup.support; }),
        contacts.end());
    if ((!contacts.empty() || !self.empty()) && outcome.collisions++ == 0)
      outcome.first_collision = collision.describe(contacts) + (contacts.empty() || self.empty() ? "" : ", ") +
                                collision.describe(self) + " at " + std::to_string(sim.time()) + " s";
  }
  manager.service();  // hand the last outputs over, free the runs
  outcome.status = manager.status(admission.id);
  outcome.reason = manager.reason(admission.id);
  outcome.time = sim.time() - start;
  return outcome;
}

/// Puts a pen in the robot's open right hand, held (for the scenario that starts holding
/// something): where the grasp skill would have the hand close on it, the hand as it is.
template <class R>
void hold_pen(const RobotModel<R>& m, const collision::AllowedCollisions& allowed, const JointVector<R>& q,
              WorldState& world) {
  const ChainId hand = m.chains.at("righthand");
  const int palm = palm_link(m, hand);
  const Eigen::Isometry3d palm_now = pose_of_link(m, palm, q, BasePose{});
  collision::GraspPlanner<R> planner(m, hand);
  const Eigen::Vector3d fingers = palm_now.linear() * planner.finger_direction();
  WorldObject pen{"pen", Eigen::Isometry3d::Identity(), Shape::cylinder(0.01, 0.08), {}};
  pen.pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), -fingers).toRotationMatrix();
  pen.pose.translation() = palm_now.translation() + 0.12 * fingers;
  collision::GraspSkill<R> skill(m, allowed);
  const auto plan = skill.configure(hand, pen, palm_now);
  if (!plan.success) throw ModelError("the pen does not fit the hand: " + plan.reason);
  pen.pose.translation() += palm_now.translation() - plan.palm_pose.translation();
  pen.held_by = hand;
  pen.grip = palm_now.inverse() * pen.pose;
  world.objects.push_back(pen);
}

}  // namespace taskmatrix::scenario
