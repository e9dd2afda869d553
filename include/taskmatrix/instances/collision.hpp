#pragma once
/// \file collision.hpp
/// Opt-in compiled instances of the collision layer (FCL): the collision model, its exclusions
/// file and the grasping skill. Link TaskMatrix::collision. See instances.hpp for how to opt in.

#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/collision/grasp_skill.hpp>
#include <taskmatrix/instances/instances.hpp>

#include <string>

/// The collision layer's instances for robot `R`, each preceded by `KW`.
#define TASKMATRIX_COLLISION_INSTANCES_WITH(KW, R)                                                   \
  KW class ::taskmatrix::collision::CollisionModel<R>;                                               \
  KW class ::taskmatrix::collision::GraspSkill<R>;                                                   \
  KW ::taskmatrix::collision::AllowedCollisions taskmatrix::collision::read_collision_exclusions<R>( \
      const ::taskmatrix::RobotModel<R>&, const std::string&);                                       \
  KW ::taskmatrix::collision::AllowedCollisions taskmatrix::collision::read_collision_exclusions<R>( \
      const ::taskmatrix::RobotModel<R>&, const ::taskmatrix::RobotResources&);

/// In every translation unit that uses robot `R`: the collision layer's instances are compiled elsewhere.
#define TASKMATRIX_DECLARE_COLLISION_INSTANCES(R) TASKMATRIX_COLLISION_INSTANCES_WITH(TASKMATRIX_INSTANCE_DECLARE, R)
/// In exactly one translation unit of the program: compiles the collision layer's instances for robot `R`.
#define TASKMATRIX_DEFINE_COLLISION_INSTANCES(R) TASKMATRIX_COLLISION_INSTANCES_WITH(TASKMATRIX_INSTANCE_DEFINE, R)
