#pragma once
// The core pieces of the compile-time sets (benchmarks/compile/): what a scheduler-side user
// instantiates of the core for robot R, one function template per piece so that
// scripts/compile_time.py --breakdown can time each piece alone (TASKMATRIX_COMPILE_PIECE).
#include <taskmatrix/condition/chain_free.hpp>
#include <taskmatrix/condition/composite.hpp>
#include <taskmatrix/condition/postural.hpp>
#include <taskmatrix/runtime_robot.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/skill/inverse_kinematics.hpp>
#include <taskmatrix/skill/kinematics.hpp>
#include <taskmatrix/task/canned.hpp>
#include <taskmatrix/task/run_task.hpp>

#include <humanoid26/humanoid26.hpp>

#include <memory>

// TASKMATRIX_COMPILE_WITH_INSTANCES=1: the same translation unit with the opt-in compiled
// instances declared (include/taskmatrix/instances/); instances.cpp defines them.
#if TASKMATRIX_COMPILE_WITH_INSTANCES
#include <taskmatrix/instances/core.hpp>
TASKMATRIX_DECLARE_CORE_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DECLARE_CORE_INSTANCES(taskmatrix::RuntimeRobot)
#endif

// Each piece is instantiated for Humanoid26 and RuntimeRobot unless TASKMATRIX_COMPILE_PIECE
// names another one (0, the default: every piece).
#ifndef TASKMATRIX_COMPILE_PIECE
#define TASKMATRIX_COMPILE_PIECE 0
#endif
#define TASKMATRIX_COMPILE_PIECE_WANTED(number) (TASKMATRIX_COMPILE_PIECE == 0 || TASKMATRIX_COMPILE_PIECE == (number))

namespace taskmatrix::compile_benchmark {

/// Piece 1: state, a postural condition and a chain condition, combined and explained.
template <class R>
bool conditions(const RobotModel<R>& model, const Posture<R>& ready) {
  const RobotState<R> state(model);
  const auto condition = postural_condition<R>("ready", ready) && chains_free(model, "singlearm");
  const WorldState world;
  const ConditionContext<R> context{model, state, world, ChainSet{}, nullptr};
  return condition.explain(context).holds;
}

/// Piece 2: forward kinematics and an IK solve for the right arm's tip.
template <class R>
double kinematics(const RobotModel<R>& model) {
  const RobotState<R> state(model);
  KinematicsData<R> data(model);
  R::kinematics_policy::forward(model, data, state.position, state.base);
  const ChainId arm = model.chains.at("rightarm");
  const int tip = *model.description.find_link(model.chains[arm].tip_link);
  InverseKinematics<R> ik(model, ChainSet::of(arm));
  IkGoal goal;
  goal.link = tip;
  goal.position = data.link_pose[static_cast<std::size_t>(tip)].translation();
  return ik.solve(goal, state.position).position_error;
}

/// Piece 3: a canned task run in the kinematic simulator.
template <class R>
double simulation(const RobotModel<R>& model, std::shared_ptr<const TrajectorySet<R>> motion) {
  KinematicSimulator<R> sim(model, 0.005, RobotState<R>(model));
  WorldState scene;
  const CannedTask<R> wave("wave", std::move(motion), true, "singlearm");
  return run_task(wave, sim, scene, Parameters{}, 1.0).ended;
}

}  // namespace taskmatrix::compile_benchmark

#if TASKMATRIX_COMPILE_PIECE_WANTED(1)
template bool taskmatrix::compile_benchmark::conditions(const taskmatrix::RobotModel<taskmatrix::robots::Humanoid26>&,
                                                        const taskmatrix::Posture<taskmatrix::robots::Humanoid26>&);
template bool taskmatrix::compile_benchmark::conditions(const taskmatrix::RobotModel<taskmatrix::RuntimeRobot>&,
                                                        const taskmatrix::Posture<taskmatrix::RuntimeRobot>&);
#endif
#if TASKMATRIX_COMPILE_PIECE_WANTED(2)
template double taskmatrix::compile_benchmark::kinematics(
    const taskmatrix::RobotModel<taskmatrix::robots::Humanoid26>&);
template double taskmatrix::compile_benchmark::kinematics(const taskmatrix::RobotModel<taskmatrix::RuntimeRobot>&);
#endif
#if TASKMATRIX_COMPILE_PIECE_WANTED(3)
template double taskmatrix::compile_benchmark::simulation(
    const taskmatrix::RobotModel<taskmatrix::robots::Humanoid26>&,
    std::shared_ptr<const taskmatrix::TrajectorySet<taskmatrix::robots::Humanoid26>>);
template double taskmatrix::compile_benchmark::simulation(
    const taskmatrix::RobotModel<taskmatrix::RuntimeRobot>&,
    std::shared_ptr<const taskmatrix::TrajectorySet<taskmatrix::RuntimeRobot>>);
#endif
