#pragma once
/// \file trajectory_set_file.hpp
/// Reads per-robot trajectory-set files (`motions/wave.xml`): the motions canned tasks play.

#include <taskmatrix/io/detail/xml_document.hpp>
#include <taskmatrix/motion/trajectory_set.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace taskmatrix::io {

namespace detail {
inline Interpolation parse_interpolation(const XmlDocument& xml, const pugi::xml_node& node, Interpolation fallback) {
  const std::string text = node.attribute("interpolation").value();
  if (text.empty()) return fallback;
  if (text == "cubic") return Interpolation::cubic;
  if (text == "quintic") return Interpolation::quintic;
  if (text == "stop-at-waypoints") return Interpolation::stop_at_waypoints;
  xml.fail(node, "interpolation must be 'cubic', 'quintic' or 'stop-at-waypoints', not '" + text + "'");
}
inline Boundary parse_boundary(const XmlDocument& xml, const pugi::xml_node& node, Boundary fallback) {
  const std::string text = node.attribute("boundary").value();
  if (text.empty()) return fallback;
  if (text == "rest") return Boundary::rest;
  if (text == "periodic") return Boundary::periodic;
  xml.fail(node, "boundary must be 'rest' or 'periodic', not '" + text + "'");
}
}  // namespace detail

/// The latest time, in seconds, a way-point of a trajectory-set file may have: the longest
/// `duration` a canned task plays (CannedTask). A later time (1e308) is refused at load.
inline constexpr double max_waypoint_time = 3600.0;

/// Reads a trajectory set of `model`. Each `<joint-trajectory chains="...">` drives the joints of
/// its chains (in chain order) or the joints it lists; each `<waypoint time positions>` gives one
/// value per joint, within limits. Throws LoadError with file, line and element. The file is read
/// by read_regular_file() (`limits`; `confinement`: the folders it must be in, ConfinementError).
template <class R>
TrajectorySet<R> read_trajectory_set(const RobotModel<R>& model, const std::string& path, const FileLimits& limits = {},
                                     const Confinement& confinement = {}) {
  const detail::XmlDocument xml(path, limits, confinement);
  const pugi::xml_node root = xml.root("trajectory-set");
  xml.allow_attributes(root, {"name", "interpolation", "boundary"});
  const std::string name = xml.name(root, "name");
  const Interpolation set_interpolation = detail::parse_interpolation(xml, root, Interpolation::cubic);
  const Boundary set_boundary = detail::parse_boundary(xml, root, Boundary::rest);
  std::vector<JointTrajectory<R>> trajectories;
  for (const pugi::xml_node& node : xml.elements(root)) {
    if (std::string_view(node.name()) != "joint-trajectory")
      xml.fail(node, "unknown element (allowed: joint-trajectory)");
    xml.allow_attributes(node, {"chains", "joints", "interpolation", "boundary"});
    ChainSet chains;
    try {
      chains = model.chains.set_of(xml.required(node, "chains"));
    } catch (const ModelError& error) {
      xml.fail(node, error.what());
    }
    std::vector<int> joints;
    if (node.attribute("joints")) {
      ChainTable::for_each_word(node.attribute("joints").value(), [&](std::string_view word) {
        const auto index = model.find_joint(word);
        if (!index) xml.fail(node, "robot '" + model.name + "' has no joint '" + std::string(word) + "'");
        if (!(model.chains.chains_of_joint(*index) & chains).size())
          xml.fail(node, "joint '" + std::string(word) + "' is not in the trajectory's chains");
        joints.push_back(*index);
      });
    } else {
      chains.for_each([&](ChainId id) {
        for (int joint : model.chains[id].joints) joints.push_back(joint);
      });
    }
    if (joints.empty()) xml.fail(node, "the trajectory drives no joint");
    std::vector<double> times;
    std::vector<std::vector<double>> columns;
    for (const pugi::xml_node& waypoint : xml.elements(node)) {
      if (std::string_view(waypoint.name()) != "waypoint") xml.fail(waypoint, "unknown element (allowed: waypoint)");
      xml.allow_attributes(waypoint, {"time", "positions"});
      xml.no_children(waypoint);
      const double time = xml.required_number(waypoint, "time");
      if (time < 0 || time > max_waypoint_time)
        xml.fail(waypoint, "time " + detail::number_text(time) + " s is outside [0, " +
                               detail::number_text(max_waypoint_time) +
                               "] s, the way-point times a trajectory set may have (the longest a canned task plays): "
                               "give a time in the range");
      times.push_back(time);
      std::vector<double> values;
      std::istringstream in(xml.required(waypoint, "positions"));
      std::string word;
      while (in >> word) {
        char* end = nullptr;
        const double value = std::strtod(word.c_str(), &end);
        if (end == word.c_str() || *end != '\0' || !std::isfinite(value))
          xml.fail(waypoint, "positions must be numbers, not '" + word + "'");
        values.push_back(value);
      }
      if (values.size() != joints.size())
        xml.fail(waypoint, "expected " + std::to_string(joints.size()) + " positions (one per joint), got " +
                               std::to_string(values.size()));
      for (std::size_t j = 0; j < joints.size(); ++j)
        if (values[j] < model.lower(joints[j]) || values[j] > model.upper(joints[j]))
          xml.fail(waypoint, "joint '" + model.joint_names[static_cast<std::size_t>(joints[j])] + "' position " +
                                 std::to_string(values[j]) + " is outside its limits");
      columns.push_back(std::move(values));
    }
    typename JointTrajectory<R>::Matrix positions(static_cast<Eigen::Index>(joints.size()),
                                                  static_cast<Eigen::Index>(columns.size()));
    for (std::size_t c = 0; c < columns.size(); ++c)
      for (std::size_t j = 0; j < joints.size(); ++j)
        positions(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(c)) =
            static_cast<robot_scalar<R>>(columns[c][j]);
    try {
      trajectories.emplace_back(chains, joints, times, positions,
                                detail::parse_interpolation(xml, node, set_interpolation),
                                detail::parse_boundary(xml, node, set_boundary));
    } catch (const ModelError& error) {
      xml.fail(node, error.what());
    }
  }
  if (trajectories.empty()) xml.fail(root, "a trajectory set needs at least one <joint-trajectory>");
  try {
    return TrajectorySet<R>(name, std::move(trajectories));
  } catch (const ModelError& error) {
    xml.fail(root, error.what());
  }
}

/// `set` as a trajectory-set file of `model` that read_trajectory_set() reads back: each trajectory
/// with its chains, joints, interpolation and boundary, way-points to nine significant digits.
template <class R>
std::string trajectory_set_xml(const RobotModel<R>& model, const TrajectorySet<R>& set) {
  // Nine significant digits, or all seventeen where nine would round a value past its limits
  // (a position clamped at a limit must read back inside it).
  auto number = [](double value, double lower = -HUGE_VAL, double upper = HUGE_VAL) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    const double back = std::strtod(text, nullptr);
    if (back < lower || back > upper) std::snprintf(text, sizeof text, "%.17g", value);
    return std::string(text);
  };
  pugi::xml_document document;
  pugi::xml_node root = document.append_child("trajectory-set");
  root.append_attribute("name").set_value(set.name().c_str());
  for (const auto& trajectory : set.trajectories()) {
    const std::string chains = model.chains.names(trajectory.chains());
    std::string joints;
    for (int joint : trajectory.joints())
      joints += (joints.empty() ? "" : " ") + model.joint_names[static_cast<std::size_t>(joint)];
    pugi::xml_node node = root.append_child("joint-trajectory");
    node.append_attribute("chains").set_value(chains.c_str());
    node.append_attribute("joints").set_value(joints.c_str());
    const Interpolation i = trajectory.interpolation();
    node.append_attribute("interpolation")
        .set_value(i == Interpolation::cubic     ? "cubic"
                   : i == Interpolation::quintic ? "quintic"
                                                 : "stop-at-waypoints");
    node.append_attribute("boundary").set_value(trajectory.boundary() == Boundary::periodic ? "periodic" : "rest");
    for (std::size_t c = 0; c < trajectory.times().size(); ++c) {
      std::string positions;
      for (Eigen::Index j = 0; j < trajectory.positions().rows(); ++j) {
        const int joint = trajectory.joints()[static_cast<std::size_t>(j)];
        positions +=
            (j ? " " : "") + number(static_cast<double>(trajectory.positions()(j, static_cast<Eigen::Index>(c))),
                                    static_cast<double>(model.lower(joint)), static_cast<double>(model.upper(joint)));
      }
      pugi::xml_node waypoint = node.append_child("waypoint");
      waypoint.append_attribute("time").set_value(number(trajectory.times()[c]).c_str());
      waypoint.append_attribute("positions").set_value(positions.c_str());
    }
  }
  std::ostringstream out;
  document.save(out, "  ");
  return out.str();
}

/// Writes trajectory_set_xml() to `path`; throws LoadError when the file cannot be written.
template <class R>
void save_trajectory_set(const RobotModel<R>& model, const TrajectorySet<R>& set, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << trajectory_set_xml(model, set);
  out.close();
  if (!out) throw LoadError(path, 0, "", "cannot write the trajectory set: check the folder exists and is writable");
}

}  // namespace taskmatrix::io
