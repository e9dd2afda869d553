#pragma once
/// \file exclusions_file.hpp
/// Reads and writes a robot's collision exclusions (`<robot>.collision.xml`), the pairs a
/// self-collision check skips. The format is in docs/file-formats.md; tools/ regenerates the files.
/// Needs TaskMatrix::io (pugixml) besides TaskMatrix::collision; includes no FCL header itself.

#include <taskmatrix/collision/allowed_collisions.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/io/detail/xml_document.hpp>
#include <taskmatrix/io/robot_loader.hpp>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

namespace taskmatrix::collision {

/// Reads the exclusions of `model` from `path`. Throws LoadError with file and line for a wrong
/// robot, an unknown link, a pair of one link, a repeated pair or an unknown reason.
template <class R>
AllowedCollisions read_collision_exclusions(const RobotModel<R>& model, const std::string& path) {
  const io::detail::XmlDocument xml(path);
  const pugi::xml_node root = xml.root("collision-exclusions");
  xml.allow_attributes(root, {"robot", "samples", "seed"});
  const std::string robot = xml.required(root, "robot");
  if (robot != model.name) xml.fail(root, "the file is for robot '" + robot + "', not '" + model.name + "'");
  AllowedCollisions allowed(static_cast<int>(model.description.links.size()));
  const double samples = xml.number(root, "samples", 0);
  const double seed = xml.number(root, "seed", 0);
  if (samples < 0 || samples != std::floor(samples) || seed < 0 || seed != std::floor(seed))
    xml.fail(root, "samples and seed must be non-negative integers");
  allowed.samples = static_cast<int>(samples);
  allowed.seed = static_cast<std::uint64_t>(seed);
  for (const pugi::xml_node& node : root.children()) {
    if (node.type() != pugi::node_element) continue;
    if (std::string_view(node.name()) != "pair") xml.fail(node, "unknown element (allowed: pair)");
    xml.allow_attributes(node, {"a", "b", "reason", "note"});
    const std::string a = xml.required(node, "a"), b = xml.required(node, "b"), word = xml.required(node, "reason");
    const auto la = model.description.find_link(a), lb = model.description.find_link(b);
    if (!la) xml.fail(node, "robot '" + model.name + "' has no link '" + a + "'");
    if (!lb) xml.fail(node, "robot '" + model.name + "' has no link '" + b + "'");
    if (*la == *lb) xml.fail(node, "a pair needs two different links, not '" + a + "' twice");
    const AllowedReason reason = allowed_reason_from(word);
    if (reason == AllowedReason::none)
      xml.fail(node, "reason must be adjacent, always, never or user, not '" + word + "'");
    if (allowed.reason(*la, *lb) != AllowedReason::none) xml.fail(node, "pair " + a + " / " + b + " is listed twice");
    allowed.allow(*la, *lb, reason);
    if (reason == AllowedReason::user) {
      const std::string note = node.attribute("note").value();
      if (note.empty()) xml.fail(node, "a user pair needs a note saying why it may be skipped");
      allowed.set_note(*la, *lb, note);
    }
  }
  return allowed;
}

/// Reads the exclusions of `model` from `resources.exclusions`. Throws LoadError when the
/// resources name none (generate them: `taskmatrix exclusions`, docs/adding-a-robot.md; or give
/// adjacent_link_pairs(model.description) yourself, knowingly) and as the overload above.
template <class R>
AllowedCollisions read_collision_exclusions(const RobotModel<R>& model, const RobotResources& resources) {
  if (resources.exclusions.empty())
    throw LoadError(resources.folder, 0, "",
                    "robot '" + model.name +
                        "' has no collision exclusions (RobotResources::exclusions is empty): generate them with "
                        "`taskmatrix exclusions --urdf URDF --chains CHAIN_MAP -o " +
                        model.name +
                        ".collision.xml` and name the file, or pass collision::adjacent_link_pairs(model.description)");
  return read_collision_exclusions(model, resources.exclusions);
}

namespace detail {
inline std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}
}  // namespace detail

/// Writes `allowed` for `model` to `path` (pairs in link order, one a line). Throws LoadError
/// when the file cannot be written.
template <class R>
void write_collision_exclusions(const RobotModel<R>& model, const AllowedCollisions& allowed, const std::string& path,
                                const std::string& generator = "") {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw LoadError(path, 0, "", "cannot write file: " + std::string(std::strerror(errno)));
  const auto& links = model.description.links;
  out << "<?xml version=\"1.0\"?>\n";
  if (!generator.empty()) out << "<!-- Generated by " << generator << " - do not edit by hand; rerun it. -->\n";
  out << "<!-- adjacent: joined by a joint or bolted together; always: colliding at zero and in >= 95% of the\n"
         "     samples; never: colliding in none of them (skipped only to save time); user: kept from the\n"
         "     previous file, written by hand with a note. -->\n";
  out << "<collision-exclusions robot=\"" << model.name << "\" samples=\"" << allowed.samples << "\" seed=\""
      << allowed.seed << "\">\n";
  for (const auto& pair : allowed.pairs())
    out << "  <pair a=\"" << links[static_cast<std::size_t>(pair.a)].name << "\" b=\""
        << links[static_cast<std::size_t>(pair.b)].name << "\" reason=\"" << to_string(pair.reason) << "\""
        << (pair.reason == AllowedReason::user ? " note=\"" + detail::escape(allowed.note(pair.a, pair.b)) + "\""
                                               : std::string())
        << "/>\n";
  out << "</collision-exclusions>\n";
  if (!out) throw LoadError(path, 0, "", "writing failed");
}

}  // namespace taskmatrix::collision
