#pragma once
/// \file replay_page.hpp
/// The replay page: a recorded run (sim/recording.hpp) as one self-contained HTML file that
/// animates the robot's links in 3D (three.js, inlined, so the page opens from disk with no
/// network), with the execution log's timeline (exec/timeline_svg.hpp) beside it and a cursor on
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

#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/exec/execution_log.hpp>
#include <taskmatrix/exec/timeline_svg.hpp>
#include <taskmatrix/sim/recording.hpp>
#include <taskmatrix/skill/kinematics.hpp>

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
  std::string title = "TaskMatrix replay"; ///< the page's heading and title
  std::string three_module;   ///< path of three.js's `build/three.module.min.js`; empty: $TASKMATRIX_THREE_MODULE
  double frame_rate = 30;     ///< samples per second kept in the page (at most one per recorded sample)
  TimelineOptions timeline;   ///< how the timeline beside the view is drawn (its title is the page's)
};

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
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0u);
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
inline void append_number(std::string& out, double value) { out += detail::timeline::fixed(value, 4); }

// "[x,y,z,qx,qy,qz,qw]" of a rigid transform.
inline void append_pose(std::string& out, const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const double v[7] = {pose.translation().x(), pose.translation().y(), pose.translation().z(), q.x(), q.y(), q.z(), q.w()};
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
  const std::string how = "; the build installs it from the npm registry (`cmake --build <build> --target threejs`, which runs "
                          "`npm install three@0.170.0`), then pass <build>/web/node_modules/three/build/three.module.min.js "
                          "as ReplayOptions::three_module or in $TASKMATRIX_THREE_MODULE";
  if (path.empty()) throw std::runtime_error("replay page: no three.js module given" + how);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("replay page: cannot read three.js from '" + path + "'" + how);
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (text.find("WebGLRenderer") == std::string::npos)
    throw std::runtime_error("replay page: '" + path + "' is not three.js's module build (no WebGLRenderer in it)" + how);
  return text;
}

// The page's script: reads the data, builds the scene, plays it.
inline constexpr const char* script = R"JS(
const body = document.body;
const view = document.getElementById('view');
const data = JSON.parse(document.getElementById('tm-data').textContent);
function fail(message) {
  view.textContent = message;
  view.classList.add('error');
  body.dataset.state = 'error';
}
let THREE;
try {
  const text = atob(document.getElementById('tm-three').textContent.trim());
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
  THREE = await import(URL.createObjectURL(new Blob([bytes], {type: 'text/javascript'})));
} catch (error) {
  fail('three.js did not load: ' + error);
  throw error;
}
let renderer;
try {
  renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
} catch (error) {
  fail('WebGL is not available in this browser: ' + (error.message || error));
  throw error;
}
renderer.setPixelRatio(window.devicePixelRatio || 1);
view.appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f6f8);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 500);
camera.up.set(0, 0, 1);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 2.2);
sun.position.set(4, -3, 8);
scene.add(sun);
const grid = new THREE.GridHelper(20, 40, 0x8a96a3, 0xd3dae1);
grid.rotation.x = Math.PI / 2;
scene.add(grid);

function geometryOf(shape) {
  if (shape.k === 'box') return new THREE.BoxGeometry(shape.s[0], shape.s[1], shape.s[2]);
  if (shape.k === 'sphere') return new THREE.SphereGeometry(shape.r, 24, 16);
  if (shape.k === 'cylinder') {
    const g = new THREE.CylinderGeometry(shape.r, shape.r, shape.l, 28);
    g.rotateX(Math.PI / 2);  // three's cylinders run along y, ours along z
    return g;
  }
  return null;  // meshes: the skeleton line stands for them
}
function place(object, p) {
  object.position.set(p[0], p[1], p[2]);
  object.quaternion.set(p[3], p[4], p[5], p[6]);
}
function solid(shapes, material) {
  const group = new THREE.Group();
  for (const shape of shapes) {
    const geometry = geometryOf(shape);
    if (!geometry) continue;
    const mesh = new THREE.Mesh(geometry, material);
    place(mesh, shape.o);
    group.add(mesh);
  }
  return group;
}

const linkColour = new THREE.Color(0xaab4bf);
const links = data.links.map((link, index) => {
  const material = new THREE.MeshStandardMaterial({color: linkColour, roughness: 0.6, metalness: 0.1});
  const group = solid(link.shapes, material);
  scene.add(group);
  return {group, material, index, chain: link.chain, parent: link.parent};
});
const bones = links.filter((l) => l.parent >= 0);
const bonePositions = new Float32Array(bones.length * 6);
const boneGeometry = new THREE.BufferGeometry();
boneGeometry.setAttribute('position', new THREE.BufferAttribute(bonePositions, 3));
scene.add(new THREE.LineSegments(boneGeometry, new THREE.LineBasicMaterial({color: 0x2f3b47})));

const objectColours = [0xc9a46b, 0x4f86c6, 0xd9644a, 0x8e6bb8, 0x5aa469, 0xe0b43c];
const objects = data.objects.map((object, i) => {
  const material = new THREE.MeshStandardMaterial({color: objectColours[i % objectColours.length], roughness: 0.7, metalness: 0.0});
  const group = solid([object.shape], material);
  scene.add(group);
  return {group, poses: object.poses};
});
const people = data.people.map((person) => {
  const group = new THREE.Group();
  const skin = new THREE.MeshStandardMaterial({color: 0x7a9e7e, roughness: 0.8});
  const torso = new THREE.Mesh(new THREE.CylinderGeometry(0.18, 0.18, 1, 24), skin);
  torso.rotation.x = Math.PI / 2;
  const head = new THREE.Mesh(new THREE.SphereGeometry(0.12, 24, 16), skin);
  group.add(torso, head);
  scene.add(group);
  return {group, torso, head, positions: person.positions};
});

// Which task holds each chain when: the bars of the timeline beside the view.
const svg = document.querySelector('#timeline svg');
const holds = {};
if (svg) {
  for (const run of svg.querySelectorAll('g.run')) {
    const bar = run.querySelector('rect.bar');
    const chain = run.dataset.chain;
    (holds[chain] = holds[chain] || []).push({
      start: +run.dataset.start, end: +run.dataset.end, colour: new THREE.Color(bar ? bar.getAttribute('fill') : '#4e79a7')});
  }
}
function holder(chain, t) {
  for (const h of holds[chain] || []) if (t >= h.start && t <= h.end) return h;
  return null;
}

const times = data.t, count = times.length, stride = 7 * data.links.length;
const t0 = times[0], t1 = times[count - 1];
function frameAt(t) {
  let lo = 0, hi = count - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (times[mid] <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}
function show(f) {
  const t = times[f], L = data.L, base = f * stride;
  links.forEach((link, i) => {
    place(link.group, L.slice(base + 7 * i, base + 7 * i + 7));
    const h = link.chain ? holder(link.chain, t) : null;
    link.material.color.copy(h ? h.colour : linkColour);
  });
  bones.forEach((link, j) => {
    const c = base + 7 * link.index, p = base + 7 * link.parent;
    for (let k = 0; k < 3; ++k) {
      bonePositions[6 * j + k] = L[p + k];
      bonePositions[6 * j + 3 + k] = L[c + k];
    }
  });
  boneGeometry.attributes.position.needsUpdate = true;
  boneGeometry.computeBoundingSphere();
  for (const o of objects) {
    const p = o.poses[f];
    o.group.visible = !!p;
    if (p) place(o.group, p);
  }
  for (const person of people) {
    const p = person.positions[f];
    person.group.visible = !!p;
    if (!p) continue;
    const height = Math.max(0.3, p[2] - 0.12);
    person.torso.scale.set(1, height, 1);
    person.torso.position.set(p[0], p[1], height / 2);
    person.head.position.set(p[0], p[1], p[2]);
  }
  cursor(t);
  clock.textContent = (t - t0).toFixed(2) + ' / ' + (t1 - t0).toFixed(2) + ' s';
  scrub.value = f;
}

// The timeline's cursor; a click there jumps to that time.
let line = null, axis = null;
if (svg && svg.dataset.timeLo !== undefined) {
  axis = {lo: +svg.dataset.timeLo, hi: +svg.dataset.timeHi, left: +svg.dataset.plotLeft, width: +svg.dataset.plotWidth};
  line = document.createElementNS('http://www.w3.org/2000/svg', 'line');
  line.setAttribute('class', 'cursor');
  line.setAttribute('y1', svg.dataset.plotTop - 4);
  line.setAttribute('y2', +svg.dataset.plotBottom + 4);
  line.setAttribute('stroke', '#d62728');
  line.setAttribute('stroke-width', '2');
  svg.appendChild(line);
  svg.addEventListener('click', (event) => {
    const point = new DOMPoint(event.clientX, event.clientY).matrixTransform(svg.getScreenCTM().inverse());
    seek(axis.lo + (point.x - axis.left) / axis.width * (axis.hi - axis.lo));
  });
}
function cursor(t) {
  if (!line) return;
  const x = axis.left + (t - axis.lo) / (axis.hi - axis.lo) * axis.width;
  line.setAttribute('x1', x);
  line.setAttribute('x2', x);
}

// The camera looks at the middle of everything the run visits (every link, object and person, in
// every frame), from far enough to see all of it; drag to orbit, wheel to zoom.
const box = new THREE.Box3(), point = new THREE.Vector3();
for (let i = 0; i < data.L.length; i += 7) box.expandByPoint(point.set(data.L[i], data.L[i + 1], data.L[i + 2]));
for (const o of data.objects) for (const p of o.poses) if (p) box.expandByPoint(point.set(p[0], p[1], p[2]));
for (const person of data.people) for (const p of person.positions) if (p) box.expandByPoint(point.set(p[0], p[1], p[2]));
box.expandByPoint(point.set(box.min.x, box.min.y, 0));
box.expandByScalar(0.15);
const target = box.getCenter(new THREE.Vector3());
const radius = Math.max(0.5, box.getSize(new THREE.Vector3()).length() / 2);
let distance = 0;
let azimuth = -0.75, elevation = 0.35;
function aim() {
  camera.position.set(target.x + distance * Math.cos(elevation) * Math.cos(azimuth),
                      target.y + distance * Math.cos(elevation) * Math.sin(azimuth),
                      target.z + distance * Math.sin(elevation));
  camera.lookAt(target);
}
let drag = null;
renderer.domElement.addEventListener('pointerdown', (e) => { drag = {x: e.clientX, y: e.clientY}; });
window.addEventListener('pointerup', () => { drag = null; });
window.addEventListener('pointermove', (e) => {
  if (!drag) return;
  azimuth -= (e.clientX - drag.x) * 0.008;
  elevation = Math.min(1.5, Math.max(-0.2, elevation + (e.clientY - drag.y) * 0.008));
  drag = {x: e.clientX, y: e.clientY};
  draw();
});
renderer.domElement.addEventListener('wheel', (e) => {
  e.preventDefault();
  distance = Math.min(100, Math.max(0.3, distance * Math.exp(e.deltaY * 0.001)));
  draw();
}, {passive: false});

const play = document.getElementById('play'), scrub = document.getElementById('scrub');
const speed = document.getElementById('speed'), clock = document.getElementById('clock');
scrub.max = count - 1;
let frame = 0, playing = false, started = 0, from = t0;
function seek(t) {
  frame = frameAt(Math.min(t1, Math.max(t0, t)));
  from = times[frame];
  started = performance.now();
  draw();
}
function resize() {
  const w = Math.max(1, view.clientWidth), h = Math.max(1, view.clientHeight);
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = w + 'px';
  renderer.domElement.style.height = h + 'px';
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  if (!distance) {  // the narrower of the two fields of view holds the whole scene
    const half = Math.min(camera.fov / 2, THREE.MathUtils.radToDeg(Math.atan(Math.tan(THREE.MathUtils.degToRad(camera.fov / 2)) * camera.aspect)));
    distance = radius / Math.sin(THREE.MathUtils.degToRad(half));
  }
}
function draw() {
  show(frame);
  aim();
  renderer.render(scene, camera);
}
function setPlaying(on) {
  playing = on;
  play.textContent = on ? 'pause' : 'play';
  from = times[frame];
  started = performance.now();
  if (on) requestAnimationFrame(tick);
}
function tick(now) {
  if (!playing) return;
  let t = from + (now - started) / 1000 * +speed.value;
  if (t > t1) { t = t0; from = t0; started = now; }
  frame = frameAt(t);
  draw();
  requestAnimationFrame(tick);
}
play.addEventListener('click', () => setPlaying(!playing));
speed.addEventListener('change', () => { from = times[frame]; started = performance.now(); });
scrub.addEventListener('input', () => { frame = +scrub.value; from = times[frame]; started = performance.now(); draw(); });
window.addEventListener('resize', () => { resize(); draw(); });

const hash = new URLSearchParams(location.hash.slice(1));
if (hash.has('t')) frame = frameAt(t0 + +hash.get('t'));
else if (hash.has('f')) frame = frameAt(t0 + +hash.get('f') * (t1 - t0));
resize();
draw();
body.dataset.state = 'ready';
if (hash.has('play') || !(hash.has('t') || hash.has('f'))) setPlaying(true);
)JS";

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

}  // namespace detail::replay

/// The replay page of `recording` (made on `model`), with the timeline of `log` beside the view
/// (nullptr: no timeline, links keep one colour), as HTML text. Throws std::invalid_argument for
/// an empty recording, one whose columns differ in length (filled by hand, not by add()) or one
/// whose joint vectors are not the model's size, and std::runtime_error, saying how to get it,
/// when three.js cannot be read.
template <class R>
std::string replay_html(const RobotModel<R>& model, const Recording<R>& recording, const ExecutionLog* log,
                        const ReplayOptions& options = {}) {
  namespace rp = detail::replay;
  if (recording.empty()) throw std::invalid_argument("replay page: the recording has no samples");
  const std::size_t samples = recording.size();
  if (recording.joints.position.size() != samples || recording.base.size() != samples || recording.object_pose.size() != samples ||
      recording.person_position.size() != samples)
    throw std::invalid_argument("replay page: the recording's columns differ in length (" + std::to_string(samples) + " times, " +
                                std::to_string(recording.joints.position.size()) + " joint vectors, " +
                                std::to_string(recording.base.size()) + " base poses, " + std::to_string(recording.object_pose.size()) +
                                " object samples, " + std::to_string(recording.person_position.size()) +
                                " people samples): fill it with Recording::add");
  for (const auto& q : recording.joints.position)
    if (q.size() != model.dof())
      throw std::invalid_argument("replay page: a recorded joint vector has " + std::to_string(q.size()) + " values; robot '" +
                                  model.name + "' has " + std::to_string(model.dof()) + " joints");
  const std::string three = rp::read_three_module(options.three_module);

  // The samples kept: the first, then one per 1/frame_rate seconds, and the last.
  const auto& time = recording.joints.time;
  std::vector<std::size_t> kept{0};
  const double period = options.frame_rate > 0 ? 1.0 / options.frame_rate : 0.0;
  for (std::size_t s = 1; s < time.size(); ++s)
    if (time[s] - time[kept.back()] >= period - 1e-12 || s + 1 == time.size()) kept.push_back(s);

  // Each link's chain: the smallest specific chain holding the joint that moves it (a link fixed
  // to its parent takes its parent's); the root link, which the base moves, the base chain.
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
      for (const int j : chain.joints) member = member || j == joint.index;
      if (member && (chain_of[l].empty() || chain.joints.size() < best)) {
        chain_of[l] = chain.name;
        best = chain.joints.size();
      }
    }
  }

  std::string json;
  json.reserve(4096 + kept.size() * (description.links.size() * 60 + 64));
  json += "{\"robot\":";
  rp::append_json_string(json, model.name);
  json += ",\"t\":[";
  for (std::size_t k = 0; k < kept.size(); ++k) {
    if (k) json += ',';
    rp::append_number(json, time[kept[k]]);
  }
  json += "],\"links\":[";
  for (std::size_t l = 0; l < description.links.size(); ++l) {
    const auto& link = description.links[l];
    if (l) json += ',';
    json += "{\"name\":";
    rp::append_json_string(json, link.name);
    json += ",\"parent\":" +
            std::to_string(link.parent_joint < 0 ? -1 : description.joints[static_cast<std::size_t>(link.parent_joint)].parent_link) +
            ",\"chain\":";
    rp::append_json_string(json, chain_of[l]);
    json += ",\"shapes\":[";
    for (std::size_t g = 0; g < link.collision.size(); ++g) {
      if (g) json += ',';
      rp::append_shape(json, link.collision[g].shape, link.collision[g].origin);
    }
    json += "]}";
  }
  // Every kept sample's link poses, flat: 7 numbers (position, quaternion) per link per sample.
  json += "],\"L\":[";
  KinematicsData<R> kinematics(model);
  bool first = true;
  for (const std::size_t s : kept) {
    forward_kinematics(model, kinematics, recording.joints.position[s], recording.base[s]);
    for (const auto& pose : kinematics.link_pose) {
      const Eigen::Isometry3d p = pose.template cast<double>();
      const Eigen::Quaterniond q(p.linear());
      const double v[7] = {p.translation().x(), p.translation().y(), p.translation().z(), q.x(), q.y(), q.z(), q.w()};
      for (const double x : v) {
        if (!first) json += ',';
        first = false;
        rp::append_number(json, x);
      }
    }
  }
  json += "],\"objects\":[";
  for (std::size_t o = 0; o < recording.objects.size(); ++o) {
    if (o) json += ',';
    json += "{\"name\":";
    rp::append_json_string(json, recording.objects[o].name);
    json += ",\"shape\":";
    rp::append_shape(json, recording.objects[o].shape, Eigen::Isometry3d::Identity());
    json += ",\"poses\":[";
    for (std::size_t k = 0; k < kept.size(); ++k) {
      if (k) json += ',';
      if (const auto pose = recording.pose_of(kept[k], o)) rp::append_pose(json, *pose);
      else json += "null";
    }
    json += "]}";
  }
  json += "],\"people\":[";
  for (std::size_t p = 0; p < recording.people.size(); ++p) {
    if (p) json += ',';
    json += "{\"name\":";
    rp::append_json_string(json, recording.people[p]);
    json += ",\"positions\":[";
    for (std::size_t k = 0; k < kept.size(); ++k) {
      if (k) json += ',';
      if (const auto x = recording.position_of(kept[k], p)) {
        json += '[';
        rp::append_number(json, x->x());
        json += ',';
        rp::append_number(json, x->y());
        json += ',';
        rp::append_number(json, x->z());
        json += ']';
      } else {
        json += "null";
      }
    }
    json += "]}";
  }
  json += "]}";

  std::string timeline;
  if (log) {
    TimelineOptions timeline_options = options.timeline;
    timeline_options.title = options.title;
    timeline = timeline_svg(*log, model.chains, timeline_options);
    if (timeline.compare(0, 5, "<?xml") == 0) timeline.erase(0, timeline.find('\n') + 1);  // inline SVG has no prolog
  }

  std::string html;
  html.reserve(three.size() * 4 / 3 + json.size() + timeline.size() + 16384);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
  detail::timeline::append_escaped(html, options.title);
  html += "</title>\n<style>";
  html += rp::style;
  html += "</style>\n</head>\n<body data-state=\"loading\">\n<header><h1>";
  detail::timeline::append_escaped(html, options.title);
  html += "</h1><button id=\"play\" type=\"button\">play</button><input id=\"scrub\" type=\"range\" min=\"0\" max=\"0\" value=\"0\">"
          "<span id=\"clock\"></span><label>speed <select id=\"speed\"><option value=\"0.25\">0.25&#215;</option>"
          "<option value=\"0.5\">0.5&#215;</option><option value=\"1\" selected>1&#215;</option><option value=\"2\">2&#215;</option>"
          "<option value=\"4\">4&#215;</option></select></label></header>\n<main><div id=\"view\"></div><div id=\"timeline\">";
  html += timeline;
  html += "</div></main>\n<script id=\"tm-data\" type=\"application/json\">";
  html += json;
  html += "</script>\n<script id=\"tm-three\" type=\"application/octet-stream\">";
  html += rp::base64(three);
  html += "</script>\n<script type=\"module\">";
  html += rp::script;
  html += "</script>\n</body>\n</html>\n";
  return html;
}

/// Writes the replay page (see replay_html()) to the file `path`; throws std::runtime_error naming
/// the path when it cannot be written.
template <class R>
void write_replay_html_file(const std::string& path, const RobotModel<R>& model, const Recording<R>& recording, const ExecutionLog* log,
                            const ReplayOptions& options = {}) {
  const std::string html = replay_html(model, recording, log, options);
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error("replay page: cannot open '" + path + "' for writing");
  file.write(html.data(), static_cast<std::streamsize>(html.size()));
  file.close();
  if (!file) throw std::runtime_error("replay page: writing '" + path + "' failed");
}

}  // namespace taskmatrix
