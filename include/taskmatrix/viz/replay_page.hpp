#pragma once
/// \file replay_page.hpp
/// The replay page: a recorded run (sim/recording.hpp) as one self-contained HTML file that
/// animates the robot's links in 3D (three.js, inlined, so the page opens from disk with no
/// network), with the execution log's timeline (viz/timeline_svg.hpp) beside it and a cursor on
/// the timeline that follows the replay. Each link is drawn with its collision primitives (boxes,
/// spheres, cylinders; a mesh link shows only as the skeleton line to its parent) and takes the
/// colour of the task whose bar holds its chain on the timeline at that moment, so the picture
/// shows which task drives which limb. World objects and people are drawn too.
///
/// The page's controls: play/pause, a scrub bar, the speed, a drag to orbit and the wheel to zoom,
/// a click on the timeline to jump there. Its address may say where to start: `#t=2.5` (seconds,
/// paused there), `#f=0.5` (a fraction of the run, paused there), `#play`. When it has drawn its
/// first frame, `<body data-state="ready">`; when three.js or WebGL fails, the view says why and
/// `data-state="error"`.
///
/// three.js is not part of this library: the build installs it from the npm registry (CMake target
/// `threejs`, `three@0.170.0`) and the page inlines its `build/three.module.min.js`, named by
/// ReplayOptions::three_module or the environment variable TASKMATRIX_THREE_MODULE.
///
/// The page's own script is `replay_page.js` beside this header (installed with it), read when a
/// page is written and inlined: ReplayOptions::script, else the file in viz_directory() (the
/// environment variable TASKMATRIX_VIZ_DIR, else the folder the TaskMatrix::viz target defines).

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/exec/execution_log.hpp>
#include <taskmatrix/sim/recording.hpp>
#include <taskmatrix/skill/kinematics.hpp>
#include <taskmatrix/viz/detail/svg_text.hpp>
#include <taskmatrix/viz/timeline_svg.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace taskmatrix {

/// How a replay page is made.
struct ReplayOptions {
  std::string title = "TaskMatrix replay";  ///< the page's heading and title
  std::string three_module;  ///< path of three.js's `build/three.module.min.js`; empty: $TASKMATRIX_THREE_MODULE
  std::string script;        ///< path of the page's script, `replay_page.js`; empty: the one in viz_directory()
  double frame_rate = 30;    ///< samples per second kept in the page (at most one per recorded sample)
  TimelineOptions timeline;  ///< how the timeline beside the view is drawn (its title is the page's)
};

/// The folder holding viz/'s resource files (the replay page's `replay_page.js`):
/// $TASKMATRIX_VIZ_DIR if set, else the folder the TaskMatrix::viz target was configured with
/// (the source tree's include/taskmatrix/viz, or the installed copy's); empty when neither says.
inline std::string viz_directory() {
  if (const char* env = std::getenv("TASKMATRIX_VIZ_DIR"); env && *env) return env;
#ifdef TASKMATRIX_VIZ_DIR
  return TASKMATRIX_VIZ_DIR;
#else
  return {};
#endif
}

namespace detail::replay {

// The standard base64 alphabet, with padding.
inline std::string base64(std::string_view bytes) {
  static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += alphabet[v >> 18 & 63];
    out += alphabet[v >> 12 & 63];
    out += alphabet[v >> 6 & 63];
    out += alphabet[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v =
        static_cast<unsigned char>(bytes[i]) << 16 | (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0u);
    out += alphabet[v >> 18 & 63];
    out += alphabet[v >> 12 & 63];
    out += two ? alphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

// `text` as a JSON string literal; `<`, `>` and `&` as \u escapes so that no name can end the
// <script> element the data sits in.
inline void append_json_string(std::string& out, std::string_view text) {
  static constexpr char hex[] = "0123456789abcdef";
  out += '"';
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == '<' || c == '>' || c == '&') {
      out += "\\u00";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  out += '"';
}

// A number with four decimals (a tenth of a millimetre; quaternions to 1e-4), non-finite as 0.
inline void append_number(std::string& out, double value) { out += detail::svg::fixed(value, 4); }

// "[x,y,z,qx,qy,qz,qw]" of a rigid transform.
inline void append_pose(std::string& out, const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const double v[7] = {
      pose.translation().x(), pose.translation().y(), pose.translation().z(), q.x(), q.y(), q.z(), q.w()};
  out += '[';
  for (int i = 0; i < 7; ++i) {
    if (i) out += ',';
    append_number(out, v[i]);
  }
  out += ']';
}

// {"k":kind, ...sizes..., "o":pose} of a shape placed at `origin`.
inline void append_shape(std::string& out, const Shape& shape, const Eigen::Isometry3d& origin) {
  out += "{\"k\":";
  switch (shape.kind) {
    case Shape::Kind::box:
      out += "\"box\",\"s\":[";
      append_number(out, shape.size.x());
      out += ',';
      append_number(out, shape.size.y());
      out += ',';
      append_number(out, shape.size.z());
      out += ']';
      break;
    case Shape::Kind::sphere:
      out += "\"sphere\",\"r\":";
      append_number(out, shape.radius);
      break;
    case Shape::Kind::cylinder:
      out += "\"cylinder\",\"r\":";
      append_number(out, shape.radius);
      out += ",\"l\":";
      append_number(out, shape.length);
      break;
    case Shape::Kind::mesh:
      out += "\"mesh\",\"file\":";
      append_json_string(out, shape.mesh_file);
      break;
  }
  out += ",\"o\":";
  append_pose(out, origin);
  out += '}';
}

// The contents of the file at `path`, or an exception saying how to get three.js.
inline std::string read_three_module(const std::string& given) {
  std::string path = given;
  if (path.empty())
    if (const char* env = std::getenv("TASKMATRIX_THREE_MODULE")) path = env;
  const std::string how =
      "; the build installs it from the npm registry (`cmake --build <build> --target threejs`, which runs "
      "`npm install three@0.170.0`), then pass <build>/web/node_modules/three/build/three.module.min.js "
      "as ReplayOptions::three_module or in $TASKMATRIX_THREE_MODULE";
  if (path.empty()) throw std::runtime_error("replay page: no three.js module given" + how);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("replay page: cannot read three.js from '" + path + "'" + how);
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (text.find("WebGLRenderer") == std::string::npos)
    throw std::runtime_error("replay page: '" + path + "' is not three.js's module build (no WebGLRenderer in it)" +
                             how);
  return text;
}

inline constexpr const char* style = R"CSS(
html, body { margin: 0; height: 100%; font-family: Helvetica, Arial, sans-serif; color: #1a1a1a; background: #ffffff; }
body { display: flex; flex-direction: column; }
header { height: 48px; flex: none; display: flex; align-items: center; gap: 14px; padding: 0 14px; border-bottom: 1px solid #d0d7de; }
header h1 { font-size: 16px; margin: 0 12px 0 0; white-space: nowrap; overflow: hidden; text-overflow: ellipsis; }
header #scrub { flex: 1; min-width: 120px; }
header #clock { font-variant-numeric: tabular-nums; min-width: 110px; }
main { flex: 1; display: flex; min-height: 0; }
#view { flex: none; width: 58%; position: relative; background: #f4f6f8; }
#view canvas { display: block; }
#view.error { padding: 24px; color: #b00020; font-size: 15px; }
#timeline { flex: 1; overflow: auto; padding: 8px; border-left: 1px solid #d0d7de; }
#timeline svg { width: 100%; height: auto; cursor: crosshair; }
)CSS";

// The page's script (replay_page.js beside this header: it reads the data, builds the scene and
// plays it) from `given`, or from viz_directory() when `given` is empty; an exception naming the
// path and saying where the file is when it cannot be read.
inline std::string read_script(const std::string& given) {
  const std::string how =
      "; it is installed with the headers, as include/taskmatrix/viz/replay_page.js: set the environment "
      "variable TASKMATRIX_VIZ_DIR to the folder holding it, or pass its path as ReplayOptions::script";
  std::string path = given;
  if (path.empty()) {
    const std::string folder = viz_directory();
    if (folder.empty())
      throw std::runtime_error(
          "replay page: no folder for its script (TASKMATRIX_VIZ_DIR is neither set nor defined by linking "
          "TaskMatrix::viz)" +
          how);
    path = folder + "/replay_page.js";
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("replay page: cannot read its script from '" + path + "'" + how);
  std::string text;
  try {
    text.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  } catch (const std::exception& error) {  // a folder, say: the stream buffer throws
    throw std::runtime_error("replay page: cannot read its script from '" + path + "' (" + error.what() + ")" + how);
  }
  if (text.empty()) throw std::runtime_error("replay page: its script '" + path + "' is empty" + how);
  return text;
}

// Throws std::invalid_argument, saying why, when `recording` cannot make a page on `model`: no
// samples, columns of different lengths, or joint vectors of the wrong size.
template <class R>
void check_recording(const RobotModel<R>& model, const Recording<R>& recording) {
  if (recording.empty()) throw std::invalid_argument("replay page: the recording has no samples");
  const std::size_t samples = recording.size();
  if (recording.joints.position.size() != samples || recording.base.size() != samples ||
      recording.object_pose.size() != samples || recording.person_position.size() != samples)
    throw std::invalid_argument(
        "replay page: the recording's columns differ in length (" + std::to_string(samples) + " times, " +
        std::to_string(recording.joints.position.size()) + " joint vectors, " + std::to_string(recording.base.size()) +
        " base poses, " + std::to_string(recording.object_pose.size()) + " object samples, " +
        std::to_string(recording.person_position.size()) + " people samples): fill it with Recording::add");
  for (const auto& q : recording.joints.position)
    if (q.size() != model.dof())
      throw std::invalid_argument("replay page: a recorded joint vector has " + std::to_string(q.size()) +
                                  " values; robot '" + model.name + "' has " + std::to_string(model.dof()) + " joints");
}

// The samples kept: the first, then one per 1/frame_rate seconds, and the last.
inline std::vector<std::size_t> kept_samples(const std::vector<double>& time, double frame_rate) {
  std::vector<std::size_t> kept{0};
  const double period = frame_rate > 0 ? 1.0 / frame_rate : 0.0;
  for (std::size_t s = 1; s < time.size(); ++s)
    if (time[s] - time[kept.back()] >= period - 1e-12 || s + 1 == time.size()) kept.push_back(s);
  return kept;
}

// Each link's chain: the smallest specific chain holding the joint that moves it (for a link a
// mimic joint carries, its leader; a link fixed to its parent takes its parent's); the root link,
// which the base moves, the base chain.
template <class R>
std::vector<std::string> link_chains(const RobotModel<R>& model) {
  const auto& description = model.description;
  std::vector<std::string> chain_of(description.links.size());
  for (const auto& chain : model.chains.chains())
    if (chain.base && chain_of[0].empty()) chain_of[0] = chain.name;
  for (std::size_t l = 1; l < description.links.size(); ++l) {
    const auto& joint = description.joints[static_cast<std::size_t>(description.links[l].parent_joint)];
    if (joint.index < 0) {
      chain_of[l] = chain_of[static_cast<std::size_t>(joint.parent_link)];
      continue;
    }
    std::size_t best = 0;
    for (const auto& chain : model.chains.chains()) {
      bool member = false;
      for (const int j : chain.joints) member = member || j == joint.driver();  // a mimic joint: its leader's
      if (member && (chain_of[l].empty() || chain.joints.size() < best)) {
        chain_of[l] = chain.name;
        best = chain.joints.size();
      }
    }
  }
  return chain_of;
}

// The links, for the data's "links": name, parent link (-1 for the root), chain and shapes.
template <class R>
void append_links(std::string& json, const RobotModel<R>& model) {
  const auto& description = model.description;
  const std::vector<std::string> chain_of = link_chains(model);
  for (std::size_t l = 0; l < description.links.size(); ++l) {
    const auto& link = description.links[l];
    if (l) json += ',';
    json += "{\"name\":";
    append_json_string(json, link.name);
    json += ",\"parent\":" +
            std::to_string(link.parent_joint < 0
                               ? -1
                               : description.joints[static_cast<std::size_t>(link.parent_joint)].parent_link) +
            ",\"chain\":";
    append_json_string(json, chain_of[l]);
    json += ",\"shapes\":[";
    for (std::size_t g = 0; g < link.collision.size(); ++g) {
      if (g) json += ',';
      append_shape(json, link.collision[g].shape, link.collision[g].origin);
    }
    json += "]}";
  }
}

// Every kept sample's link poses, flat, for the data's "L": 7 numbers (position, quaternion) per
// link per sample.
template <class R>
void append_link_poses(std::string& json, const RobotModel<R>& model, const Recording<R>& recording,
                       const std::vector<std::size_t>& kept) {
  using Kinematics = robot_kinematics<R>;
  robot_kinematics_data<R> kinematics(model);
  const int links = static_cast<int>(model.description.links.size());
  bool first = true;
  for (const std::size_t s : kept) {
    Kinematics::forward(model, kinematics, recording.joints.position[s], recording.base[s]);
    for (int l = 0; l < links; ++l) {
      const Eigen::Isometry3d p = Kinematics::frame(kinematics, l).template cast<double>();
      const Eigen::Quaterniond q(p.linear());
      const double v[7] = {p.translation().x(), p.translation().y(), p.translation().z(), q.x(), q.y(), q.z(), q.w()};
      for (const double x : v) {
        if (!first) json += ',';
        first = false;
        append_number(json, x);
      }
    }
  }
}

// The world's objects, for the data's "objects": name, shape and pose in each kept sample (null
// while absent).
template <class R>
void append_objects(std::string& json, const Recording<R>& recording, const std::vector<std::size_t>& kept) {
  for (std::size_t o = 0; o < recording.objects.size(); ++o) {
    if (o) json += ',';
    json += "{\"name\":";
    append_json_string(json, recording.objects[o].name);
    json += ",\"shape\":";
    append_shape(json, recording.objects[o].shape, Eigen::Isometry3d::Identity());
    json += ",\"poses\":[";
    for (std::size_t k = 0; k < kept.size(); ++k) {
      if (k) json += ',';
      if (const auto pose = recording.pose_of(kept[k], o))
        append_pose(json, *pose);
      else
        json += "null";
    }
    json += "]}";
  }
}

// The people, for the data's "people": name and position in each kept sample (null while absent).
template <class R>
void append_people(std::string& json, const Recording<R>& recording, const std::vector<std::size_t>& kept) {
  for (std::size_t p = 0; p < recording.people.size(); ++p) {
    if (p) json += ',';
    json += "{\"name\":";
    append_json_string(json, recording.people[p]);
    json += ",\"positions\":[";
    for (std::size_t k = 0; k < kept.size(); ++k) {
      if (k) json += ',';
      if (const auto x = recording.position_of(kept[k], p)) {
        json += '[';
        append_number(json, x->x());
        json += ',';
        append_number(json, x->y());
        json += ',';
        append_number(json, x->z());
        json += ']';
      } else {
        json += "null";
      }
    }
    json += "]}";
  }
}

// The page's data, as JSON: the robot's name, the kept samples' times, the links, their poses,
// the objects and the people.
template <class R>
std::string page_data(const RobotModel<R>& model, const Recording<R>& recording, const std::vector<std::size_t>& kept) {
  std::string json;
  json.reserve(4096 + kept.size() * (model.description.links.size() * 60 + 64));
  json += "{\"robot\":";
  append_json_string(json, model.name);
  json += ",\"t\":[";
  for (std::size_t k = 0; k < kept.size(); ++k) {
    if (k) json += ',';
    append_number(json, recording.joints.time[kept[k]]);
  }
  json += "],\"links\":[";
  append_links(json, model);
  json += "],\"L\":[";
  append_link_poses(json, model, recording, kept);
  json += "],\"objects\":[";
  append_objects(json, recording, kept);
  json += "],\"people\":[";
  append_people(json, recording, kept);
  json += "]}";
  return json;
}

// The timeline of `log` titled `title`, as SVG markup to put inside the page (no XML prolog).
inline std::string inline_timeline(const ExecutionLog& log, const ChainTable& chains, TimelineOptions options,
                                   const std::string& title) {
  options.title = title;
  std::string timeline = timeline_svg(log, chains, options);
  if (timeline.compare(0, 5, "<?xml") == 0) timeline.erase(0, timeline.find('\n') + 1);  // inline SVG has no prolog
  return timeline;
}

// The page: its head, the controls, the view and the timeline, then the data, three.js (base64)
// and the script.
inline std::string page(const std::string& title, const std::string& timeline, const std::string& json,
                        const std::string& three, const std::string& script) {
  std::string html;
  html.reserve(three.size() * 4 / 3 + json.size() + timeline.size() + script.size() + 4096);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
  detail::svg::append_escaped(html, title);
  html += "</title>\n<style>";
  html += style;
  html += "</style>\n</head>\n<body data-state=\"loading\">\n<header><h1>";
  detail::svg::append_escaped(html, title);
  html +=
      "</h1><button id=\"play\" type=\"button\">play</button><input id=\"scrub\" type=\"range\" min=\"0\" max=\"0\" "
      "value=\"0\">"
      "<span id=\"clock\"></span><label>speed <select id=\"speed\"><option value=\"0.25\">0.25&#215;</option>"
      "<option value=\"0.5\">0.5&#215;</option><option value=\"1\" selected>1&#215;</option><option "
      "value=\"2\">2&#215;</option>"
      "<option value=\"4\">4&#215;</option></select></label></header>\n<main><div id=\"view\"></div><div "
      "id=\"timeline\">";
  html += timeline;
  html += "</div></main>\n<script id=\"tm-data\" type=\"application/json\">";
  html += json;
  html += "</script>\n<script id=\"tm-three\" type=\"application/octet-stream\">";
  html += base64(three);
  html += "</script>\n<script type=\"module\">\n";
  html += script;
  html += "</script>\n</body>\n</html>\n";
  return html;
}

}  // namespace detail::replay

/// The replay page of `recording` (made on `model`), with the timeline of `log` beside the view
/// (nullptr: no timeline, links keep one colour), as HTML text. Throws std::invalid_argument for
/// an empty recording, one whose columns differ in length (filled by hand, not by add()) or one
/// whose joint vectors are not the model's size, and std::runtime_error, saying how to get it,
/// when three.js or the page's script cannot be read.
template <class R>
std::string replay_html(const RobotModel<R>& model, const Recording<R>& recording, const ExecutionLog* log,
                        const ReplayOptions& options = {}) {
  namespace rp = detail::replay;
  rp::check_recording(model, recording);
  const std::string three = rp::read_three_module(options.three_module);
  const std::string script = rp::read_script(options.script);
  const std::vector<std::size_t> kept = rp::kept_samples(recording.joints.time, options.frame_rate);
  const std::string json = rp::page_data(model, recording, kept);
  const std::string timeline =
      log ? rp::inline_timeline(*log, model.chains, options.timeline, options.title) : std::string();
  return rp::page(options.title, timeline, json, three, script);
}

/// Writes the replay page (see replay_html()) to the file `path`; throws std::runtime_error naming
/// the path when it cannot be written.
template <class R>
void write_replay_html_file(const std::string& path, const RobotModel<R>& model, const Recording<R>& recording,
                            const ExecutionLog* log, const ReplayOptions& options = {}) {
  const std::string html = replay_html(model, recording, log, options);
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error("replay page: cannot open '" + path + "' for writing");
  file.write(html.data(), static_cast<std::streamsize>(html.size()));
  file.close();
  if (!file) throw std::runtime_error("replay page: writing '" + path + "' failed");
}

}  // namespace taskmatrix
