#pragma once
/// \file posture_file.hpp
/// Reads per-robot posture files (`<posture name="wave-ready" chains="rightarm">`).

#include <taskmatrix/core/posture.hpp>
#include <taskmatrix/io/detail/xml_document.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace taskmatrix::io {

/// Reads a posture of `model`. The posture must set exactly the joints of its chains, each within
/// its limits. Throws LoadError with file, line and element. The file is read by
/// read_regular_file() (`limits`; `confinement`: the folders it must be in, ConfinementError).
template <class R>
Posture<R> read_posture(const RobotModel<R>& model, const std::string& path, const FileLimits& limits = {},
                        const Confinement& confinement = {}) {
  const detail::XmlDocument xml(path, limits, confinement);
  const pugi::xml_node root = xml.root("posture");
  xml.allow_attributes(root, {"name", "chains"});
  Posture<R> posture;
  posture.name = xml.name(root, "name");
  try {
    posture.chains = model.chains.set_of(xml.required(root, "chains"));
  } catch (const ModelError& error) {
    xml.fail(root, error.what());
  }
  posture.position = model.constant(0);
  std::vector<int> expected;
  posture.chains.for_each([&](ChainId id) {
    for (int joint : model.chains[id].joints) expected.push_back(joint);
  });
  for (const pugi::xml_node& node : xml.elements(root)) {
    if (std::string_view(node.name()) != "joint") xml.fail(node, "unknown element (allowed: joint)");
    xml.allow_attributes(node, {"name", "position"});
    xml.no_children(node);
    const std::string name = xml.name(node, "name");
    const auto index = model.find_joint(name);
    if (!index) xml.fail(node, "robot '" + model.name + "' has no joint '" + name + "'");
    if (std::find(expected.begin(), expected.end(), *index) == expected.end())
      xml.fail(node, "joint '" + name + "' is not in the posture's chains");
    if (std::find(posture.joints.begin(), posture.joints.end(), *index) != posture.joints.end())
      xml.fail(node, "joint '" + name + "' is set twice");
    const double value = xml.required_number(node, "position");
    if (value < model.lower(*index) || value > model.upper(*index))
      xml.fail(node, "joint '" + name + "' position " + std::to_string(value) + " is outside its limits [" +
                         std::to_string(model.lower(*index)) + ", " + std::to_string(model.upper(*index)) + "]");
    posture.joints.push_back(*index);
    posture.position(*index) = static_cast<robot_scalar<R>>(value);
  }
  for (int joint : expected)
    if (std::find(posture.joints.begin(), posture.joints.end(), joint) == posture.joints.end())
      xml.fail(root, "the posture's chains include joint '" + model.joint_names[static_cast<std::size_t>(joint)] +
                         "' but it is not set");
  return posture;
}

}  // namespace taskmatrix::io
