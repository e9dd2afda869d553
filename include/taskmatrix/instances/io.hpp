#pragma once
/// \file io.hpp
/// Opt-in compiled instances of io (pugixml, urdfdom): the robot loader (URDF and chain map),
/// posture and trajectory-set files. Link TaskMatrix::io. See instances.hpp for how to opt in.

#include <taskmatrix/instances/instances.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>

#include <string>

/// io's instances for robot `R`, each preceded by `KW`: the loaders are non-inline function
/// templates, so a declaration spares their whole call tree (XML, URDF parsing, the tables).
/// load_robot_model<R>() (from R::resources()) is left out: it does not compile for a robot
/// whose traits name no files (RuntimeRobot); it is a one-line call of the RobotResources form.
#define TASKMATRIX_IO_INSTANCES_WITH(KW, R)                                                                           \
  KW ::taskmatrix::RobotModel<R> taskmatrix::io::load_robot_model<R>(const std::string&, const std::string&);         \
  KW ::taskmatrix::RobotModel<R> taskmatrix::io::load_robot_model<R>(const std::string&);                             \
  KW ::taskmatrix::RobotModel<R> taskmatrix::io::load_robot_model<R>(const ::taskmatrix::RobotResources&);            \
  KW ::taskmatrix::Posture<R> taskmatrix::io::read_posture<R>(const ::taskmatrix::RobotModel<R>&, const std::string&, \
                                                              const ::taskmatrix::FileLimits&,                        \
                                                              const ::taskmatrix::Confinement&);                      \
  KW ::taskmatrix::TrajectorySet<R> taskmatrix::io::read_trajectory_set<R>(                                           \
      const ::taskmatrix::RobotModel<R>&, const std::string&, const ::taskmatrix::FileLimits&,                        \
      const ::taskmatrix::Confinement&);

/// In every translation unit that uses robot `R`: io's instances are compiled elsewhere.
#define TASKMATRIX_DECLARE_IO_INSTANCES(R) TASKMATRIX_IO_INSTANCES_WITH(TASKMATRIX_INSTANCE_DECLARE, R)
/// In exactly one translation unit of the program: compiles io's instances for robot `R`.
#define TASKMATRIX_DEFINE_IO_INSTANCES(R) TASKMATRIX_IO_INSTANCES_WITH(TASKMATRIX_INSTANCE_DEFINE, R)
