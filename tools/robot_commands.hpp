#pragma once
// The `taskmatrix exclusions` and `taskmatrix check` commands: what a user needs to bring a robot
// of their own (any URDF and chain map) to the library, installed with the program.
//   taskmatrix exclusions --urdf U --chains C [--package-path D]... -o FILE [--samples N] [--seed S]
//   taskmatrix check --urdf U --chains C [--package-path D]... [--robot-dir D] [--exclusions FILE]
// (or --robot humanoid26|dualarm for the robots the install ships).
#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/core/robot_resources.hpp>
#include <taskmatrix/io/posture_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <dirent.h>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <string>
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
/// (`resources.exclusions`, or adjacent links only when it names none).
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
  for (const auto& pair : pairs)
    report("mirror " + model.chains[pair.a].name + " / " + model.chains[pair.b].name,
           pair.worst <= 1e-4
               ? ""
               : "the mirrored tip is " + std::to_string(pair.worst) +
                     " m from the mirror image: check the mirror signs in the chain map "
                     "(+1 about y, -1 about x or z and along y) and that the two limbs are mirror images");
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
  std::cout << (failures == 0 ? "all checks passed\n" : std::to_string(failures) + " check(s) failed\n");
  return failures;
}

}  // namespace taskmatrix::tools
