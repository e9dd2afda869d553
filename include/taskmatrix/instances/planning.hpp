#pragma once
/// \file planning.hpp
/// Opt-in compiled instances of the planning layer (OMPL): the planning skill. Link
/// TaskMatrix::planning and TaskMatrix::collision. See instances.hpp for how to opt in.

#include <taskmatrix/instances/instances.hpp>
#include <taskmatrix/planning/planning_skill.hpp>

/// The planning layer's instances for robot `R`, each preceded by `KW`.
#define TASKMATRIX_PLANNING_INSTANCES_WITH(KW, R) KW class ::taskmatrix::planning::PlanningSkill<R>;

/// In every translation unit that uses robot `R`: the planning layer's instances are compiled elsewhere.
#define TASKMATRIX_DECLARE_PLANNING_INSTANCES(R) TASKMATRIX_PLANNING_INSTANCES_WITH(TASKMATRIX_INSTANCE_DECLARE, R)
/// In exactly one translation unit of the program: compiles the planning layer's instances for robot `R`.
#define TASKMATRIX_DEFINE_PLANNING_INSTANCES(R) TASKMATRIX_PLANNING_INSTANCES_WITH(TASKMATRIX_INSTANCE_DEFINE, R)
