#pragma once
// Piece 4 of the compile-time sets (benchmarks/compile/): loading a robot and its files.
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>

#include "exercise_core.hpp"

#include <string>

#if TASKMATRIX_COMPILE_WITH_INSTANCES
#include <taskmatrix/instances/io.hpp>
TASKMATRIX_DECLARE_IO_INSTANCES(taskmatrix::robots::Humanoid26)
TASKMATRIX_DECLARE_IO_INSTANCES(taskmatrix::RuntimeRobot)
#endif

namespace taskmatrix::compile_benchmark {

/// Piece 4: a robot model from its URDF and chain map, a posture and a trajectory set.
template <class R>
std::size_t files(const std::string& chain_map, const std::string& folder) {
  const RobotModel<R> model = io::load_robot_model<R>(chain_map);
  const Posture<R> ready = io::read_posture(model, folder + "/postures/wave-posture.xml");
  const TrajectorySet<R> motion = io::read_trajectory_set(model, folder + "/motions/wave.xml");
  return ready.joints.size() + static_cast<std::size_t>(model.dof()) + motion.trajectories().size();
}

}  // namespace taskmatrix::compile_benchmark

#if TASKMATRIX_COMPILE_PIECE_WANTED(4)
template std::size_t taskmatrix::compile_benchmark::files<taskmatrix::robots::Humanoid26>(const std::string&,
                                                                                          const std::string&);
template std::size_t taskmatrix::compile_benchmark::files<taskmatrix::RuntimeRobot>(const std::string&,
                                                                                    const std::string&);
#endif
