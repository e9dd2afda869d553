#pragma once
/// \file urdf.hpp
/// URDF import through urdfdom: a file becomes a RobotDescription (links parents-first, joints in
/// file order). Malformed files give a LoadError naming the file, the line and the problem.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/robot_description.hpp>
#include <taskmatrix/io/detail/xml_document.hpp>
#include <taskmatrix/io/limits.hpp>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace taskmatrix::io {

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
inline JointDescription joint_description(const urdf::Joint& joint, const std::string& name, const std::string& path,
                                          int line, const std::map<std::string, int>& link_index, int index) {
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
      throw LoadError(path, line, "joint",
                      "joint '" + name +
                          "' is floating or planar: the planar base is the robot's root pose in "
                          "its state, so remove the joint (or comment it out) and name the root link in the chain map");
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
  }
  if (!(out.velocity > 0)) throw LoadError(path, line, "limit", "joint '" + name + "' needs a positive velocity limit");
  if (!(out.lower <= out.upper))
    throw LoadError(path, line, "limit", "joint '" + name + "' has lower limit above upper limit");
  out.index = index;
  return out;
}

}  // namespace detail

/// Reads a URDF file into a RobotDescription. Floating and planar joints are refused (the planar
/// base is the robot's root pose in its state, not a joint); continuous joints become revolute
/// joints without position limits. Every non-fixed joint gets `index` in file order. The file is
/// read by read_regular_file() (a regular file, at most `limits.max_bytes`).
inline RobotDescription read_urdf(const std::string& path, const FileLimits& limits = {}) {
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
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw LoadError(path, xml.line_of(robot), "robot", "the robot has no root link");
  const std::map<std::string, int> link_index = detail::add_links(description, *model, root, joint_place, xml);

  // Joints, in file order.
  for (const auto& name : joint_order) {
    const auto joint = model->getJoint(name);
    if (!joint) continue;
    JointDescription out =
        detail::joint_description(*joint, name, path, joint_line[name], link_index, description.actuated_joint_count());
    description.links[static_cast<std::size_t>(out.child_link)].parent_joint =
        static_cast<int>(description.joints.size());
    description.joints.push_back(std::move(out));
  }
  for (std::size_t l = 1; l < description.links.size(); ++l)
    if (description.links[l].parent_joint < 0)
      throw LoadError(path, 0, "link", "link '" + description.links[l].name + "' is not attached to the tree");
  return description;
}

}  // namespace taskmatrix::io
