#pragma once
/// \file robot_loader.hpp
/// Loads a RobotModel<R> from a URDF and the chain map beside it, checked against the traits.
///
/// The chain map (`<robot>.chains.xml`) says what URDF cannot: which joints form which chain, the
/// abstract chains, the mirror pairs, the planar base and acceleration limits. Its format is in
/// docs/file-formats.md.

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/robot_resources.hpp>
#include <taskmatrix/io/detail/xml_document.hpp>
#include <taskmatrix/io/urdf.hpp>

#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace taskmatrix::io {

namespace detail {

inline std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

inline std::string join_path(const std::string& directory, const std::string& file) {
  if (!file.empty() && file.front() == '/') return file;
  return directory + "/" + file;
}

template <class R>
using resources_member = decltype(RobotResources(R::resources()));

/// Fills the joint vector order: the traits' order for a fixed-dof robot, file order otherwise.
template <class R>
void order_joints(RobotModel<R>& model, const std::string& urdf_path) {
  auto& joints = model.description.joints;
  const int actuated = model.description.actuated_joint_count();
  std::vector<std::string> names;
  if constexpr (has_fixed_dof<R>) {
    for (auto name : R::joint_names) names.emplace_back(name);
    std::string missing;
    for (const auto& name : names) {
      const auto j = model.description.find_joint(name);
      if (!j || joints[static_cast<std::size_t>(*j)].type == JointType::fixed) missing += " " + name;
    }
    if (!missing.empty() || actuated != robot_dof<R>)
      throw LoadError(urdf_path, 0, "robot",
                      "the traits of '" + std::string(R::name) + "' fix " + std::to_string(robot_dof<R>) +
                          " joints but the file has " + std::to_string(actuated) + " actuated joints" +
                          (missing.empty() ? std::string() : "; missing or fixed:" + missing));
  } else {
    names.resize(static_cast<std::size_t>(actuated));
    for (const auto& joint : joints)
      if (joint.index >= 0) names[static_cast<std::size_t>(joint.index)] = joint.name;
  }
  const int n = static_cast<int>(names.size());
  model.joint_names = names;
  model.joint_of_index.assign(static_cast<std::size_t>(n), -1);
  model.lower = model.constant(0);
  model.upper = model.constant(0);
  model.max_velocity = model.constant(0);
  model.max_effort = model.constant(0);
  model.max_acceleration = model.constant(0);
  for (int i = 0; i < n; ++i) {
    const int j = *model.description.find_joint(names[static_cast<std::size_t>(i)]);
    auto& joint = joints[static_cast<std::size_t>(j)];
    joint.index = i;
    model.joint_of_index[static_cast<std::size_t>(i)] = j;
    using scalar = robot_scalar<R>;
    model.lower(i) = static_cast<scalar>(joint.lower);
    model.upper(i) = static_cast<scalar>(joint.upper);
    model.max_velocity(i) = static_cast<scalar>(joint.velocity);
    model.max_effort(i) = static_cast<scalar>(joint.effort);
  }
  for (auto& joint : joints)  // the leaders' places in the vector, now final
    if (joint.mimic_joint >= 0) joint.mimic_index = joints[static_cast<std::size_t>(joint.mimic_joint)].index;
  model.collect_mimics();
  model.mirror = MirrorMap(n);
}

template <class R>
std::vector<int> joint_list(const RobotModel<R>& model, const XmlDocument& xml, const pugi::xml_node& node,
                            const std::string& text) {
  std::vector<int> joints;
  ChainTable::for_each_word(text, [&](std::string_view word) {
    const auto index = model.find_joint(word);
    if (!index) xml.fail(node, "unknown joint '" + std::string(word) + "' (not an actuated joint of the URDF)");
    const auto& joint =
        model.description.joints[static_cast<std::size_t>(model.joint_of_index[static_cast<std::size_t>(*index)])];
    if (joint.follows())
      xml.fail(node, "joint '" + std::string(word) + "' mimics '" +
                         model.description.joints[static_cast<std::size_t>(joint.mimic_joint)].name +
                         "' (URDF <mimic>): it moves with its leader and no task drives it; leave it out of the list "
                         "(its leader moves it)");
    joints.push_back(*index);
  });
  return joints;
}

// The one `<base root-link= height= ...>`.
template <class R>
void read_base(RobotModel<R>& model, const XmlDocument& xml, const pugi::xml_node& node) {
  xml.allow_attributes(node, {"root-link", "height", "max-linear-velocity", "max-angular-velocity",
                              "max-linear-acceleration", "max-angular-acceleration"});
  model.base.root_link = xml.required(node, "root-link");
  if (model.base.root_link != model.description.links.front().name)
    xml.fail(node, "root-link '" + model.base.root_link + "' is not the URDF's root link '" +
                       model.description.links.front().name + "'");
  model.base.height = xml.required_number(node, "height");
  model.base.max_linear_velocity = xml.number(node, "max-linear-velocity", 0);
  model.base.max_angular_velocity = xml.number(node, "max-angular-velocity", 0);
  if (model.base.max_linear_velocity < 0 || model.base.max_angular_velocity < 0)
    xml.fail(node, "base velocity limits must not be negative");
  constexpr double unbounded = std::numeric_limits<double>::infinity();
  model.base.max_linear_acceleration = xml.number(node, "max-linear-acceleration", unbounded);
  model.base.max_angular_acceleration = xml.number(node, "max-angular-acceleration", unbounded);
  if (!(model.base.max_linear_acceleration > 0) || !(model.base.max_angular_acceleration > 0))
    xml.fail(node, "base acceleration limits must be positive (leave them out for none)");
}

// One `<hand chain= palm-link= open= closed=>`: positions for each of the chain's joints, in its
// order, within its limits.
template <class R>
void read_hand(RobotModel<R>& model, const XmlDocument& xml, const pugi::xml_node& node) {
  HandSpec hand;
  const std::string name = xml.required(node, "chain");
  const auto chain = model.chains.find(name);
  if (!chain || model.chains[*chain].joints.empty())
    xml.fail(node, "chain '" + name + "' is not a specific chain with joints (a <hand> describes one hand chain)");
  if (model.hand_of(*chain)) xml.fail(node, "chain '" + name + "' has a <hand> already");
  hand.chain = *chain;
  const std::string palm = xml.required(node, "palm-link");
  const auto link = model.description.find_link(palm);
  if (!link) xml.fail(node, "unknown palm-link '" + palm + "'");
  hand.palm_link = *link;
  const auto& joints = model.chains[*chain].joints;
  for (const char* attribute : {"open", "closed"}) {
    std::vector<double>& positions = std::string_view(attribute) == "open" ? hand.open : hand.closed;
    const std::string text = xml.required(node, attribute);
    ChainTable::for_each_word(text, [&](std::string_view word) {
      positions.push_back(xml.parse_number(node, attribute, std::string(word)));
    });
    if (positions.size() != joints.size())
      xml.fail(node, std::string(attribute) + " has " + std::to_string(positions.size()) + " positions; chain '" +
                         name + "' has " + std::to_string(joints.size()) + " joints: give one for each, in its order");
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const int j = joints[i];
      const double lower = static_cast<double>(model.lower(j)), upper = static_cast<double>(model.upper(j));
      if (!(positions[i] >= lower - 1e-9 && positions[i] <= upper + 1e-9))
        xml.fail(node, std::string(attribute) + " puts joint '" + model.joint_names[static_cast<std::size_t>(j)] +
                           "' at " + std::to_string(positions[i]) + ", outside its limits [" + std::to_string(lower) +
                           ", " + std::to_string(upper) + "]");
    }
  }
  model.hands.push_back(std::move(hand));
}

template <class R>
void read_chain_map(RobotModel<R>& model, const XmlDocument& xml) {
  const pugi::xml_node root = xml.root("chain-map");
  xml.allow_attributes(root, {"robot", "urdf"});
  bool have_base = false, have_acceleration = false, have_collision = false;
  std::vector<std::pair<std::string, std::vector<std::string>>> abstract;
  std::vector<pugi::xml_node> abstract_nodes, hand_nodes;
  for (const pugi::xml_node& node : root.children()) {
    if (node.type() != pugi::node_element) continue;
    const std::string_view element = node.name();
    if (element == "base") {
      if (have_base) xml.fail(node, "a chain map has one <base>");
      have_base = true;
      read_base(model, xml, node);
    } else if (element == "collision") {
      xml.allow_attributes(node, {"meshes"});
      if (have_collision) xml.fail(node, "a chain map has one <collision>");
      have_collision = true;
      const std::string meshes = node.attribute("meshes").value();
      if (meshes == "convex")
        model.mesh_collision = MeshCollision::convex;
      else if (meshes == "triangles")
        model.mesh_collision = MeshCollision::triangles;
      else
        xml.fail(node, "meshes='" + meshes + "': write meshes=\"convex\" (convex hulls) or meshes=\"triangles\"");
    } else if (element == "acceleration-limits") {
      xml.allow_attributes(node, {"default"});
      have_acceleration = true;
      const double value = xml.required_number(node, "default");
      if (!(value > 0)) xml.fail(node, "the default acceleration limit must be positive");
      for (int i = 0; i < model.dof(); ++i)
        if (!(model.max_acceleration(i) > 0)) model.max_acceleration(i) = static_cast<robot_scalar<R>>(value);
    } else if (element == "acceleration-limit") {
      xml.allow_attributes(node, {"joint", "value"});
      const std::string joint = xml.required(node, "joint");
      const auto index = model.find_joint(joint);
      if (!index) xml.fail(node, "unknown joint '" + joint + "'");
      const double value = xml.required_number(node, "value");
      if (!(value > 0)) xml.fail(node, "an acceleration limit must be positive");
      model.max_acceleration(*index) = static_cast<robot_scalar<R>>(value);
    } else if (element == "chain") {
      xml.allow_attributes(node, {"name", "role", "side", "joints", "base", "tip-link"});
      ChainInfo chain;
      chain.name = xml.name(node, "name");
      chain.role = node.attribute("role").value();
      const std::string side = node.attribute("side").value();
      if (side == "left")
        chain.side = Side::left;
      else if (side == "right")
        chain.side = Side::right;
      else if (!side.empty())
        xml.fail(node, "side must be 'left' or 'right', not '" + side + "'");
      chain.base = node.attribute("base").as_bool(false);
      if (!chain.base) {
        chain.joints = joint_list(model, xml, node, xml.required(node, "joints"));
        if (chain.joints.empty()) xml.fail(node, "a chain needs at least one joint (or base=\"true\")");
      } else if (node.attribute("joints")) {
        xml.fail(node, "the base chain has no joints: drop the 'joints' attribute");
      }
      chain.tip_link = node.attribute("tip-link").value();
      if (!chain.tip_link.empty() && !model.description.find_link(chain.tip_link))
        xml.fail(node, "unknown tip-link '" + chain.tip_link + "'");
      try {
        model.chains.add(std::move(chain));
      } catch (const ModelError& error) {
        xml.fail(node, error.what());
      }
    } else if (element == "abstract") {
      xml.allow_attributes(node, {"name", "of"});
      std::vector<std::string> candidates;
      const std::string of = xml.required(node, "of");
      ChainTable::for_each_word(of, [&](std::string_view word) { candidates.emplace_back(word); });
      abstract.emplace_back(xml.name(node, "name"), std::move(candidates));
      abstract_nodes.push_back(node);
    } else if (element == "mirror") {
      xml.allow_attributes(node, {"left", "right", "sign", "offset"});
      const auto left = model.find_joint(xml.required(node, "left"));
      const auto right = model.find_joint(xml.required(node, "right"));
      if (!left || !right) xml.fail(node, "unknown joint in mirror pair");
      try {
        model.mirror.add_pair(*right, *left, xml.required_number(node, "sign"), xml.number(node, "offset", 0));
      } catch (const ModelError& error) {
        xml.fail(node, error.what());
      }
    } else if (element == "hand") {
      xml.allow_attributes(node, {"chain", "palm-link", "open", "closed"});
      hand_nodes.push_back(node);  // read once every chain is known
    } else {
      xml.fail(node,
               "unknown element (allowed: base, acceleration-limits, acceleration-limit, collision, chain, abstract, "
               "mirror, hand)");
    }
  }
  // Abstract chains name specific chains, which may come later in the file.
  for (std::size_t i = 0; i < abstract.size(); ++i) {
    for (const auto& candidate : abstract[i].second)
      if (!model.chains.find(candidate)) xml.fail(abstract_nodes[i], "unknown chain '" + candidate + "'");
    try {
      model.chains.add_abstract(abstract[i].first, abstract[i].second);
    } catch (const ModelError& error) {
      xml.fail(abstract_nodes[i], error.what());
    }
  }
  for (const pugi::xml_node& node : hand_nodes) read_hand(model, xml, node);
  if (!have_base) xml.fail(root, "missing <base root-link=... height=...>");
  if (!have_acceleration)
    xml.fail(root, "missing <acceleration-limits default=\"...\"/>: URDF has no acceleration limits");
}

}  // namespace detail

/// Loads robot `R` from `urdf_path` and `chain_map_path`, the URDF read with `options` (where its
/// meshes are searched, defaults for missing limits; what was assumed is in
/// `model.description.warnings`). Throws LoadError naming the file, line and element of the first
/// problem; on success the model has passed validate().
template <class R>
RobotModel<R> load_robot_model(const std::string& urdf_path, const std::string& chain_map_path,
                               const UrdfOptions& options) {
  RobotModel<R> model;
  model.description = read_urdf(urdf_path, FileLimits{}, options);
  model.name = model.description.name;
  detail::order_joints(model, urdf_path);
  const detail::XmlDocument xml(chain_map_path);
  detail::read_chain_map(model, xml);
  try {
    model.validate();
  } catch (const ModelError& error) {
    throw LoadError(chain_map_path, 0, "chain-map", error.what());
  }
  return model;
}

/// Loads robot `R` from `urdf_path` and `chain_map_path` with the default UrdfOptions (meshes
/// searched beside the URDF and in ROS_PACKAGE_PATH).
template <class R>
RobotModel<R> load_robot_model(const std::string& urdf_path, const std::string& chain_map_path) {
  return load_robot_model<R>(urdf_path, chain_map_path, UrdfOptions{});
}

/// Loads robot `R` from a chain map whose `urdf` attribute names the URDF (relative to the map).
template <class R>
RobotModel<R> load_robot_model(const std::string& chain_map_path) {
  const detail::XmlDocument xml(chain_map_path);
  const std::string urdf = xml.required(xml.root("chain-map"), "urdf");
  return load_robot_model<R>(detail::join_path(detail::directory_of(chain_map_path), urdf), chain_map_path);
}

/// Loads robot `R` from its resources: `resources.chain_map` (required), the URDF it names (or
/// `resources.urdf` when set), meshes also looked for in `resources.package_paths`, a collision
/// mesh found nowhere treated as `resources.missing_meshes` says (default: refused). Throws
/// LoadError naming the file, line and element of the first problem, or the missing field.
template <class R>
RobotModel<R> load_robot_model(const RobotResources& resources) {
  if (resources.chain_map.empty())
    throw LoadError(resources.folder, 0, "",
                    "the robot resources name no chain map: set RobotResources::chain_map (or use "
                    "RobotResources::in_folder(folder, name) for the conventional layout)");
  UrdfOptions options;
  options.mesh_folders = resources.package_paths;
  options.missing_meshes = resources.missing_meshes;
  if (!resources.urdf.empty()) return load_robot_model<R>(resources.urdf, resources.chain_map, options);
  const detail::XmlDocument xml(resources.chain_map);
  const std::string urdf = xml.required(xml.root("chain-map"), "urdf");
  return load_robot_model<R>(detail::join_path(detail::directory_of(resources.chain_map), urdf), resources.chain_map,
                             options);
}

/// The folder holding the robots the install ships (installed_robots_directory()); throws
/// LoadError when none is known.
inline std::string robots_directory() {
  std::string folder = installed_robots_directory();
  if (folder.empty())
    throw LoadError("", 0, "", "no robots folder: set TASKMATRIX_ROBOTS_DIR or link TaskMatrix::robots");
  return folder;
}

/// Loads a robot whose traits say where its files are: `static taskmatrix::RobotResources
/// resources() { return taskmatrix::RobotResources::in_folder("/path/to/myrobot", "myrobot"); }`
/// (the project's robots return installed_robot("humanoid26")). Without it, give the resources:
/// load_robot_model<R>(resources).
template <class R>
RobotModel<R> load_robot_model() {
  if constexpr (!taskmatrix::detail::is_detected<R, detail::resources_member>::value) {
    static_assert(taskmatrix::detail::dependent_false<R>,
                  "TASKMATRIX_ROBOT_TRAITS_MISSING_RESOURCES: to load a robot without naming its files, its "
                  "traits must say where they are; write `static taskmatrix::RobotResources resources() { return "
                  "taskmatrix::RobotResources::in_folder(\"/path/to/myrobot\", \"myrobot\"); }` or call "
                  "load_robot_model<R>(resources)");
    return RobotModel<R>{};
  } else {
    return load_robot_model<R>(RobotResources(R::resources()));
  }
}

}  // namespace taskmatrix::io
