#pragma once
/// \file trajectory_plot.hpp
/// Plots of joint trajectories as standalone SVG: for every joint, its position between its lower
/// and upper limits and its velocity between plus and minus its velocity limit, against time. Any
/// sampled motion can be drawn: a JointTrajectory or TrajectorySet (as planned or retimed), or a
/// recording of a run (JointRecording, sim/recording.hpp: what the simulator measured). Samples past a limit are
/// drawn in red, so a plot shows at a glance whether a motion keeps to the robot's limits.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/sim/recording.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace taskmatrix {

/// How a plot is drawn.
struct PlotOptions {
  int width = 900;                           ///< px
  int panel_height = 110;                    ///< px per panel (a joint has two: position and velocity)
  int samples = 400;                         ///< samples across the duration
  std::string title = "joint trajectories";  ///< the heading
};

namespace detail {
inline std::string plot_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}
template <class T, class = void>
struct has_trajectories : std::false_type {};
template <class T>
struct has_trajectories<T, std::void_t<decltype(std::declval<const T&>().trajectories())>> : std::true_type {};

inline std::string plot_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", x);
  return buffer;
}
}  // namespace detail

/// The plot of `joints` of `model` over `[0, duration]`, sampled by `sample(t, q, qd)` (which
/// fills full-size joint vectors), as SVG text. Throws std::invalid_argument for no joints or a
/// non-positive duration.
template <class R>
std::string plot_joints_svg(const RobotModel<R>& model, const std::vector<int>& joints, double duration,
                            const std::function<void(double, JointVector<R>&, JointVector<R>&)>& sample,
                            const PlotOptions& options = {}) {
  if (joints.empty()) throw std::invalid_argument("plot_joints_svg: no joints to plot");
  if (!(duration > 0)) throw std::invalid_argument("plot_joints_svg: the duration must be positive");
  const int n = std::max(2, options.samples);
  std::vector<double> times(static_cast<std::size_t>(n));
  std::vector<std::vector<double>> q(joints.size(), std::vector<double>(static_cast<std::size_t>(n))), v = q;
  JointVector<R> qs = model.constant(0), vs = model.constant(0);
  for (int k = 0; k < n; ++k) {
    const double t = duration * k / (n - 1);
    times[static_cast<std::size_t>(k)] = t;
    sample(t, qs, vs);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      q[j][static_cast<std::size_t>(k)] = static_cast<double>(qs(joints[j]));
      v[j][static_cast<std::size_t>(k)] = static_cast<double>(vs(joints[j]));
    }
  }
  const int left = 150, right = 20, top = 40, gap = 18;
  const int plot_width = options.width - left - right;
  const int height = top + static_cast<int>(joints.size()) * 2 * (options.panel_height + gap) + 30;
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << options.width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << left << "\" y=\"22\" font-size=\"15\">" << detail::plot_escape(options.title) << "</text>\n";
  int y0 = top;
  auto panel = [&](const std::string& label, const std::vector<double>& values, double lo, double hi,
                   const char* colour) {
    // Range: the limits (when finite) and the values, with a margin.
    double a = std::isfinite(lo) ? lo : *std::min_element(values.begin(), values.end());
    double b = std::isfinite(hi) ? hi : *std::max_element(values.begin(), values.end());
    a = std::min(a, *std::min_element(values.begin(), values.end()));
    b = std::max(b, *std::max_element(values.begin(), values.end()));
    if (b - a < 1e-9) {
      a -= 1;
      b += 1;
    }
    const double margin = 0.08 * (b - a);
    a -= margin;
    b += margin;
    auto X = [&](double t) { return left + plot_width * t / duration; };
    auto Y = [&](double value) { return y0 + options.panel_height * (b - value) / (b - a); };
    svg << "<g class=\"panel\" data-label=\"" << detail::plot_escape(label) << "\">\n";
    svg << "<rect x=\"" << left << "\" y=\"" << y0 << "\" width=\"" << plot_width << "\" height=\""
        << options.panel_height << "\" fill=\"#fafafa\" stroke=\"#999\"/>\n";
    svg << "<text x=\"" << left - 8 << "\" y=\"" << y0 + options.panel_height / 2 << "\" text-anchor=\"end\">"
        << detail::plot_escape(label) << "</text>\n";
    for (double limit : {lo, hi})
      if (std::isfinite(limit))
        svg << "<line class=\"limit\" x1=\"" << left << "\" x2=\"" << left + plot_width << "\" y1=\""
            << detail::plot_number(Y(limit)) << "\" y2=\"" << detail::plot_number(Y(limit))
            << "\" stroke=\"#c33\" stroke-dasharray=\"5,4\"><title>limit " << limit << "</title></line>\n";
    svg << "<text x=\"" << left + 4 << "\" y=\"" << y0 + 12 << "\" fill=\"#666\">" << detail::plot_number(b - margin)
        << "</text>\n";
    svg << "<text x=\"" << left + 4 << "\" y=\"" << y0 + options.panel_height - 4 << "\" fill=\"#666\">"
        << detail::plot_number(a + margin) << "</text>\n";
    svg << "<polyline class=\"series\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\" points=\"";
    for (std::size_t k = 0; k < values.size(); ++k)
      svg << detail::plot_number(X(times[k])) << ',' << detail::plot_number(Y(values[k])) << ' ';
    svg << "\"/>\n";
    int outside = 0;
    for (std::size_t k = 0; k < values.size(); ++k)
      if ((std::isfinite(lo) && values[k] < lo - 1e-9) || (std::isfinite(hi) && values[k] > hi + 1e-9)) {
        ++outside;
        svg << "<circle class=\"violation\" cx=\"" << detail::plot_number(X(times[k])) << "\" cy=\""
            << detail::plot_number(Y(values[k])) << "\" r=\"2.5\" fill=\"red\"/>\n";
      }
    svg << "</g>\n";
    y0 += options.panel_height + gap;
    return outside;
  };
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const int joint = joints[j];
    const std::string name = model.joint_names[static_cast<std::size_t>(joint)];
    panel(name + " position", q[j], static_cast<double>(model.lower(joint)), static_cast<double>(model.upper(joint)),
          "#1f5fa8");
    const double vmax = static_cast<double>(model.max_velocity(joint));
    panel(name + " velocity", v[j], -vmax, vmax, "#2a8a3a");
  }
  svg << "<text x=\"" << left << "\" y=\"" << height - 8 << "\" fill=\"#444\">0 s</text>\n";
  svg << "<text x=\"" << left + plot_width << "\" y=\"" << height - 8 << "\" text-anchor=\"end\" fill=\"#444\">"
      << detail::plot_number(duration) << " s</text>\n</svg>\n";
  return svg.str();
}

/// The plot of a trajectory or trajectory set (anything with `joints()` or `trajectories()`,
/// `duration()` and `evaluate(t, q, qd, qdd)`), every joint it drives.
template <class R, class Motion>
std::string plot_motion_svg(const RobotModel<R>& model, const Motion& motion, const PlotOptions& options = {}) {
  std::vector<int> joints;
  if constexpr (detail::has_trajectories<Motion>::value) {
    for (const auto& trajectory : motion.trajectories())
      for (int joint : trajectory.joints()) joints.push_back(joint);
  } else {
    joints = motion.joints();
  }
  JointVector<R> qdd = model.constant(0);
  return plot_joints_svg<R>(
      model, joints, motion.duration(),
      [&](double t, JointVector<R>& q, JointVector<R>& qd) { motion.evaluate(t, q, qd, qdd); }, options);
}

/// The plot of a recording, for `joints` (linear between samples).
template <class R>
std::string plot_recording_svg(const RobotModel<R>& model, const JointRecording<R>& recording,
                               const std::vector<int>& joints, const PlotOptions& options = {}) {
  if (recording.time.size() < 2)
    throw std::invalid_argument("plot_recording_svg: the recording needs two samples or more");
  const double start = recording.time.front(), duration = recording.time.back() - start;
  return plot_joints_svg<R>(
      model, joints, duration,
      [&](double t, JointVector<R>& q, JointVector<R>& qd) {
        const double at = start + t;
        const auto it = std::lower_bound(recording.time.begin(), recording.time.end(), at);
        const std::size_t k =
            std::min<std::size_t>(static_cast<std::size_t>(it - recording.time.begin()), recording.time.size() - 1);
        q = recording.position[k];
        qd = recording.velocity[k];
      },
      options);
}

/// Writes `svg` to `path`; throws std::runtime_error naming the path when it cannot.
inline void write_svg_file(const std::string& path, const std::string& svg) {
  std::ofstream out(path);
  out << svg;
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace taskmatrix
