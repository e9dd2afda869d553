#pragma once
/// \file urdf.hpp
/// URDF import through urdfdom: a file becomes a RobotDescription (links parents-first, joints in
/// file order). Malformed files give a LoadError naming the file, the line and the problem. Files as
/// published load: a floating or planar root joint is the base, a continuous joint may have no
/// <limit>, and mesh file names (package://, relative) are resolved through a search path.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/robot_description.hpp>
#include <taskmatrix/core/robot_resources.hpp>
#include <taskmatrix/io/detail/xml_document.hpp>
#include <taskmatrix/io/limits.hpp>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace taskmatrix::io {

/// How read_urdf() treats what a URDF as published leaves open: where its meshes are, and the
/// limits a continuous joint without <limit> gets.
struct UrdfOptions {
  /// Folders searched for meshes after the URDF's own folder, in order. Each holds packages
  /// (`package://NAME/rest` is FOLDER/NAME/rest, or FOLDER/rest when FOLDER is itself named NAME),
  /// and relative file names are tried in it.
  std::vector<std::string> mesh_folders;
  /// Search the folders of the ROS_PACKAGE_PATH environment variable (':'-separated) last, the same way.
  bool use_ros_package_path = true;
  /// Velocity limit (rad/s) given to a joint whose URDF has no <limit> (a continuous joint).
  double default_velocity = 2.0;
  /// Effort limit (Nm) given to a joint whose URDF has no <limit> (a continuous joint).
  double default_effort = 100.0;
  /// What a collision mesh found nowhere does: refuse the file (the default: a LoadError at its
  /// <mesh> naming the link, the file and the places searched); leave that geometry out of
  /// collision checks; or take the link's collision from its visual geometry (every <visual>
  /// primitive, and every visual mesh that can be found, in place of the collision meshes that
  /// cannot; refused as by default when the link has no visual geometry that can be used). Each
  /// geometry left out or replaced is listed in RobotDescription::warnings. Never a silent skip.
  using MissingMesh = taskmatrix::MissingMesh;
  MissingMesh missing_meshes = MissingMesh::refuse;  ///< see MissingMesh
};

/// Where a mesh named by a URDF was found: `path` (absolute; empty when it was not found) and every
/// place looked at, in order.
struct MeshResolution {
  std::string path;                   ///< the absolute, normalised path found; empty when none exists
  std::vector<std::string> searched;  ///< the candidate paths tried, in order
};

/// Resolves mesh `filename` as the URDF at `urdf_path` names it: `file://` is dropped; an absolute
/// path is itself; `package://NAME/rest` is looked for in a folder NAME found walking up from the
/// URDF's folder (or that folder or an ancestor named NAME), then in `options.mesh_folders`, then in
/// ROS_PACKAGE_PATH; a relative name is tried in the URDF's folder, then in those folders.
inline MeshResolution resolve_mesh(const std::string& filename, const std::string& urdf_path,
                                   const UrdfOptions& options = {}) {
  namespace fs = std::filesystem;
  MeshResolution out;
  std::error_code ec;
  fs::path urdf_folder = fs::absolute(fs::path(urdf_path), ec).parent_path();
  std::vector<fs::path> folders;
  for (const auto& folder : options.mesh_folders) folders.emplace_back(folder);
  if (options.use_ros_package_path)
    if (const char* ros = std::getenv("ROS_PACKAGE_PATH"); ros && *ros) {
      std::string_view rest(ros);
      while (!rest.empty()) {
        const auto colon = rest.find(':');
        const std::string_view entry = rest.substr(0, colon);
        if (!entry.empty()) folders.emplace_back(std::string(entry));
        rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
      }
    }
  std::vector<fs::path> candidates;
  std::string_view name(filename);
  if (name.substr(0, 7) == "file://") name.remove_prefix(7);
  if (name.substr(0, 10) == "package://") {
    name.remove_prefix(10);
    const auto slash = name.find('/');
    const std::string package(name.substr(0, slash));
    const std::string rest(slash == std::string_view::npos ? std::string_view() : name.substr(slash + 1));
    if (!package.empty() && !rest.empty()) {
      const auto in_folder = [&](const fs::path& folder) {
        if (folder.filename() == package) candidates.push_back(folder / rest);
        candidates.push_back(folder / package / rest);
      };
      for (fs::path at = urdf_folder;; at = at.parent_path()) {
        in_folder(at);
        if (at.parent_path() == at || at.empty()) break;
      }
      for (const auto& folder : folders) in_folder(folder);
    }
  } else if (!name.empty() && name.front() == '/') {
    candidates.emplace_back(std::string(name));
  } else if (!name.empty()) {
    candidates.push_back(urdf_folder / std::string(name));
    for (const auto& folder : folders) candidates.push_back(folder / std::string(name));
  }
  for (const auto& candidate : candidates) {
    const fs::path normal = candidate.lexically_normal();
    out.searched.push_back(normal.string());
    if (fs::is_regular_file(normal, ec)) {
      out.path = fs::absolute(normal, ec).lexically_normal().string();
      return out;
    }
  }
  return out;
}

namespace detail {

/// Collects what urdfdom reports through console_bridge while it parses, so its reason reaches the
/// exception instead of only stderr. console_bridge has one global handler: a mutex serialises.
class UrdfdomMessages : public console_bridge::OutputHandler {
public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

inline std::mutex& urdfdom_mutex() {
  static std::mutex mutex;
  return mutex;
}

inline Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

inline Shape to_shape(const urdf::Geometry& geometry, const XmlDocument& xml, const std::string& link) {
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      return Shape::box(box.dim.x, box.dim.y, box.dim.z);
    }
    case urdf::Geometry::SPHERE:
      return Shape::sphere(static_cast<const urdf::Sphere&>(geometry).radius);
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      return Shape::cylinder(cylinder.radius, cylinder.length);
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      Shape shape;
      shape.kind = Shape::Kind::mesh;
      shape.mesh_file = mesh.filename;
      shape.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      return shape;
    }
  }
  throw LoadError(xml.file(), 0, "link", "link '" + link + "' has a collision geometry of unknown type");
}

// Refuses, before urdfdom sees them, joints that do not make a tree: a joint naming a link the
// robot does not have, a link that is the child of two joints, or joints that close a loop.
// urdfdom links parents to children with shared pointers, so a loop leaks what it made (and a loop
// beside a tree even loads); a second parent makes a link reachable twice; and urdfdom names no
// line. Linear in the joints: each link's way up is walked once.
inline void check_tree(const XmlDocument& xml, const pugi::xml_node& robot) {
  std::unordered_set<std::string_view> links;
  for (const auto& link : robot.children("link")) links.insert(link.attribute("name").value());
  std::map<std::string_view, std::pair<std::string_view, pugi::xml_node>> parent_of;  // child -> parent, joint
  for (const auto& joint : robot.children("joint")) {
    const auto parent = joint.child("parent").attribute("link");
    const auto child = joint.child("child").attribute("link");
    if (!parent || !child) continue;  // urdfdom says what is missing
    for (const auto& [role, link] : {std::make_pair("parent", parent), std::make_pair("child", child)})
      if (!links.count(link.value()))
        xml.fail(joint, "joint '" + excerpt(joint.attribute("name").value()) + "' names " + role + " link '" +
                            excerpt(link.value()) +
                            "', which is not a <link> of the robot: add it or correct the name");
    if (!parent_of.emplace(child.value(), std::make_pair(std::string_view(parent.value()), joint)).second)
      xml.fail(joint, "link '" + excerpt(child.value()) +
                          "' is the child of two joints: a URDF is a tree, each link has one parent");
  }
  // Each link has one parent at most, so each loop is a ring: walk up from every link, stopping at
  // a link an earlier walk reached; a walk that reaches itself has found a ring.
  std::unordered_map<std::string_view, std::size_t> reached;  // link -> the walk that reached it first
  std::string_view first;                                     // the first link (by name) on a loop
  std::size_t walk = 0;
  for (const auto& entry : parent_of) {
    ++walk;
    for (std::string_view at = entry.first;;) {
      const auto [it, fresh] = reached.emplace(at, walk);
      if (!fresh) {
        if (it->second == walk) {
          std::string_view on = at;
          do {
            if (first.empty() || on < first) first = on;
            on = parent_of.at(on).first;
          } while (on != at);
        }
        break;
      }
      const auto up = parent_of.find(at);
      if (up == parent_of.end()) break;
      at = up->second.first;
    }
  }
  if (!first.empty())
    xml.fail(parent_of.at(first).second,
             "the joints make a loop through link '" + excerpt(first) + "': a URDF is a tree");
}

// Refuses, before urdfdom reads them, inertial and limit values no robot has: a mass, a diagonal
// inertia, an effort or a velocity limit that is negative or not finite (NaN, inf, 1e400), an
// off-diagonal inertia or a position limit that is not finite. At the element, naming its link or
// joint. Text that is no number at all is left to urdfdom, which refuses it.
inline void check_values(const XmlDocument& xml, const pugi::xml_node& robot) {
  const auto check = [&](const pugi::xml_node& node, const char* attribute, const std::string& owner, bool signless) {
    const char* text = node.attribute(attribute).value();
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    if (end == text || (std::isfinite(value) && (!signless || value >= 0))) return;
    xml.fail(node, owner + ": " + node.name() + " " + attribute + " is '" + excerpt(text) + "': give a finite number" +
                       (signless ? " of 0 or more" : ""));
  };
  for (const auto& link : robot.children("link")) {
    const std::string owner = "link '" + excerpt(link.attribute("name").value()) + "'";
    const auto inertial = link.child("inertial");
    check(inertial.child("mass"), "value", owner, true);
    for (const char* moment : {"ixx", "iyy", "izz"}) check(inertial.child("inertia"), moment, owner, true);
    for (const char* product : {"ixy", "ixz", "iyz"}) check(inertial.child("inertia"), product, owner, false);
  }
  for (const auto& joint : robot.children("joint")) {
    const std::string owner = "joint '" + excerpt(joint.attribute("name").value()) + "'";
    for (const char* bound : {"lower", "upper"}) check(joint.child("limit"), bound, owner, false);
    for (const char* rate : {"effort", "velocity"}) check(joint.child("limit"), rate, owner, true);
  }
}

// Parses the text of `xml` with urdfdom, its complaints (through console_bridge) kept for the
// LoadError when it gives no model.
inline urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const XmlDocument& xml) {
  urdf::ModelInterfaceSharedPtr model;
  std::string messages;
  {
    std::lock_guard<std::mutex> lock(urdfdom_mutex());
    UrdfdomMessages capture;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&capture);
    try {
      model = urdf::parseURDF(xml.text());
    } catch (const std::exception& error) {
      capture.messages += error.what();
      model.reset();
    }
    console_bridge::useOutputHandler(previous);
    messages = capture.messages;
  }
  if (!model)
    throw LoadError(xml.file(), 0, "robot",
                    "urdfdom could not read the robot: " + (messages.empty() ? "no reason given" : messages));
  return model;
}

// The links of `model` into `description`, parents first: breadth-first from the root, children in
// file order (`joint_order`). Returns each link's index by name.
inline std::map<std::string, int> add_links(RobotDescription& description, const urdf::ModelInterface& model,
                                            const urdf::LinkConstSharedPtr& root,
                                            const std::unordered_map<std::string, std::size_t>& joint_order,
                                            const XmlDocument& xml) {
  const auto place = [&](const urdf::JointSharedPtr& joint) {
    const auto it = joint_order.find(joint->name);
    return it == joint_order.end() ? joint_order.size() : it->second;
  };
  std::vector<urdf::LinkConstSharedPtr> queue{root};
  std::map<std::string, int> link_index;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto& link = queue[head];
    LinkDescription out;
    out.name = link->name;
    if (link->inertial) {
      const Eigen::Isometry3d frame = to_isometry(link->inertial->origin);
      const auto& i = *link->inertial;
      Eigen::Matrix3d inertia;
      inertia << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
      out.inertial.mass = i.mass;
      out.inertial.com = frame.translation();
      out.inertial.inertia = frame.linear() * inertia * frame.linear().transpose();
      if (i.mass < 0 || !std::isfinite(i.mass))
        throw LoadError(xml.file(), 0, "inertial", "link '" + link->name + "' has a negative or non-finite mass");
    }
    for (const auto& collision : link->collision_array)
      if (collision && collision->geometry)
        out.collision.push_back({to_isometry(collision->origin), to_shape(*collision->geometry, xml, link->name)});
    link_index[link->name] = static_cast<int>(description.links.size());
    description.links.push_back(std::move(out));

    std::vector<urdf::JointSharedPtr> children = link->child_joints;
    std::sort(children.begin(), children.end(), [&](const auto& a, const auto& b) { return place(a) < place(b); });
    for (const auto& joint : children) {
      const auto child = model.getLink(joint->child_link_name);
      if (child) queue.push_back(child);
    }
  }
  return link_index;
}

// The description of `joint`, called `name` (at `line` of `path`), its links by `link_index`; `index` is its
// place among the actuated joints when it is not fixed.
// A joint without <limit> (continuous) gets `options`' velocity and effort limits, said in `warnings`.
inline JointDescription joint_description(const urdf::Joint& joint, const std::string& name, const std::string& path,
                                          int line, const std::map<std::string, int>& link_index, int index,
                                          const UrdfOptions& options, std::vector<std::string>& warnings) {
  JointDescription out;
  out.name = name;
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      out.type = JointType::revolute;
      break;
    case urdf::Joint::PRISMATIC:
      out.type = JointType::prismatic;
      break;
    case urdf::Joint::FIXED:
      out.type = JointType::fixed;
      break;
    case urdf::Joint::FLOATING:
    case urdf::Joint::PLANAR:
      throw LoadError(
          path, line, "joint",
          "joint '" + name +
              "' is floating or planar but is not the root joint: only a joint from the root link, a "
              "link with nothing else (no mass, geometry or other joint), can be the robot's base (its "
              "pose is the base pose); make this joint fixed, revolute or prismatic, or move it to the root");
    default:
      throw LoadError(path, line, "joint", "joint '" + name + "' has an unknown type");
  }
  out.parent_link = link_index.at(joint.parent_link_name);
  out.child_link = link_index.at(joint.child_link_name);
  out.origin = to_isometry(joint.parent_to_joint_origin_transform);
  if (out.type == JointType::fixed) return out;
  Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  if (!(axis.norm() > 1e-9)) throw LoadError(path, line, "axis", "joint '" + name + "' has a zero axis");
  out.axis = axis.normalized();
  if (joint.type == urdf::Joint::CONTINUOUS) {
    out.lower = -std::numeric_limits<double>::infinity();
    out.upper = std::numeric_limits<double>::infinity();
  } else if (!joint.limits) {
    throw LoadError(path, line, "limit", "joint '" + name + "' has no <limit>; give lower, upper, effort and velocity");
  } else {
    out.lower = joint.limits->lower;
    out.upper = joint.limits->upper;
  }
  if (joint.limits) {
    out.velocity = joint.limits->velocity;
    out.effort = joint.limits->effort;
  } else {
    out.velocity = options.default_velocity;
    out.effort = options.default_effort;
    warnings.push_back(path + ":" + std::to_string(line) + ": joint '" + excerpt(name) +
                       "' has no <limit>: no position limits (continuous); velocity limit defaulted to " +
                       std::to_string(options.default_velocity) + " rad/s, effort limit to " +
                       std::to_string(options.default_effort) + " Nm");
  }
  if (!(out.velocity > 0)) throw LoadError(path, line, "limit", "joint '" + name + "' needs a positive velocity limit");
  if (!(out.lower <= out.upper))
    throw LoadError(path, line, "limit", "joint '" + name + "' has lower limit above upper limit");
  out.index = index;
  return out;
}

// Resolves the URDF's `mimic` joints: each follower gets its leader (a mimic of a mimic composed
// to the first leader that follows nothing), its multiplier and offset, and a line in the
// warnings saying what follows what. A leader that is missing, fixed or the joint itself, a
// cycle, a multiplier of zero or a number that is not finite is refused at the joint's line.
inline void resolve_mimics(RobotDescription& description, const urdf::ModelInterface& model,
                           std::map<std::string, int>& joint_line, const std::string& path) {
  auto& joints = description.joints;
  struct Declared {
    int leader = -1;
    double multiplier = 1, offset = 0;
  };
  std::vector<Declared> declared(joints.size());
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const auto joint = model.getJoint(joints[j].name);
    if (!joint || !joint->mimic) continue;
    const std::string name = excerpt(joints[j].name), leader = excerpt(joint->mimic->joint_name);
    const int line = joint_line[joints[j].name];
    if (joints[j].type == JointType::fixed) {  // a fixed joint does not move: nothing to follow
      description.warnings.push_back(path + ":" + std::to_string(line) + ": joint '" + name +
                                     "' is fixed: its <mimic> of '" + leader + "' is ignored");
      continue;
    }
    const auto found = description.find_joint(joint->mimic->joint_name);
    if (!found)
      throw LoadError(
          path, line, "mimic",
          "joint '" + name + "' mimics '" + leader + "', which is not a joint of the robot; name an existing joint");
    if (*found == static_cast<int>(j))
      throw LoadError(path, line, "mimic", "joint '" + name + "' mimics itself; name another joint or drop <mimic>");
    if (joints[static_cast<std::size_t>(*found)].type == JointType::fixed)
      throw LoadError(
          path, line, "mimic",
          "joint '" + name + "' mimics '" + leader + "', a fixed joint: a mimic joint follows a moving one");
    const double multiplier = joint->mimic->multiplier, offset = joint->mimic->offset;
    if (!std::isfinite(multiplier) || !std::isfinite(offset) || multiplier == 0)
      throw LoadError(path, line, "mimic",
                      "joint '" + name +
                          "': <mimic> needs a finite, non-zero multiplier and a "
                          "finite offset (a joint that never moves is a fixed joint)");
    declared[j] = {*found, multiplier, offset};
  }
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (declared[j].leader < 0) continue;
    // Compose along the chain of leaders: q_j = m * q_leader + o, the leader's own rule folded in.
    double multiplier = declared[j].multiplier, offset = declared[j].offset;
    int leader = declared[j].leader;
    for (std::size_t hops = 0; declared[static_cast<std::size_t>(leader)].leader >= 0; ++hops) {
      if (hops > joints.size())
        throw LoadError(path, joint_line[joints[j].name], "mimic",
                        "joint '" + excerpt(joints[j].name) +
                            "' is in a cycle of mimic joints (each follows the next): one of them must be a leader "
                            "that follows nothing");
      const Declared& next = declared[static_cast<std::size_t>(leader)];
      offset += multiplier * next.offset;
      multiplier *= next.multiplier;
      leader = next.leader;
    }
    auto& joint = joints[j];
    joint.mimic_joint = leader;
    joint.mimic_index = joints[static_cast<std::size_t>(leader)].index;
    joint.mimic_multiplier = multiplier;
    joint.mimic_offset = offset;
    const auto& lead = joints[static_cast<std::size_t>(leader)];
    std::string said = path + ":" + std::to_string(joint_line[joint.name]) + ": joint '" + excerpt(joint.name) +
                       "' follows '" + excerpt(lead.name) + "' (mimic: " + std::to_string(multiplier) + " x leader + " +
                       std::to_string(offset) +
                       "): it keeps its place in the joint vector, is set from its leader everywhere, and is in no "
                       "chain";
    // Where the leader's range takes it beyond its own limits, the follower stops at them.
    if (std::isfinite(lead.lower) && std::isfinite(lead.upper)) {
      const double a = multiplier * lead.lower + offset, b = multiplier * lead.upper + offset;
      if (std::min(a, b) < joint.lower - 1e-9 || std::max(a, b) > joint.upper + 1e-9)
        said += "; the leader's range takes it to [" + std::to_string(std::min(a, b)) + ", " +
                std::to_string(std::max(a, b)) + "], beyond its own limits, where it stops";
    }
    description.warnings.push_back(std::move(said));
  }
}

// Resolves every collision mesh of `description` (resolve_mesh()) into Shape::mesh_path; the first
// that cannot be found is refused at its <mesh>, naming the link, the file and the places searched,
// unless `options.missing_meshes` leaves it out or puts the link's visual geometry (from `model`)
// in its place.
inline void resolve_meshes(RobotDescription& description, const urdf::ModelInterface& model, const XmlDocument& xml,
                           const pugi::xml_node& robot, const UrdfOptions& options) {
  for (auto& link : description.links) {
    bool from_visual = false;  // this link's collision already took its visual geometry
    for (std::size_t g = 0; g < link.collision.size();) {
      auto& geometry = link.collision[g];
      if (geometry.shape.kind != Shape::Kind::mesh) {
        ++g;
        continue;
      }
      MeshResolution found = resolve_mesh(geometry.shape.mesh_file, description.source, options);
      if (!found.path.empty()) {
        geometry.shape.mesh_path = std::move(found.path);
        ++g;
        continue;
      }
      const std::string searched =
          found.searched.empty() ? std::string("nowhere (the name gives no file)") : listed(found.searched);
      pugi::xml_node at = robot;  // the <mesh> element, for its line
      for (const auto& node : robot.children("link"))
        if (link.name == node.attribute("name").value())
          for (const auto& collision : node.children("collision"))
            if (const auto mesh = collision.child("geometry").child("mesh");
                mesh && geometry.shape.mesh_file == mesh.attribute("filename").value()) {
              at = mesh;
              break;
            }
      if (options.missing_meshes == UrdfOptions::MissingMesh::leave_out) {
        description.warnings.push_back(description.source + ":" + std::to_string(xml.line_of(at)) + ": link '" +
                                       excerpt(link.name) + "': collision mesh '" + excerpt(geometry.shape.mesh_file) +
                                       "' was not found (searched " + searched +
                                       "); left out of collision checks (UrdfOptions::missing_meshes)");
        link.collision.erase(link.collision.begin() + static_cast<std::ptrdiff_t>(g));
        continue;
      }
      std::string visual_note;
      if (options.missing_meshes == UrdfOptions::MissingMesh::visual) {
        const std::string said = description.source + ":" + std::to_string(xml.line_of(at)) + ": link '" +
                                 excerpt(link.name) + "': collision mesh '" + excerpt(geometry.shape.mesh_file) +
                                 "' was not found (searched " + searched + "); ";
        if (from_visual) {  // the link's visual geometry is in its collision already
          description.warnings.push_back(said + "its visual geometry stands in for it (UrdfOptions::missing_meshes)");
          link.collision.erase(link.collision.begin() + static_cast<std::ptrdiff_t>(g));
          continue;
        }
        std::vector<CollisionGeometry> visuals;
        const auto source = model.getLink(link.name);
        for (const auto& visual : source ? source->visual_array : std::vector<urdf::VisualSharedPtr>{}) {
          if (!visual || !visual->geometry) continue;
          CollisionGeometry shape{to_isometry(visual->origin), to_shape(*visual->geometry, xml, link.name)};
          if (shape.shape.kind == Shape::Kind::mesh) {
            MeshResolution mesh = resolve_mesh(shape.shape.mesh_file, description.source, options);
            if (mesh.path.empty()) continue;
            shape.shape.mesh_path = std::move(mesh.path);
          }
          visuals.push_back(std::move(shape));
        }
        if (!visuals.empty()) {
          description.warnings.push_back(said + "its collision is taken from its " + std::to_string(visuals.size()) +
                                         " visual shape(s) instead (UrdfOptions::missing_meshes)");
          link.collision.erase(link.collision.begin() + static_cast<std::ptrdiff_t>(g));
          link.collision.insert(link.collision.begin() + static_cast<std::ptrdiff_t>(g), visuals.begin(),
                                visuals.end());
          g += visuals.size();
          from_visual = true;
          continue;
        }
        visual_note = "; it has no visual geometry that can stand in for it either";
      }
      xml.fail(at, "link '" + excerpt(link.name) + "': collision mesh '" + excerpt(geometry.shape.mesh_file) +
                       "' was not found; searched " + searched + visual_note +
                       ": put the file there, or give its folder in UrdfOptions::mesh_folders or ROS_PACKAGE_PATH, "
                       "or leave it out with UrdfOptions::missing_meshes = leave_out");
    }
  }
}

}  // namespace detail

/// Reads a URDF file into a RobotDescription. A `floating` or `planar` joint from the root link (a
/// link with nothing else, such as `world`) is the robot's base: that link and joint are left out,
/// the joint's child is the root link, placed by the base pose, and `base_joint` names the joint; a
/// floating or planar joint anywhere else is refused. Continuous joints become revolute joints
/// without position limits; one without <limit> gets `options`' velocity and effort limits. Every
/// collision mesh is resolved (resolve_mesh(), its absolute path in Shape::mesh_path); one that
/// cannot be found is refused, naming the link, the file and the places searched. What was assumed
/// is in `warnings`. Every non-fixed joint gets `index` in file order. The file is read by
/// read_regular_file() (a regular file, at most `limits.max_bytes`).
inline RobotDescription read_urdf(const std::string& path, const FileLimits& limits = {},
                                  const UrdfOptions& options = {}) {
  const detail::XmlDocument xml(path, limits);  // well-formedness, with a line number when it is not
  const pugi::xml_node robot = xml.root("robot");
  detail::check_depth(xml);  // urdfdom's XML parser recurses once a level
  detail::check_tree(xml, robot);
  detail::check_values(xml, robot);
  const urdf::ModelInterfaceSharedPtr model = detail::parse_with_urdfdom(xml);

  // urdfdom keeps joints in a name-ordered map; the file order comes from the XML itself.
  std::vector<std::string> joint_order;
  std::unordered_map<std::string, std::size_t> joint_place;  // name -> its place in joint_order
  std::map<std::string, int> joint_line;
  for (const auto& joint : robot.children("joint")) {
    joint_order.emplace_back(joint.attribute("name").value());
    joint_place.emplace(joint_order.back(), joint_order.size() - 1);
    joint_line[joint_order.back()] = xml.line_of(joint);
  }

  RobotDescription description;
  description.name = model->getName();
  description.source = path;
  urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw LoadError(path, xml.line_of(robot), "robot", "the robot has no root link");
  // A floating or planar joint from a root link with nothing else is the base: its child is the root.
  if (root->child_joints.size() == 1 && (root->child_joints.front()->type == urdf::Joint::FLOATING ||
                                         root->child_joints.front()->type == urdf::Joint::PLANAR)) {
    const urdf::Joint& joint = *root->child_joints.front();
    if (!root->inertial && root->collision_array.empty() && root->visual_array.empty()) {
      description.base_joint = joint.name;
      const bool moved =
          (detail::to_isometry(joint.parent_to_joint_origin_transform).matrix() - Eigen::Matrix4d::Identity())
              .cwiseAbs()
              .maxCoeff() > 0;
      description.warnings.push_back(path + ":" + std::to_string(joint_line[joint.name]) + ": " +
                                     (joint.type == urdf::Joint::FLOATING ? "floating" : "planar") + " root joint '" +
                                     excerpt(joint.name) + "' is the robot's base: link '" + excerpt(root->name) +
                                     "' is left out and link '" + excerpt(joint.child_link_name) +
                                     "' is the root, placed by the base pose (x, y, yaw in the state, height " +
                                     "from the chain map)" + (moved ? "; the joint's <origin> is not used" : ""));
      root = model->getLink(joint.child_link_name);
    } else {
      throw LoadError(path, joint_line[joint.name], "joint",
                      "root joint '" + excerpt(joint.name) + "' is floating or planar, but its parent link '" +
                          excerpt(root->name) +
                          "' has mass or geometry: the base's parent must be a link with nothing else; empty it "
                          "(<link name=\"world\"/>) or make the joint fixed");
    }
  }
  const std::map<std::string, int> link_index = detail::add_links(description, *model, root, joint_place, xml);

  // Joints, in file order.
  for (const auto& name : joint_order) {
    const auto joint = model->getJoint(name);
    if (!joint || name == description.base_joint) continue;
    JointDescription out = detail::joint_description(*joint, name, path, joint_line[name], link_index,
                                                     description.actuated_joint_count(), options, description.warnings);
    description.links[static_cast<std::size_t>(out.child_link)].parent_joint =
        static_cast<int>(description.joints.size());
    description.joints.push_back(std::move(out));
  }
  for (std::size_t l = 1; l < description.links.size(); ++l)
    if (description.links[l].parent_joint < 0)
      throw LoadError(path, 0, "link", "link '" + description.links[l].name + "' is not attached to the tree");
  detail::resolve_mimics(description, *model, joint_line, path);
  detail::resolve_meshes(description, *model, xml, robot, options);
  return description;
}

}  // namespace taskmatrix::io
