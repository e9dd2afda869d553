#pragma once
/// \file chain_set.hpp
/// ChainSet: a set of kinematic chains as one 64-bit word, cheap enough to test and claim every tick.

#include <cstdint>

namespace taskmatrix {

/// Index of a specific chain in a robot's chain table.
using ChainId = std::uint8_t;

/// Most specific chains one robot can declare (the width of ChainSet).
inline constexpr int max_chains = 64;

/// A set of specific chains, stored as a bitset so that admission and release are single
/// AND/OR instructions with no allocation.
class ChainSet {
public:
  /// The empty set.
  constexpr ChainSet() noexcept = default;
  /// The set holding exactly `chain`.
  static constexpr ChainSet of(ChainId chain) noexcept { return ChainSet(std::uint64_t{1} << chain); }
  /// The set whose bits are `bits` (bit i is chain i).
  static constexpr ChainSet from_bits(std::uint64_t bits) noexcept { return ChainSet(bits); }

  /// True when `chain` is a member.
  constexpr bool contains(ChainId chain) const noexcept { return (bits_ >> chain) & 1u; }
  /// True when every member of `other` is a member.
  constexpr bool contains(ChainSet other) const noexcept { return (bits_ & other.bits_) == other.bits_; }
  /// True when the two sets share a member.
  constexpr bool intersects(ChainSet other) const noexcept { return (bits_ & other.bits_) != 0; }
  /// True when the set has no member.
  constexpr bool empty() const noexcept { return bits_ == 0; }
  /// Number of members.
  constexpr int size() const noexcept { return __builtin_popcountll(bits_); }
  /// The raw bits (bit i is chain i).
  constexpr std::uint64_t bits() const noexcept { return bits_; }

  /// Adds `chain`.
  constexpr ChainSet& insert(ChainId chain) noexcept {
    bits_ |= std::uint64_t{1} << chain;
    return *this;
  }
  /// Removes `chain`.
  constexpr ChainSet& erase(ChainId chain) noexcept {
    bits_ &= ~(std::uint64_t{1} << chain);
    return *this;
  }

  /// Union.
  friend constexpr ChainSet operator|(ChainSet a, ChainSet b) noexcept { return ChainSet(a.bits_ | b.bits_); }
  /// Intersection.
  friend constexpr ChainSet operator&(ChainSet a, ChainSet b) noexcept { return ChainSet(a.bits_ & b.bits_); }
  /// Difference: members of `a` that are not in `b`.
  friend constexpr ChainSet operator-(ChainSet a, ChainSet b) noexcept { return ChainSet(a.bits_ & ~b.bits_); }
  /// In-place union.
  constexpr ChainSet& operator|=(ChainSet b) noexcept {
    bits_ |= b.bits_;
    return *this;
  }
  /// In-place difference.
  constexpr ChainSet& operator-=(ChainSet b) noexcept {
    bits_ &= ~b.bits_;
    return *this;
  }
  /// Equality.
  friend constexpr bool operator==(ChainSet a, ChainSet b) noexcept { return a.bits_ == b.bits_; }
  /// Inequality.
  friend constexpr bool operator!=(ChainSet a, ChainSet b) noexcept { return a.bits_ != b.bits_; }

  /// Calls `f(ChainId)` for every member, in increasing order.
  template <class F>
  constexpr void for_each(F&& f) const {
    for (std::uint64_t rest = bits_; rest != 0; rest &= rest - 1) f(static_cast<ChainId>(__builtin_ctzll(rest)));
  }

private:
  constexpr explicit ChainSet(std::uint64_t bits) noexcept : bits_(bits) {}
  std::uint64_t bits_ = 0;
};

}  // namespace taskmatrix
