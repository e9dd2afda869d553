#pragma once
/// \file core.hpp
/// Opt-in compiled instances of the core (Eigen only): kinematics, inverse kinematics, the
/// kinematic simulator, trajectory tracking, the conditions' heavy parts, canned and postural
/// tasks, run_task. See instances.hpp for how to opt in.

#include <taskmatrix/condition/chain_free.hpp>
#include <taskmatrix/condition/composite.hpp>
#include <taskmatrix/condition/postural.hpp>
#include <taskmatrix/instances/instances.hpp>
#include <taskmatrix/motion/joint_trajectory.hpp>
#include <taskmatrix/motion/trajectory_set.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/skill/inverse_kinematics.hpp>
#include <taskmatrix/skill/kinematics.hpp>
#include <taskmatrix/skill/tracking.hpp>
#include <taskmatrix/task/canned.hpp>
#include <taskmatrix/task/postural.hpp>
#include <taskmatrix/task/run_task.hpp>

/// The core's instances for robot `R`, each preceded by `KW` (TASKMATRIX_INSTANCE_DECLARE or
/// TASKMATRIX_INSTANCE_DEFINE). The classes are the ones whose code dominates a user's
/// translation unit (scripts/compile_time.py --breakdown); the function templates are the
/// non-inline entry points, whose declaration spares their whole call tree.
#define TASKMATRIX_CORE_INSTANCES_WITH(KW, R)                                                                     \
  KW struct ::taskmatrix::KinematicsData<R>;                                                                      \
  KW void ::taskmatrix::forward_kinematics<R, ::taskmatrix::JointVector<R>>(                                      \
      const ::taskmatrix::RobotModel<R>&, ::taskmatrix::KinematicsData<R>&,                                       \
      const ::Eigen::MatrixBase<::taskmatrix::JointVector<R>>&, const ::taskmatrix::BasePose&);                   \
  KW class ::taskmatrix::InverseKinematics<R>;                                                                    \
  KW class ::taskmatrix::KinematicSimulator<R>;                                                                   \
  KW class ::taskmatrix::TrajectoryTracker<R>;                                                                    \
  KW class ::taskmatrix::JointTrajectory<R>;                                                                      \
  KW class ::taskmatrix::TrajectorySet<R>;                                                                        \
  KW struct ::taskmatrix::detail::PosturalCondition<R>;                                                           \
  KW struct ::taskmatrix::detail::ChainsFreeCondition<R>;                                                         \
  KW struct ::taskmatrix::detail::AllOf<R>;                                                                       \
  KW struct ::taskmatrix::detail::AnyOf<R>;                                                                       \
  KW struct ::taskmatrix::detail::Not<R>;                                                                         \
  KW ::taskmatrix::Condition<R> taskmatrix::postural_condition<R>(std::string, ::taskmatrix::Posture<R>,          \
                                                                  ::taskmatrix::PostureTolerance);                \
  KW ::taskmatrix::Condition<R> taskmatrix::chains_free<R>(const ::taskmatrix::RobotModel<R>&, std::string_view); \
  KW class ::taskmatrix::CannedTask<R>;                                                                           \
  KW class ::taskmatrix::detail::CannedRun<R>;                                                                    \
  KW class ::taskmatrix::PosturalTask<R>;                                                                         \
  KW class ::taskmatrix::detail::PosturalRun<R>;                                                                  \
  KW ::taskmatrix::RunReport taskmatrix::run_task<R, ::taskmatrix::KinematicSimulator<R>>(                        \
      const ::taskmatrix::Task<R>&, ::taskmatrix::KinematicSimulator<R>&, ::taskmatrix::WorldState&,              \
      const ::taskmatrix::Parameters&, double, ::taskmatrix::ChainSet,                                            \
      const std::common_type_t<std::function<void(const ::taskmatrix::RobotState<R>&)>>&);

/// In every translation unit that uses robot `R`: the core's instances are compiled elsewhere.
#define TASKMATRIX_DECLARE_CORE_INSTANCES(R) TASKMATRIX_CORE_INSTANCES_WITH(TASKMATRIX_INSTANCE_DECLARE, R)
/// In exactly one translation unit of the program: compiles the core's instances for robot `R`.
#define TASKMATRIX_DEFINE_CORE_INSTANCES(R) TASKMATRIX_CORE_INSTANCES_WITH(TASKMATRIX_INSTANCE_DEFINE, R)
