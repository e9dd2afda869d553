#pragma once
/// \file allowed_collisions.hpp
/// The link pairs a self-collision check skips, and why. Plain data (no FCL), so the file reader
/// and the planner can share it without pulling in the collision library.

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/robot_description.hpp>

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace taskmatrix::collision {

/// Why a link pair is excluded from self-collision checks.
enum class AllowedReason : std::uint8_t {
  none,      ///< not excluded: the pair is checked
  adjacent,  ///< the links touch by construction (joined by a joint, or rigidly by fixed joints)
  always,    ///< in collision at the zero configuration and in nearly every random one
  never,     ///< never in collision in any random sample: excluded only to save time
  user,      ///< excluded by hand in the robot's file, with a note saying why (kept on regeneration)
};

/// The word used for `reason` in files and messages.
inline const char* to_string(AllowedReason reason) noexcept {
  switch (reason) {
    case AllowedReason::adjacent:
      return "adjacent";
    case AllowedReason::always:
      return "always";
    case AllowedReason::never:
      return "never";
    case AllowedReason::user:
      return "user";
    case AllowedReason::none:
      break;
  }
  return "none";
}

/// The reason called `word` ("adjacent", "always", "never"), or AllowedReason::none.
inline AllowedReason allowed_reason_from(std::string_view word) noexcept {
  if (word == "adjacent") return AllowedReason::adjacent;
  if (word == "always") return AllowedReason::always;
  if (word == "never") return AllowedReason::never;
  if (word == "user") return AllowedReason::user;
  return AllowedReason::none;
}

/// A symmetric link-pair table of exclusions, plus how the sampled part was made.
class AllowedCollisions {
public:
  /// One excluded pair, `a < b`, as link indices.
  struct Pair {
    int a = 0;                                   ///< lower link index
    int b = 0;                                   ///< higher link index
    AllowedReason reason = AllowedReason::none;  ///< why it is excluded
    /// Equality of all three members.
    friend bool operator==(const Pair& x, const Pair& y) noexcept {
      return x.a == y.a && x.b == y.b && x.reason == y.reason;
    }
  };

  /// An empty table (no link).
  AllowedCollisions() = default;
  /// A table for `link_count` links with nothing excluded.
  explicit AllowedCollisions(int link_count)
      : link_count_(link_count),
        table_(static_cast<std::size_t>(link_count) * static_cast<std::size_t>(link_count), AllowedReason::none) {}

  /// Number of links the table covers.
  int link_count() const noexcept { return link_count_; }

  /// Excludes the pair `a`, `b` (either order) for `reason`; an adjacent reason is never downgraded.
  void allow(int a, int b, AllowedReason reason) {
    check(a, b);
    auto& entry = at(a, b);
    if (entry == AllowedReason::adjacent && reason != AllowedReason::none) return;
    entry = reason;
    at(b, a) = reason;
  }

  /// Why the pair is excluded, or AllowedReason::none when it is checked.
  AllowedReason reason(int a, int b) const noexcept {
    if (a < 0 || b < 0 || a >= link_count_ || b >= link_count_) return AllowedReason::none;
    return table_[index(a, b)];
  }
  /// True when the pair is excluded from self-collision checks (a link is always excluded from itself).
  bool allowed(int a, int b) const noexcept { return a == b || reason(a, b) != AllowedReason::none; }

  /// Every excluded pair, ordered by (a, b).
  std::vector<Pair> pairs() const {
    std::vector<Pair> out;
    for (int a = 0; a < link_count_; ++a)
      for (int b = a + 1; b < link_count_; ++b)
        if (reason(a, b) != AllowedReason::none) out.push_back({a, b, reason(a, b)});
    return out;
  }
  /// Number of excluded pairs with `reason`.
  int count(AllowedReason reason) const noexcept {
    int n = 0;
    for (int a = 0; a < link_count_; ++a)
      for (int b = a + 1; b < link_count_; ++b) n += this->reason(a, b) == reason;
    return n;
  }

  /// Records why a `user` pair is excluded.
  void set_note(int a, int b, std::string note) {
    check(a, b);
    if (a > b) std::swap(a, b);
    for (auto& entry : notes_)
      if (entry.a == a && entry.b == b) {
        entry.text = std::move(note);
        return;
      }
    notes_.push_back({a, b, std::move(note)});
  }
  /// The note of a `user` pair, empty when there is none.
  std::string note(int a, int b) const {
    if (a > b) std::swap(a, b);
    for (const auto& entry : notes_)
      if (entry.a == a && entry.b == b) return entry.text;
    return {};
  }

  /// Random configurations the sampled reasons come from (0 when none were sampled).
  int samples = 0;
  /// Seed of the sampling.
  std::uint64_t seed = 0;

  /// Same links and same exclusions with the same reasons (the sampling settings are not compared).
  friend bool operator==(const AllowedCollisions& x, const AllowedCollisions& y) noexcept {
    return x.link_count_ == y.link_count_ && x.table_ == y.table_;
  }
  /// Not equal.
  friend bool operator!=(const AllowedCollisions& x, const AllowedCollisions& y) noexcept { return !(x == y); }

private:
  std::size_t index(int a, int b) const noexcept {
    return static_cast<std::size_t>(a) * static_cast<std::size_t>(link_count_) + static_cast<std::size_t>(b);
  }
  AllowedReason& at(int a, int b) noexcept { return table_[index(a, b)]; }
  void check(int a, int b) const {
    if (a < 0 || b < 0 || a >= link_count_ || b >= link_count_ || a == b)
      throw ModelError("allowed collision pair (" + std::to_string(a) + ", " + std::to_string(b) +
                       ") is not a pair of two different links of " + std::to_string(link_count_));
  }
  struct Note {
    int a, b;
    std::string text;
  };
  int link_count_ = 0;
  std::vector<AllowedReason> table_;
  std::vector<Note> notes_;
};

/// The adjacent pairs of a tree: links joined by a moving joint, where links joined by fixed
/// joints count as one rigid body (so a shoulder on the torso is adjacent to the pelvis the torso
/// is bolted to), links of one rigid body with each other, and the two ends of a compound joint
/// (consecutive joints at one point, such as a shoulder's pitch and roll).
inline AllowedCollisions adjacent_link_pairs(const RobotDescription& description) {
  const int n = static_cast<int>(description.links.size());
  AllowedCollisions allowed(n);
  // Rigid bodies: union-find over fixed joints.
  std::vector<int> body(static_cast<std::size_t>(n));
  std::iota(body.begin(), body.end(), 0);
  auto find = [&](int link) {
    while (body[static_cast<std::size_t>(link)] != link) link = body[static_cast<std::size_t>(link)];
    return link;
  };
  for (const auto& joint : description.joints)
    if (joint.type == JointType::fixed)
      body[static_cast<std::size_t>(find(joint.child_link))] = find(joint.parent_link);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (find(a) == find(b)) allowed.allow(a, b, AllowedReason::adjacent);
  auto join_bodies = [&](int parent_body, int child_body) {
    for (int a = 0; a < n; ++a) {
      if (find(a) != parent_body) continue;
      for (int b = 0; b < n; ++b)
        if (find(b) == child_body && a != b) allowed.allow(a, b, AllowedReason::adjacent);
    }
  };
  for (const auto& joint : description.joints) {
    if (joint.type == JointType::fixed) continue;
    join_bodies(find(joint.parent_link), find(joint.child_link));
    // A joint placed at its parent's own origin shares its point with the joint above: the two
    // form one compound joint (an elbow pitch-and-twist, a wrist), so the links on either side of
    // the whole group meet there by construction too.
    const JointDescription* current = &joint;
    while (current->origin.translation().norm() < 1e-9) {
      const int above = description.links[static_cast<std::size_t>(current->parent_link)].parent_joint;
      if (above < 0) break;
      current = &description.joints[static_cast<std::size_t>(above)];
      if (current->type == JointType::fixed) break;
      join_bodies(find(current->parent_link), find(joint.child_link));
    }
  }
  return allowed;
}

}  // namespace taskmatrix::collision
