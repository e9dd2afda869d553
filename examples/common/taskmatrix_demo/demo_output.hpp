#pragma once
// What every demo program prints and writes: the execution trace, the timeline picture (SVG: a
// row per chain, a bar per task holding it, message marks) and the macro task as a Graphviz
// drawing (.dot, and .svg when Graphviz's `dot` is installed), the right arm's joints against
// their limits (SVG) and the replay page (HTML: the robot in 3D beside the timeline).

#include <taskmatrix/core/robot_resources.hpp>
#include <taskmatrix/exec/execution_log.hpp>
#include <taskmatrix/viz/graphviz.hpp>
#include <taskmatrix/viz/replay_page.hpp>
#include <taskmatrix/viz/timeline_svg.hpp>
#include <taskmatrix/viz/trajectory_plot.hpp>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

namespace taskmatrix::demo {

/// The demos' command line: `[output-directory] [word] [--dynamic] [--urdf FILE --chains FILE
/// --robot-dir DIR --exclusions FILE [--package-path DIR]...]`, in any order after the directory.
/// With `--urdf`, the demo runs on that robot loaded at run time (a RuntimeRobot), its postures
/// and motions in DIR/postures and DIR/motions, as the `taskmatrix` program's options of the same
/// names do.
struct Arguments {
  /// Parses argv; throws std::invalid_argument for an option without its value.
  Arguments(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--dynamic")
        dynamic = true;
      else if (a == "--urdf")
        robot.urdf = value();
      else if (a == "--chains")
        robot.chain_map = value();
      else if (a == "--exclusions")
        robot.exclusions = value();
      else if (a == "--package-path")
        robot.package_paths.push_back(value());
      else if (a == "--robot-dir") {
        robot.folder = value();
        robot.postures = robot.folder + "/postures";
        robot.motions = robot.folder + "/motions";
      } else if (!has_output) {
        output = a;
        has_output = true;
      } else
        word = a;
    }
    if (!robot.urdf.empty() && (robot.chain_map.empty() || robot.folder.empty() || robot.exclusions.empty()))
      throw std::invalid_argument("--urdf needs --chains, --robot-dir and --exclusions too");
  }
  /// Whether a robot was given with --urdf (else the demo's own robot).
  bool runtime_robot() const { return !robot.urdf.empty(); }
  std::string output = ".";  ///< where the pictures go
  std::string word;          ///< the scenario, for programs that have several
  bool dynamic = false;      ///< the Simbody dynamic simulator instead of the kinematic one
  bool has_output = false;   ///< an output directory was given
  RobotResources robot;      ///< with --urdf: the robot's files
};

/// The demo's own assertions: each is printed; any failure makes the program exit non-zero, so
/// the demos double as tests (ctest runs them).
class Checks {
public:
  /// Checks `ok`, printing `what`.
  void operator()(bool ok, const std::string& what) {
    std::cout << (ok ? "  ok      " : "  FAILED  ") << what << '\n';
    failed_ += ok ? 0 : 1;
  }
  /// The exit code: 0 when every check passed.
  int exit_code() const { return failed_ == 0 ? 0 : 1; }

private:
  int failed_ = 0;
};

/// The first log entry of `event` for the run called `name` (`machine/state`), or nullptr.
inline const LogEntry* find_entry(const ExecutionLog& log, LogEvent event, const std::string& name) {
  for (std::size_t i = 0; i < log.size(); ++i)
    if (log[i].event == event && log[i].name == name) return &log[i];
  return nullptr;
}

/// Prints the log as a trace, with the chains each admission was granted.
inline void print_trace(const ExecutionLog& log, const ChainTable& chains) {
  log.for_each([&](const LogEntry& e) {
    write_trace_line(std::cout, e);
    if (e.event == LogEvent::admitted) {
      std::cout << "              granted";
      e.chains.for_each([&](ChainId c) { std::cout << ' ' << chains[c].name; });
      std::cout << '\n';
    }
  });
}

/// Writes `<stem>-timeline.svg` and `<stem>-machine.dot` (and `.svg`) into `directory`.
template <class R>
void write_pictures(const std::string& directory, const std::string& stem, const ExecutionLog& log,
                    const ChainTable& chains, const MacroTask<R>& machine) {
  const std::string timeline = directory + "/" + stem + "-timeline.svg";
  TimelineOptions options;
  options.title = stem;
  write_timeline_svg_file(timeline, log, chains, options);
  const std::string dot = directory + "/" + stem + "-machine.dot";
  std::ofstream(dot) << graphviz(machine);
  const bool drawn = render_graphviz(dot, directory + "/" + stem + "-machine.svg");
  std::cout << "wrote " << timeline << ", " << dot << (drawn ? " and its .svg" : " (install graphviz to draw it)")
            << '\n';
}

/// Writes `<stem>-arm.svg`: the right arm's joints, position and velocity against their limits,
/// as the simulator measured them.
template <class R>
void write_arm_plot(const std::string& directory, const std::string& stem, const RobotModel<R>& model,
                    const JointRecording<R>& arm) {
  if (arm.time.size() < 2) return;
  PlotOptions options;
  options.title = stem + ": the right arm, measured";
  const std::string path = directory + "/" + stem + "-arm.svg";
  write_svg_file(path, plot_recording_svg(model, arm, model.chains[model.chains.at("rightarm")].joints, options));
  std::cout << "wrote " << path << '\n';
}

/// Writes `<stem>-replay.html`: the recorded run in 3D beside its timeline. three.js comes from
/// the build tree (TASKMATRIX_THREE_MODULE, set by CMake) or the environment variable of that
/// name; without it the page is not written and the reason is printed (the demo goes on).
template <class R>
void write_replay(const std::string& directory, const std::string& stem, const RobotModel<R>& model,
                  const Recording<R>& recording, const ExecutionLog& log) {
  ReplayOptions options;
  options.title = stem;
#ifdef TASKMATRIX_THREE_MODULE
  if (!std::getenv("TASKMATRIX_THREE_MODULE")) options.three_module = TASKMATRIX_THREE_MODULE;
#endif
  const std::string path = directory + "/" + stem + "-replay.html";
  try {
    write_replay_html_file(path, model, recording, &log, options);
    std::cout << "wrote " << path << '\n';
  } catch (const std::runtime_error& error) {
    std::cout << "no replay page: " << error.what() << '\n';
  }
}

}  // namespace taskmatrix::demo
