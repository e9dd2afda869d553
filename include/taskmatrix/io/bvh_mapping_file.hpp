#pragma once
/// \file bvh_mapping_file.hpp
/// Reads BVH mapping files (docs/motion-capture.md): which BVH joint drives which robot joints,
/// about which axes, with what offsets, and how the clip becomes a trajectory set. And
/// retarget_bvh_file(), which reads a capture and its mapping and retargets one onto the other.

#include <taskmatrix/io/bvh_file.hpp>
#include <taskmatrix/io/trajectory_set_file.hpp>
#include <taskmatrix/motion/retarget.hpp>

#include <string>
#include <vector>

namespace taskmatrix::io {

/// Reads a mapping of `model` from `path` (read_regular_file(): within `limits`, inside
/// `confinement`). The root `<bvh-mapping name chains [interpolation boundary every
/// out-of-limits]>` holds `<map bvh joints axes [offsets]>` elements (one to three robot joints per
/// BVH joint; axes `x`, `-y`, ...; offsets in radians) and `<hold joint position>` elements; every
/// joint of the chains is mapped or held, once. Throws LoadError with file, line and element.
template <class R>
BvhMapping<R> read_bvh_mapping(const RobotModel<R>& model, const std::string& path, const FileLimits& limits = {},
                               const Confinement& confinement = {}) {
  const detail::XmlDocument xml(path, limits, confinement);
  const pugi::xml_node root = xml.root("bvh-mapping");
  xml.allow_attributes(root, {"name", "chains", "interpolation", "boundary", "every", "out-of-limits"});
  BvhMapping<R> mapping;
  mapping.file = path;
  mapping.line = xml.line_of(root);
  mapping.name = xml.name(root, "name");
  try {
    mapping.chains = model.chains.set_of(xml.required(root, "chains"));
  } catch (const ModelError& error) {
    xml.fail(root, error.what());
  }
  mapping.interpolation = detail::parse_interpolation(xml, root, Interpolation::cubic);
  mapping.boundary = detail::parse_boundary(xml, root, Boundary::rest);
  const double every = xml.number(root, "every", 1);
  if (every < 1 || every > 1e6 || every != std::floor(every))
    xml.fail(root, "every must be a whole number from 1 (every frame) to 1000000");
  mapping.every = static_cast<int>(every);
  const std::string limits_text = root.attribute("out-of-limits").value();
  if (limits_text == "refuse")
    mapping.out_of_limits = OutOfLimits::refuse;
  else if (!limits_text.empty() && limits_text != "clamp")
    xml.fail(root, "out-of-limits must be 'clamp' or 'refuse', not '" + limits_text + "'");
  auto joint_of = [&](const pugi::xml_node& node, std::string_view word) {
    const auto index = model.find_joint(word);
    if (!index) xml.fail(node, "robot '" + model.name + "' has no joint '" + std::string(word) + "'");
    return *index;
  };
  for (const pugi::xml_node& node : xml.elements(root)) {
    const std::string_view kind = node.name();
    xml.no_children(node);
    if (kind == "hold") {
      xml.allow_attributes(node, {"joint", "position"});
      mapping.holds.emplace_back(joint_of(node, xml.required(node, "joint")), xml.required_number(node, "position"));
      continue;
    }
    if (kind != "map") xml.fail(node, "unknown element (allowed: map, hold)");
    xml.allow_attributes(node, {"bvh", "joints", "axes", "offsets"});
    BvhJointMap map;
    map.line = xml.line_of(node);
    map.bvh = xml.required(node, "bvh");
    ChainTable::for_each_word(xml.required(node, "joints"), [&](std::string_view word) {
      if (map.joints.size() == 3) xml.fail(node, "a map drives one to three robot joints");
      map.joints.push_back(joint_of(node, word));
    });
    ChainTable::for_each_word(xml.required(node, "axes"), [&](std::string_view word) {
      const bool negative = !word.empty() && word.front() == '-';
      const std::string_view axis = negative ? word.substr(1) : word;
      if (axis != "x" && axis != "y" && axis != "z")
        xml.fail(node, "axes are x, y or z of the BVH joint's frame, '-' in front to reverse one; not '" +
                           std::string(word) + "'");
      if (map.axes.size() == 3) xml.fail(node, "more axes than joints");
      map.axes.push_back(axis[0] - 'x');
      map.signs.push_back(negative ? -1.0 : 1.0);
    });
    if (map.axes.size() != map.joints.size())
      xml.fail(node, "give one axis per joint: " + std::to_string(map.joints.size()) + " joints, " +
                         std::to_string(map.axes.size()) + " axes");
    if (node.attribute("offsets")) {
      ChainTable::for_each_word(node.attribute("offsets").value(), [&](std::string_view word) {
        if (map.offsets.size() == map.joints.size()) xml.fail(node, "more offsets than joints");
        const std::string text(word);
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end != text.c_str() + text.size() || !std::isfinite(value) || std::abs(value) > 100)
          xml.fail(node, "offsets are numbers of radians (at most 100 in size), not '" + excerpt(text) + "'");
        map.offsets.push_back(value);
      });
      if (map.offsets.size() != map.joints.size()) xml.fail(node, "give one offset per joint (radians)");
    } else {
      map.offsets.assign(map.joints.size(), 0.0);
    }
    mapping.maps.push_back(std::move(map));
  }
  int line = 0;
  const std::string problem = taskmatrix::detail::mapping_problem(model, mapping, line);
  if (!problem.empty()) taskmatrix::detail::retarget_fail(mapping, line, problem);
  return mapping;
}

/// Reads the capture `bvh_path` and the mapping `mapping_path` and retargets one onto the other
/// (retarget_bvh(); joints outside the mapping held at `context`). Both files are read with
/// `limits` and `confinement`.
template <class R>
RetargetResult<R> retarget_bvh_file(const RobotModel<R>& model, const std::string& bvh_path,
                                    const std::string& mapping_path, const JointVector<R>& context,
                                    const InverseDynamicsFunction<R>& inverse_dynamics = nullptr,
                                    const FileLimits& limits = {}, const Confinement& confinement = {}) {
  const BvhMapping<R> mapping = read_bvh_mapping(model, mapping_path, limits, confinement);
  const BvhMotion clip = read_bvh(bvh_path, limits, confinement);
  return retarget_bvh(model, clip, mapping, context, inverse_dynamics);
}

}  // namespace taskmatrix::io
