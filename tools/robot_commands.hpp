#pragma once
// The `taskmatrix exclusions` and `taskmatrix check` commands: what a user needs to bring a robot
// of their own (any URDF and chain map) to the library, installed with the program.
//   taskmatrix exclusions --urdf U --chains C [--package-path D]... -o FILE [--samples N] [--seed S]
//   taskmatrix check --urdf U --chains C [--package-path D]... [--robot-dir D] [--exclusions FILE]
// (or --robot humanoid26|dualarm for the robots the install ships), and
//   taskmatrix init --urdf U -o CHAIN_MAP: a first chain map (and rest posture) from a URDF alone.
#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/collision/hand_grasp.hpp>
#include <taskmatrix/core/robot_resources.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/io/urdf.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace taskmatrix::tools {

/// Writes the self-collision exclusions of `model` to `path`: the pairs compute_allowed_pairs()
/// finds in `samples` random configurations (seeded by `seed`), and the pairs an existing file at
/// `path` excludes by hand (reason "user", with their notes), which survive regeneration.
template <class R>
void write_exclusions(const RobotModel<R>& model, const std::string& path, int samples, std::uint64_t seed) {
  auto allowed = collision::compute_allowed_pairs(model, samples, seed);
  if (std::ifstream(path).good()) {
    const auto previous = collision::read_collision_exclusions(model, path);
    for (const auto& pair : previous.pairs()) {
      if (pair.reason != collision::AllowedReason::user) continue;
      allowed.allow(pair.a, pair.b, collision::AllowedReason::user);
      allowed.set_note(pair.a, pair.b, previous.note(pair.a, pair.b));
    }
  }
  collision::write_collision_exclusions(model, allowed, path, "taskmatrix exclusions");
  std::cout << path << ": " << allowed.count(collision::AllowedReason::adjacent) << " adjacent, "
            << allowed.count(collision::AllowedReason::always) << " always, "
            << allowed.count(collision::AllowedReason::never) << " never, "
            << allowed.count(collision::AllowedReason::user) << " user (" << samples << " samples, seed " << seed
            << ")\n";
}

namespace detail {
// Whether the hand `spec` grasps test objects force-closure (HandGraspPlanner, the robot at `q`):
// one report line; 1 when it holds none of them.
template <class R, class Report>
int check_hand(const RobotModel<R>& model, const HandSpec& spec, const collision::AllowedCollisions& allowed,
               const JointVector<R>& q, Report& report) {
  const std::string what = "hand " + model.chains[spec.chain].name;
  std::string problem, held, last;
  try {
    const collision::HandGraspPlanner<R> planner(model, spec.chain, allowed);
    const Eigen::Isometry3d palm = pose_of_link(model, spec.palm_link, q, BasePose{});
    for (const double across : {0.03, 0.04, 0.06, 0.08})
      for (const bool ball : {false, true}) {
        if (ball && across < 0.04) continue;
        WorldObject object;
        object.name = "test object";
        object.shape = ball ? Shape::sphere(across / 2) : Shape::cylinder(across / 2, 0.10);
        object.pose.translation() = palm.translation() + Eigen::Vector3d(0.15, 0, 0);
        const auto grasp = planner.configure(object, palm);
        const std::string name =
            std::to_string(static_cast<int>(std::lround(across * 100))) + " cm " + (ball ? "ball" : "cylinder");
        if (grasp.success)
          held += (held.empty() ? "" : ", ") + name;
        else
          last = name + ": " + grasp.reason;
      }
    if (held.empty())
      problem = "holds none of the 3-8 cm cylinders and balls (" + last +
                "): check that its <hand> closed posture curls the fingers towards the palm";
    report(what + " (" + std::to_string(planner.fingers()) + " fingers): holds " + (held.empty() ? "none" : held) +
               " force-closure",
           problem);
  } catch (const std::exception& error) {
    report(what, error.what());
  }
  return problem.empty() ? 0 : 1;
}

// The .xml files of `folder`, sorted; empty when it cannot be read.
inline std::vector<std::string> xml_files(const std::string& folder) {
  std::vector<std::string> files;
  if (DIR* dir = ::opendir(folder.c_str())) {
    while (const dirent* entry = ::readdir(dir)) {
      const std::string name = entry->d_name;
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".xml") == 0) files.push_back(name);
    }
    ::closedir(dir);
  }
  std::sort(files.begin(), files.end());
  return files;
}
}  // namespace detail

/// Checks what a robot needs before tasks run on it, printing one line per check ("ok" or
/// "FAIL: why"); returns the number of failures. The model has already loaded (URDF and chain map
/// checked by the loader). Checked: with every mirrored chain set to the mirror image of its
/// partner in a random configuration (joints without a partner, on the plane of symmetry, at
/// zero), each chain's tip is its partner's mirror image (y negated in the base frame) within
/// 1e-4 m, which catches wrong mirror signs; every posture file in `resources.postures` loads (names, chains, limits) and, with
/// collision geometry the FCL model accepts, is free of self-collision under the exclusions
/// (`resources.exclusions`, or adjacent links only when it names none); every `<hand>` holds
/// some of a row of cylinders and balls (3 to 8 cm across) force-closure, which catches a closed
/// posture that opens the fingers instead of curling them.
template <class R>
int check_robot(const RobotModel<R>& model, const RobotResources& resources) {
  int failures = 0;
  auto report = [&](const std::string& what, const std::string& problem) {
    if (problem.empty()) {
      std::cout << "ok    " << what << '\n';
    } else {
      std::cout << "FAIL  " << what << ": " << problem << '\n';
      ++failures;
    }
  };
  std::cout << "robot '" << model.name << "': " << model.dof() << " joints, " << model.chains.size() << " chains\n";
  // Mirror pairs: with every mirrored chain set to the mirror image of its partner (the whole limb:
  // a hand's tip depends on its arm too), each chain's tip must land at its partner's mirror image.
  struct Pair {
    ChainId a, b;
    int tip_a, tip_b;
    double worst;
  };
  std::vector<Pair> pairs;
  for (ChainId c = 0; c < static_cast<ChainId>(model.chains.size()); ++c) {
    const auto partner = model.mirror.mirror_chain(model.chains, c);
    if (!partner || *partner <= c) continue;
    const auto tip = model.description.find_link(model.chains[c].tip_link);
    const auto other_tip = model.description.find_link(model.chains[*partner].tip_link);
    if (tip && other_tip) pairs.push_back({c, *partner, *tip, *other_tip, 0.0});
  }
  std::mt19937 rng(7);
  KinematicsData<R> data(model);
  for (int trial = 0; trial < 50 && !pairs.empty(); ++trial) {
    JointVector<R> q = model.constant(0);
    for (int i = 0; i < model.dof(); ++i) {
      const double lo = std::isfinite(model.lower(i)) ? model.lower(i) : -3.14159;
      const double hi = std::isfinite(model.upper(i)) ? model.upper(i) : 3.14159;
      q(i) = std::uniform_real_distribution<double>(lo, hi)(rng);
      // A joint without a partner is on the plane of symmetry (a waist, a torso): turning it turns
      // the plane, so it stays at zero (or the limit nearest it).
      if (model.mirror.partner(i) < 0) q(i) = std::min(std::max(0.0, lo), hi);
    }
    for (const auto& pair : pairs) model.mirror.apply(model.chains[pair.a].joints, q, q);
    forward_kinematics(model, data, q, BasePose{});
    for (auto& pair : pairs) {
      const Eigen::Vector3d a = data.link_pose[static_cast<std::size_t>(pair.tip_a)].translation();
      const Eigen::Vector3d b = data.link_pose[static_cast<std::size_t>(pair.tip_b)].translation();
      pair.worst = std::max(pair.worst, (b - Eigen::Vector3d(a.x(), -a.y(), a.z())).norm());
    }
  }
  for (const auto& pair : pairs) {
    char measured[96];
    std::snprintf(measured, sizeof measured, " (joint by joint; mirrored tips within %.1e m over 50 configurations)",
                  pair.worst);
    report("mirror " + model.chains[pair.a].name + " / " + model.chains[pair.b].name +
               (pair.worst <= 1e-4 ? measured : ""),
           pair.worst <= 1e-4
               ? ""
               : "the mirrored tip is " + std::to_string(pair.worst) +
                     " m from the mirror image: check the mirror signs in the chain map "
                     "(+1 about y, -1 about x or z and along y), their offsets, and that the two limbs are mirror "
                     "images");
  }
  // Postures: each loads, and none collides with the robot itself.
  const auto files = detail::xml_files(resources.postures);
  if (resources.postures.empty() || files.empty())
    std::cout << "note  no posture files in '" << resources.postures << "' (tasks naming postures will not load)\n";
  std::optional<collision::CollisionModel<R>> collision;
  std::string no_collision;
  try {
    collision.emplace(model, resources.exclusions.empty() ? collision::adjacent_link_pairs(model.description)
                                                          : collision::read_collision_exclusions(model, resources));
  } catch (const std::exception& error) {
    no_collision = error.what();
  }
  if (!no_collision.empty()) std::cout << "note  postures not checked for self-collision: " << no_collision << '\n';
  if (resources.exclusions.empty() && no_collision.empty())
    std::cout << "note  no exclusions file: adjacent links only (write one with `taskmatrix exclusions`)\n";
  // Each posture is checked on top of the rest posture (rest.xml, when there is one), as tasks use them.
  JointVector<R> base = model.constant(0).cwiseMax(model.lower).cwiseMin(model.upper);
  if (std::find(files.begin(), files.end(), "rest.xml") != files.end()) {
    try {
      io::read_posture(model, resources.postures + "/rest.xml").apply_to(base);
    } catch (const std::exception&) {}  // reported below, with the other postures
  }
  for (const auto& file : files) {
    std::string problem;
    try {
      const auto posture = io::read_posture(model, resources.postures + "/" + file);
      if (collision) {
        JointVector<R> q = base;
        posture.apply_to(q);
        collision->update(q, BasePose{});
        std::vector<std::pair<int, int>> pairs;
        if (collision->self_collision(&pairs))
          problem = "in self-collision (" + collision->describe(pairs) +
                    "): fix the posture or the geometry, or exclude the pair with reason=\"user\" and a note";
      }
    } catch (const std::exception& error) {
      problem = error.what();
    }
    report("posture " + file, problem);
  }
  if (collision)
    for (const auto& spec : model.hands)
      failures += detail::check_hand(model, spec, collision->allowed(), base, report);
  else if (!model.hands.empty())
    std::cout << "note  hands not checked (their grasps need the collision model): " << no_collision << '\n';
  std::cout << (failures == 0 ? "all checks passed\n" : std::to_string(failures) + " check(s) failed\n");
  return failures;
}

namespace detail {
inline std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}
// The deepest link that every joint of `joints` hangs under (a hand's palm); -1 when none.
inline int palm_of(const RobotDescription& d, const std::vector<int>& joints) {
  auto ancestors = [&](int link) {  // the link, then its parent, ..., the root
    std::vector<int> up;
    while (link >= 0) {
      up.push_back(link);
      const int joint = d.links[static_cast<std::size_t>(link)].parent_joint;
      link = joint < 0 ? -1 : d.joints[static_cast<std::size_t>(joint)].parent_link;
    }
    return up;
  };
  std::vector<int> common = ancestors(d.joints[static_cast<std::size_t>(joints.front())].parent_link);
  for (int k : joints) {
    const auto up = ancestors(d.joints[static_cast<std::size_t>(k)].parent_link);
    common.erase(std::remove_if(common.begin(), common.end(),
                                [&](int l) { return std::find(up.begin(), up.end(), l) == up.end(); }),
                 common.end());
  }
  return common.empty() ? -1 : common.front();
}

// Where a hand joint `j` at `open` goes closed: 90 % of the way to its farther limit. A joint
// whose range is about even on both sides (within 10 %: it turns a finger, as a thumb's
// opposition does, rather than curling it) stays open, as does one without limits.
inline double closing(const JointDescription& j, double open) {
  if (!std::isfinite(j.lower) || !std::isfinite(j.upper)) return open;
  const double down = open - j.lower, up = j.upper - open;
  if (std::abs(up - down) <= 0.1 * std::max(up, down)) return open;
  return open + 0.9 * (up > down ? up : -down);
}

inline bool has_any(const std::string& text, std::initializer_list<const char*> words) {
  return std::any_of(words.begin(), words.end(), [&](const char* w) { return text.find(w) != std::string::npos; });
}
// 'l', 'r' or 0: the side a joint's name says ("left_...", "l_...", "..._l_...", "..._l").
inline char side_of(const std::string& name) {
  const std::string n = lowercase(name);
  if (n.find("left") != std::string::npos) return 'l';
  if (n.find("right") != std::string::npos) return 'r';
  auto tagged = [&](char c) {
    const std::string a = std::string(1, c) + "_", b = "_" + std::string(1, c) + "_", e = "_" + std::string(1, c);
    return n.rfind(a, 0) == 0 || n.find(b) != std::string::npos || (n.size() > 2 && n.compare(n.size() - 2, 2, e) == 0);
  };
  return tagged('l') ? 'l' : tagged('r') ? 'r' : 0;
}
// The standard role a joint's name says, or "".
inline std::string role_of(const std::string& name) {
  const std::string n = lowercase(name);
  if (has_any(n, {"hand", "gripper", "finger", "thumb", "index", "middle", "palm"})) return "hand";
  if (has_any(n, {"shoulder", "elbow", "wrist", "arm"})) return "arm";
  if (has_any(n, {"hip", "knee", "ankle", "leg", "foot"})) return "leg";
  if (has_any(n, {"neck", "head"})) return "head";
  if (has_any(n, {"torso", "waist", "spine", "chest"})) return "torso";
  return "";
}
// The other side's name of `name`, or "" when it names no side.
inline std::string partner_name(const std::string& name) {
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
           {"left", "right"}, {"right", "left"}, {"Left", "Right"}, {"Right", "Left"}}) {
    const auto at = name.find(a);
    if (at != std::string::npos) return name.substr(0, at) + b + name.substr(at + a.size());
  }
  if (name.rfind("l_", 0) == 0) return "r_" + name.substr(2);
  if (name.rfind("r_", 0) == 0) return "l_" + name.substr(2);
  return "";
}
/// True when the robot has one arm: joints whose names say an arm but no side, and none that say
/// a side (`shoulder_pan`, `elbow`, ..., as single-arm URDFs name them). Then its arm and hand
/// joints are the right arm and hand, whatever side a finger's name says (`finger_left`).
inline bool one_arm(const RobotDescription& d) {
  bool unsided = false;
  for (const auto& joint : d.joints) {
    if (joint.type == JointType::fixed || joint.follows() || role_of(joint.name) != "arm") continue;
    if (side_of(joint.name)) return false;
    unsided = true;
  }
  return unsided;
}

/// True when the URDF says the robot is bolted down: no floating or planar root joint, and the
/// root an empty link (no mass, no geometry) joined to the rest by fixed joints only, as published
/// arms write `<link name="world"/>` and a fixed joint to their base link.
inline bool bolted_down(const RobotDescription& d) {
  if (!d.base_joint.empty() || d.links.empty() || d.links.front().inertial.mass > 0 ||
      !d.links.front().collision.empty())
    return false;
  bool any = false;
  for (const auto& joint : d.joints) {
    if (joint.parent_link != 0) continue;
    if (joint.type != JointType::fixed) return false;
    any = true;
  }
  return any;
}

/// The chain map's `<base>`: where the root stands and, for a mobile base, its velocity limits.
inline void write_base(std::ostream& xml, const RobotDescription& d, double lowest, bool bolted) {
  if (bolted) {
    xml << "  <!-- bolted down: the root stands where the robot is fixed; set its height above the floor. -->\n";
    xml << "  <base root-link=\"" << d.links.front().name << "\" height=\"0\"/>\n";
    return;
  }
  xml << "  <!-- height: the root link's origin above the lowest link origin at zero; measure it standing. -->\n";
  xml << "  <base root-link=\"" << d.links.front().name << "\" height=\"" << std::max(0.0, -lowest)
      << "\" max-linear-velocity=\"0.5\" max-angular-velocity=\"1.0\"/>\n";
}

}  // namespace detail

/// Writes a first chain map for the URDF at `urdf` to `chain_map` and, beside it, a rest posture
/// (`postures/rest.xml`: every chained joint at 0, or the limit nearest it) unless one exists.
/// From the names of the actuated joints: chains of the standard vocabulary (leftarm, rightarm,
/// lefthand, righthand, leftleg, rightleg, head, torso) and the abstract singlearm, singlehand and
/// singleleg; mirror pairs (left/right, l_/r_ names) with their signs computed from the joint axes
/// at zero (a pitch axis keeps its sign, roll and yaw flip it); the base at the root link, its
/// height the root's above the lowest link origin, and a base chain unless the URDF bolts the
/// robot down (an empty root link fixed to the rest: then it has no mobile base). One arm whose
/// joints name no side is the right arm, its hand the right hand. What it could not decide is said
/// in the file and on standard output. Returns 0 when written.
inline int init_robot(const std::string& urdf, const io::UrdfOptions& options, const std::string& chain_map) {
  const RobotDescription d = io::read_urdf(urdf, FileLimits{}, options);
  // Link poses at zero, parents first.
  std::vector<Eigen::Isometry3d> pose(d.links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t l = 1; l < d.links.size(); ++l) {
    const auto& j = d.joints[static_cast<std::size_t>(d.links[l].parent_joint)];
    pose[l] = pose[static_cast<std::size_t>(j.parent_link)] * j.origin;
  }
  double lowest = 0;
  for (const auto& p : pose) lowest = std::min(lowest, p.translation().z());
  // Chains by role and side, in file order; what no rule names is listed.
  std::map<std::string, std::vector<int>> chains;
  std::vector<std::string> unplaced, followers;
  std::vector<std::string> order;
  const bool single = detail::one_arm(d);
  for (std::size_t k = 0; k < d.joints.size(); ++k) {
    const auto& j = d.joints[k];
    if (j.type == JointType::fixed) continue;
    if (j.follows()) {  // a mimic joint moves with its leader: no task drives it
      followers.push_back("joint " + j.name + " follows " + d.joints[static_cast<std::size_t>(j.mimic_joint)].name +
                          " (URDF mimic): in no chain, its leader moves it");
      continue;
    }
    const std::string role = detail::role_of(j.name);
    const char side = single && (role == "arm" || role == "hand") ? 'r' : detail::side_of(j.name);
    std::string chain;
    if (role == "head" || role == "torso")
      chain = role;
    else if (!role.empty() && side)
      chain = std::string(side == 'l' ? "left" : "right") + role;
    if (chain.empty()) {
      unplaced.push_back(j.name);
      continue;
    }
    if (!chains.count(chain)) order.push_back(chain);
    chains[chain].push_back(static_cast<int>(k));
  }
  // A hand of several joints gets a <hand>: its palm the deepest link all its joints hang under.
  std::map<std::string, int> palms;
  for (const auto& name : order)
    if (name.size() > 4 && name.compare(name.size() - 4, 4, "hand") == 0 && chains[name].size() > 1) {
      const int palm = detail::palm_of(d, chains[name]);
      if (palm >= 0) palms[name] = palm;
    }
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n<!-- Written by `taskmatrix init` from " << urdf
      << ": a start, from the joints' names.\n     Check the chains, the base and the limits, then run `taskmatrix "
         "check`"
      << " (docs/adding-a-robot.md). -->\n";
  char absolute[4096];
  const std::string urdf_path = ::realpath(urdf.c_str(), absolute) ? std::string(absolute) : urdf;
  xml << "<chain-map robot=\"" << d.name << "\" urdf=\"" << urdf_path << "\">\n";
  const bool bolted = detail::bolted_down(d);
  detail::write_base(xml, d, lowest, bolted);
  xml << "  <acceleration-limits default=\"8.0\"/>  <!-- rad/s^2 or m/s^2: set your robot's -->\n";
  std::vector<std::string> said;
  if (bolted)
    said.push_back("root link " + d.links.front().name +
                   " is empty and fixed to the robot (an arm bolted down): no "
                   "base chain, no mobile base");
  for (const auto& name : order) {
    const auto& joints = chains[name];
    xml << "  <chain name=\"" << name << "\"";
    if (name.rfind("left", 0) == 0) xml << " side=\"left\"";
    if (name.rfind("right", 0) == 0) xml << " side=\"right\"";
    const int tip = palms.count(name) ? palms[name]  // a hand's pose is its palm's
                                      : d.joints[static_cast<std::size_t>(joints.back())].child_link;
    xml << " tip-link=\"" << d.links[static_cast<std::size_t>(tip)].name << "\"\n         joints=\"";
    for (std::size_t k = 0; k < joints.size(); ++k)
      xml << (k ? " " : "") << d.joints[static_cast<std::size_t>(joints[k])].name;
    xml << "\"/>\n";
  }
  if (!bolted) xml << "  <chain name=\"base\" base=\"true\"/>\n";
  for (const auto& [name, palm] : palms) {
    std::ostringstream open, closed;
    for (int k : chains[name]) {
      const auto& j = d.joints[static_cast<std::size_t>(k)];
      const double at = std::min(std::max(0.0, j.lower), j.upper);
      open << (open.tellp() > 0 ? " " : "") << at;
      closed << (closed.tellp() > 0 ? " " : "") << detail::closing(j, at);
    }
    xml << "  <hand chain=\"" << name << "\" palm-link=\"" << d.links[static_cast<std::size_t>(palm)].name
        << "\"\n        open=\"" << open.str() << "\" closed=\"" << closed.str() << "\"/>\n";
    said.push_back("hand " + name +
                   ": <hand> proposed, open at 0, closed 90 % of the way to each joint's farther limit (a joint "
                   "whose range is even about 0 turns a finger rather than curling it: left open); `taskmatrix "
                   "check` grasps test objects with it");
  }
  for (const std::string part : {"arm", "hand", "leg"}) {
    const bool alone = single && part != "leg";  // the one arm and its hand have no partner
    if (chains.count("right" + part) && (chains.count("left" + part) || alone))
      xml << "  <abstract name=\"single" << part << "\" of=\"right" << part << (alone ? "" : " left" + part)
          << "\"/>\n";
  }
  if (single)
    said.push_back(
        "one arm, its joints' names saying no side: written as rightarm (its hand righthand) so that "
        "tasks for one arm find it");
  // Mirror pairs: the right joint's axis reflected in the robot's x-z plane against the left's.
  const Eigen::Vector3d flip(1, -1, 1);
  for (const auto& name : order) {
    const bool alone = single && (name == "rightarm" || name == "righthand");  // one arm: nothing to mirror
    if (name.rfind("right", 0) != 0 || alone) continue;
    for (int k : chains[name]) {
      const auto& right = d.joints[static_cast<std::size_t>(k)];
      const int other = d.find_joint(detail::partner_name(right.name)).value_or(-1);
      if (other < 0 || d.joints[static_cast<std::size_t>(other)].type != right.type) {
        said.push_back("no mirror partner for " + right.name);
        continue;
      }
      const auto& left = d.joints[static_cast<std::size_t>(other)];
      auto world_axis = [&](const JointDescription& j) {
        return (pose[static_cast<std::size_t>(j.parent_link)].linear() * j.origin.linear() * j.axis).normalized();
      };
      const Eigen::Vector3d reflected = flip.cwiseProduct(world_axis(right));
      const double along =
          world_axis(left).dot(right.type == JointType::revolute ? Eigen::Vector3d(-reflected) : reflected);
      if (std::abs(along) < 0.9) {
        said.push_back(right.name + " and " + left.name + " are not mirror images (axes): no mirror pair written");
        continue;
      }
      xml << "  <mirror right=\"" << right.name << "\" left=\"" << left.name << "\" sign=\"" << (along > 0 ? 1 : -1)
          << "\"/>\n";
    }
  }
  for (const auto& joint : unplaced) said.push_back("joint " + joint + " is in no chain: its name says no role");
  said.insert(said.end(), followers.begin(), followers.end());
  for (const auto& line : said) xml << "  <!-- " << line << " -->\n";
  xml << "</chain-map>\n";
  const auto slash = chain_map.find_last_of('/');
  const std::string here = slash == std::string::npos ? std::string(".") : chain_map.substr(0, slash);
  if (::mkdir(here.c_str(), 0755) != 0 && errno != EEXIST) throw LoadError(here, 0, "", "cannot make the folder");
  std::ofstream(chain_map) << xml.str();
  if (!std::ifstream(chain_map).good()) throw LoadError(chain_map, 0, "", "cannot write file");
  std::cout << chain_map << ": " << order.size() << " chains (";
  for (std::size_t k = 0; k < order.size(); ++k) std::cout << (k ? " " : "") << order[k];
  std::cout << ")\n";
  for (const auto& line : said) std::cout << "note  " << line << '\n';
  // The rest posture, beside the chain map: every chained joint at 0 (or its nearest limit).
  const std::string folder = here + "/postures";
  const std::string rest = folder + "/rest.xml";
  if (std::ifstream(rest).good()) {
    std::cout << "note  " << rest << " exists: left as it is\n";
    return 0;
  }
  if (::mkdir(folder.c_str(), 0755) != 0 && errno != EEXIST) throw LoadError(folder, 0, "", "cannot make the folder");
  std::ofstream out(rest);
  out << "<?xml version=\"1.0\"?>\n<!-- Written by `taskmatrix init`: every joint at 0 (or its nearest limit). Set "
         "your "
         "robot's rest. -->\n<posture name=\"rest\" chains=\"";
  for (std::size_t k = 0; k < order.size(); ++k) out << (k ? " " : "") << order[k];
  out << "\">\n";
  for (const auto& name : order)
    for (int k : chains[name]) {
      const auto& j = d.joints[static_cast<std::size_t>(k)];
      out << "  <joint name=\"" << j.name << "\" position=\"" << std::min(std::max(0.0, j.lower), j.upper) << "\"/>\n";
    }
  out << "</posture>\n";
  std::cout << rest << ": the rest posture, every joint at 0 or its nearest limit\n";
  return 0;
}

}  // namespace taskmatrix::tools
