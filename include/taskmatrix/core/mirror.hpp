#pragma once
/// \file mirror.hpp
/// The mirror map: which joint of one limb corresponds to which joint of the other, with what sign,
/// so a motion authored for the right arm plays on the left.

#include <taskmatrix/core/chain_table.hpp>
#include <taskmatrix/core/error.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace taskmatrix {

/// Joint correspondence and sign between mirrored limbs, and the chain pairs it induces.
class MirrorMap {
public:
  /// An empty map for `dof` joints (every joint is its own partner-less self).
  explicit MirrorMap(int dof = 0)
      : partner_(static_cast<std::size_t>(dof), -1),
        sign_(static_cast<std::size_t>(dof), 1.0),
        offset_(static_cast<std::size_t>(dof), 0.0) {}

  /// Declares `a` and `b` mirror partners: q_b = sign * q_a + offset, so q_a = sign * q_b - sign *
  /// offset. The offset is for limbs mounted so that one joint's zero is not the other's mirror
  /// image (a different mounting rotation); it applies to positions, not to velocities.
  void add_pair(int a, int b, double sign, double offset = 0) {
    check(a);
    check(b);
    if (a == b) throw ModelError("mirror map: a joint cannot be its own mirror partner");
    if (partner_[static_cast<std::size_t>(a)] >= 0 || partner_[static_cast<std::size_t>(b)] >= 0)
      throw ModelError("mirror map: joint already has a mirror partner");
    if (sign != 1.0 && sign != -1.0) throw ModelError("mirror map: sign must be 1 or -1");
    if (!std::isfinite(offset)) throw ModelError("mirror map: the offset must be a finite number");
    partner_[static_cast<std::size_t>(a)] = b;
    partner_[static_cast<std::size_t>(b)] = a;
    sign_[static_cast<std::size_t>(a)] = sign_[static_cast<std::size_t>(b)] = sign;
    offset_[static_cast<std::size_t>(a)] = offset;
    offset_[static_cast<std::size_t>(b)] = -sign * offset;
  }

  /// The partner of `joint`, or -1.
  int partner(int joint) const {
    check(joint);
    return partner_[static_cast<std::size_t>(joint)];
  }
  /// The sign between `joint` and its partner (1 when it has none).
  double sign(int joint) const {
    check(joint);
    return sign_[static_cast<std::size_t>(joint)];
  }
  /// What is added to sign(joint) * q(joint) to give the partner's position (0 when it has none).
  double offset(int joint) const {
    check(joint);
    return offset_[static_cast<std::size_t>(joint)];
  }
  /// Number of joints the map covers.
  int size() const noexcept { return static_cast<int>(partner_.size()); }

  /// The chain whose joints are exactly the partners of `chain`'s joints, if there is one.
  std::optional<ChainId> mirror_chain(const ChainTable& table, ChainId chain) const {
    const auto& joints = table[chain].joints;
    if (joints.empty()) return std::nullopt;
    std::vector<int> image;
    for (int joint : joints) {
      const int p = partner(joint);
      if (p < 0) return std::nullopt;
      image.push_back(p);
    }
    for (int c = 0; c < table.size(); ++c) {
      const auto& other = table[static_cast<ChainId>(c)].joints;
      if (other.size() == image.size() && std::is_permutation(other.begin(), other.end(), image.begin()))
        return static_cast<ChainId>(c);
    }
    return std::nullopt;
  }

  /// The mirror image of a set of chains; throws ModelError naming a chain that has no mirror.
  ChainSet mirror_chains(const ChainTable& table, ChainSet chains) const {
    ChainSet out;
    chains.for_each([&](ChainId id) {
      auto image = mirror_chain(table, id);
      if (!image) throw ModelError("chain '" + table[id].name + "' has no mirror image on this robot");
      out.insert(*image);
    });
    return out;
  }

  /// Writes into `out` the mirror image of the positions `in` holds for `joints`: out[partner(j)] =
  /// sign(j) * in[j] + offset(j). Entries of `out` for other joints are left as they are.
  /// Allocation-free.
  template <class In, class Out>
  void apply(const std::vector<int>& joints, const Eigen::MatrixBase<In>& in, Eigen::MatrixBase<Out>& out) const {
    for (int joint : joints) {
      const int p = partner(joint);
      if (p < 0) throw ModelError("mirror map: joint " + std::to_string(joint) + " has no mirror partner");
      out(p) = static_cast<typename Out::Scalar>(sign_[static_cast<std::size_t>(joint)]) * in(joint) +
               static_cast<typename Out::Scalar>(offset_[static_cast<std::size_t>(joint)]);
    }
  }

private:
  void check(int joint) const {
    if (joint < 0 || joint >= size())
      throw ModelError("mirror map: joint index " + std::to_string(joint) + " out of range");
  }
  std::vector<int> partner_;
  std::vector<double> sign_;
  std::vector<double> offset_;
};

}  // namespace taskmatrix
