#pragma once
/// \file simbody.hpp
/// Opt-in compiled instances of the Simbody layer: the dynamic model and the dynamic simulator.
/// Link TaskMatrix::simbody. See instances.hpp for how to opt in.

#include <taskmatrix/instances/instances.hpp>
#include <taskmatrix/sim/dynamic_simulator.hpp>
#include <taskmatrix/simbody/dynamic_model.hpp>

/// The Simbody layer's instances for robot `R`, each preceded by `KW`.
#define TASKMATRIX_SIMBODY_INSTANCES_WITH(KW, R)   \
  KW class ::taskmatrix::simbody::DynamicModel<R>; \
  KW class ::taskmatrix::detail::HeldTorques<R>;   \
  KW class ::taskmatrix::DynamicSimulator<R>;

/// In every translation unit that uses robot `R`: the Simbody layer's instances are compiled elsewhere.
#define TASKMATRIX_DECLARE_SIMBODY_INSTANCES(R) TASKMATRIX_SIMBODY_INSTANCES_WITH(TASKMATRIX_INSTANCE_DECLARE, R)
/// In exactly one translation unit of the program: compiles the Simbody layer's instances for robot `R`.
#define TASKMATRIX_DEFINE_SIMBODY_INSTANCES(R) TASKMATRIX_SIMBODY_INSTANCES_WITH(TASKMATRIX_INSTANCE_DEFINE, R)
