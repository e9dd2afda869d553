#pragma once
/// \file common.hpp
/// What every benchmark repeats: the robot model, loaded once from its files, and a correctness
/// check that fails the whole run. Google Benchmark's SkipWithError only marks one benchmark and
/// the binary still exits 0; a benchmark whose check fails here makes the binary exit 1, so
/// ctest's short runs and scripts/benchmark_report.py see it.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/runtime_robot.hpp>

#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace taskmatrix::bench {

/// The repository's root folder (benchmarks read tests/data from it).
inline std::string repository_root() {
  std::string file = __FILE__;  // <root>/benchmarks/common/taskmatrix_bench/common.hpp
  for (int up = 0; up < 4; ++up) file = file.substr(0, file.find_last_of('/'));
  return file;
}

/// The shared robots folder: $TASKMATRIX_SHARED_ROBOTS_DIR, else ../shared/robots beside the repository.
inline std::string shared_robots() {
  const char* shared = std::getenv("TASKMATRIX_SHARED_ROBOTS_DIR");
  return shared ? std::string(shared) : repository_root() + "/../shared/robots";
}
/// The Unitree H1's URDF in the shared robots folder.
inline std::string h1_urdf() { return shared_robots() + "/unitree_h1/h1.urdf"; }
/// The Unitree G1's URDF in the shared robots folder.
inline std::string g1_urdf() { return shared_robots() + "/unitree_g1/g1_29dof_with_hand_rev_1_0.urdf"; }

/// The H1 as published, with the project's chain map (tests/data), loaded on first use and kept.
inline const RobotModel<RuntimeRobot>& unitree_h1() {
  static const auto loaded =
      io::load_robot_model<RuntimeRobot>(h1_urdf(), repository_root() + "/tests/data/unitree_h1.chains.xml");
  return loaded;
}
/// The G1 as published (floating root, Dex3 hands, STL meshes), with the project's chain map.
inline const RobotModel<RuntimeRobot>& unitree_g1() {
  static const auto loaded =
      io::load_robot_model<RuntimeRobot>(g1_urdf(), repository_root() + "/tests/data/unitree_g1.chains.xml");
  return loaded;
}

/// Robot `R`'s model from its files (robots/<name>/), loaded on first use and kept.
template <class R>
const RobotModel<R>& model() {
  static const auto loaded = io::load_robot_model<R>();
  return loaded;
}

/// Whether any benchmark of this binary failed its correctness check.
inline std::atomic<bool>& failed_any() {
  static std::atomic<bool> failed{false};
  return failed;
}

/// Ends benchmark `state` with `why` and makes the binary exit 1 (a wrong answer is no figure).
inline void fail(benchmark::State& state, const std::string& why) {
  failed_any() = true;
  std::fprintf(stderr, "benchmark check failed: %s\n", why.c_str());
  state.SkipWithError(why.c_str());
}

/// Runs the registered benchmarks; 1 if any failed its check (or the flags were wrong), else 0.
inline int run_main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return failed_any() ? 1 : 0;
}

}  // namespace taskmatrix::bench

/// The benchmarks' main: BENCHMARK_MAIN(), but exiting 1 when a correctness check failed.
#define TASKMATRIX_BENCHMARK_MAIN() \
  int main(int argc, char** argv) { return taskmatrix::bench::run_main(argc, argv); }
