#pragma once
/// \file taskmatrix.hpp
/// The core of TaskMatrix in one include: robot traits and models, chains, state, conditions,
/// forward kinematics and the kinematic simulator. Eigen only; the adapters (Simbody, FCL, OMPL,
/// XML and URDF input) have their own headers and CMake targets.

#include <taskmatrix/condition/chain_free.hpp>
#include <taskmatrix/condition/composite.hpp>
#include <taskmatrix/condition/condition.hpp>
#include <taskmatrix/condition/postural.hpp>
#include <taskmatrix/core/chain_set.hpp>
#include <taskmatrix/core/chain_table.hpp>
#include <taskmatrix/core/command.hpp>
#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/geometry.hpp>
#include <taskmatrix/core/mirror.hpp>
#include <taskmatrix/core/posture.hpp>
#include <taskmatrix/core/robot_description.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/robot_traits.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/sim/kinematic_simulator.hpp>
#include <taskmatrix/skill/kinematics.hpp>
