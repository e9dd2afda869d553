#pragma once
/// \file persistent_string_map.hpp
/// PersistentStringMap<V>: a map from strings with structure-sharing copies (a PersistentMap of
/// the strings' hashes), for the task matrix's lookups by name (its name table, its posting
/// lists by key, the references between entries).

#include <taskmatrix/core/persistent_map.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace taskmatrix {

/// A map from strings to `V` with structure-sharing copies, found by the string's hash: a lookup
/// hashes once and compares integers down the tree, then the one string, where an ordered map of
/// strings compares strings at every level. Not iterable in any useful order (use PersistentMap
/// for that). `Hash` hashes a `std::string_view`; keys whose hashes collide share a slot, and are
/// told apart by comparing them.
template <class V, class Hash = std::hash<std::string_view>>
class PersistentStringMap {
  // The keys of one hash: the first in place, any other (almost never one) beside it.
  struct Slot {
    std::string key;
    V value;
    std::shared_ptr<const std::vector<std::pair<std::string, V>>> others;
  };

public:
  using key_type = std::string;  ///< the keys
  using mapped_type = V;         ///< the values

  /// The number of keys.
  std::size_t size() const noexcept { return size_; }
  /// Whether there are none.
  bool empty() const noexcept { return size_ == 0; }

  /// The value of `key`, or nullptr.
  const V* find(std::string_view key) const {
    const Slot* slot = by_hash_.find(hash(key));
    if (!slot) return nullptr;
    if (slot->key == key) return &slot->value;
    if (slot->others)
      for (const auto& [other, value] : *slot->others)
        if (other == key) return &value;
    return nullptr;
  }
  /// The value of `key`, to change in place, or nullptr (see PersistentMap::find_mut()).
  V* find_mut(std::string_view key) {
    Slot* slot = by_hash_.find_mut(hash(key));  // nullptr, without copying, when the hash is not there
    if (!slot) return nullptr;
    if (slot->key == key) return &slot->value;
    if (!slot->others) return nullptr;
    const auto it =
        std::find_if(slot->others->begin(), slot->others->end(), [&](const auto& o) { return o.first == key; });
    if (it == slot->others->end()) return nullptr;
    const auto at = it - slot->others->begin();
    auto others = std::make_shared<std::vector<std::pair<std::string, V>>>(*slot->others);  // shared: copy
    slot->others = others;
    return &(*others)[static_cast<std::size_t>(at)].second;
  }
  /// Sets `key` to `value`, adding it when it is not there; returns whether it was added.
  bool set(std::string key, V value) {
    const std::uint64_t h = hash(key);
    const Slot* found = by_hash_.find(h);
    if (!found) {
      by_hash_.set(h, Slot{std::move(key), std::move(value), nullptr});
      ++size_;
      return true;
    }
    Slot slot = *found;
    bool added = false;
    if (slot.key == key) {
      slot.value = std::move(value);
    } else {
      auto others = slot.others ? *slot.others : std::vector<std::pair<std::string, V>>();
      const auto it = std::find_if(others.begin(), others.end(), [&](const auto& o) { return o.first == key; });
      added = it == others.end();
      if (added)
        others.emplace_back(std::move(key), std::move(value));
      else
        it->second = std::move(value);
      slot.others = std::make_shared<const std::vector<std::pair<std::string, V>>>(std::move(others));
    }
    by_hash_.set(h, std::move(slot));
    size_ += added ? 1 : 0;
    return added;
  }
  /// Removes `key`; returns whether it was there.
  bool erase(std::string_view key) {
    const std::uint64_t h = hash(key);
    const Slot* found = by_hash_.find(h);
    if (!found) return false;
    auto others = found->others ? *found->others : std::vector<std::pair<std::string, V>>();
    Slot slot;
    if (found->key == key) {
      if (others.empty()) {
        by_hash_.erase(h);
        --size_;
        return true;
      }
      slot.key = std::move(others.front().first);
      slot.value = std::move(others.front().second);
      others.erase(others.begin());
    } else {
      const auto it = std::find_if(others.begin(), others.end(), [&](const auto& o) { return o.first == key; });
      if (it == others.end()) return false;
      others.erase(it);
      slot.key = found->key;
      slot.value = found->value;
    }
    if (!others.empty())
      slot.others = std::make_shared<const std::vector<std::pair<std::string, V>>>(std::move(others));
    by_hash_.set(h, std::move(slot));
    --size_;
    return true;
  }

private:
  static std::uint64_t hash(std::string_view key) noexcept { return static_cast<std::uint64_t>(Hash()(key)); }
  PersistentMap<std::uint64_t, Slot> by_hash_;
  std::size_t size_ = 0;
};

}  // namespace taskmatrix
