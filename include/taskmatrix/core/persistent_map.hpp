#pragma once
/// \file persistent_map.hpp
/// PersistentMap<K, V>: an ordered map whose copies share structure, so that a copy costs one
/// pointer and a change to a copy costs what it touches (O(log n) nodes), not the whole map; and
/// PersistentStringMap<V>, the same found by a string's hash. The task matrix keeps every
/// snapshot's entries and indexes in these (docs/task-matrix.md).
///
/// It is a B+-tree of immutable nodes held by shared_ptr: a change copies the path from the root
/// to the leaf it changes (path copying) and shares every other node with the map it was copied
/// from. A map is a value: copying it and changing the copy never changes the original, and two
/// copies may be read from any number of threads at once (a change needs the map to itself).

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace taskmatrix {

/// The value type of a PersistentMap used as a set: the map stores no values at all.
struct NoValue {};

/// An ordered map of `K` to `V` with structure-sharing copies (see the file comment). `Compare`
/// orders the keys; `std::less<>` (the default) also looks up a `std::string` key by
/// `std::string_view` without making a string. Iteration is in key order.
template <class K, class V = NoValue, class Compare = std::less<>>
class PersistentMap {
  static constexpr bool kHasValue = !std::is_same_v<V, NoValue>;
  // Keys in a leaf: small plain keys and values (ids to pointers: a posting list) get wide
  // leaves, so that a walk over them (lists intersected) stays in few, contiguous ones, and a copy
  // is one memcpy. Others, and inner nodes (copying one copies its children's pointers), fewer.
  static constexpr bool kPlain = std::is_trivially_copyable_v<K> && sizeof(K) <= 8 &&
                                 std::is_trivially_copyable_v<V> && sizeof(V) <= 8;
  static constexpr std::uint32_t kLeafWidth = kPlain ? 256 : 32;
  static constexpr std::uint32_t kInnerWidth = 32;

  // A node keeps its keys in place (one cache line reaches its count and first keys): a leaf its
  // keys and values, an inner node each child's smallest key and the child. Unused slots hold
  // default values, so that they keep nothing alive. A plain leaf is one block sized to exactly
  // what it holds (nodes never change once made), so that the many short posting lists of a
  // matrix (a kind per task) cost what they hold, not a full node each.
  struct Node {
    std::uint32_t count = 0;
    bool leaf = true;
  };
  using NodePtr = std::shared_ptr<const Node>;
  struct Leaf : Node {  // not plain: fixed slots
    std::array<K, kLeafWidth> keys{};
    std::array<V, kLeafWidth> values{};
  };
  struct PlainLeaf : Node {};  // plain: followed by `count` keys, then (maps) `count` values
  static constexpr std::size_t kKeysAt = (sizeof(PlainLeaf) + alignof(K) - 1) / alignof(K) * alignof(K);
  static constexpr std::size_t values_at(std::uint32_t count) {
    return (kKeysAt + count * sizeof(K) + alignof(V) - 1) / alignof(V) * alignof(V);
  }
  struct Inner : Node {
    static constexpr std::uint32_t kCapacity = kInnerWidth;
    Inner() { this->leaf = false; }
    std::array<K, kInnerWidth> keys{};
    std::array<NodePtr, kInnerWidth> children{};
  };
  static const Inner& inner_of(const Node& node) { return static_cast<const Inner&>(node); }
  static const K* leaf_keys(const Node& node) {
    if constexpr (kPlain)
      return reinterpret_cast<const K*>(reinterpret_cast<const char*>(&node) + kKeysAt);
    else
      return static_cast<const Leaf&>(node).keys.data();
  }
  static const V* leaf_values(const Node& node) {
    if constexpr (kPlain)
      return reinterpret_cast<const V*>(reinterpret_cast<const char*>(&node) + values_at(node.count));
    else
      return static_cast<const Leaf&>(node).values.data();
  }
  static const K* keys_of(const Node& node) { return node.leaf ? leaf_keys(node) : inner_of(node).keys.data(); }
  // A new leaf of `count` keys, which `fill(keys, values)` writes (`values` unused for a set).
  template <class Fill>
  static NodePtr make_leaf(std::uint32_t count, Fill&& fill) {
    if constexpr (kPlain) {
      const std::size_t bytes = kHasValue ? values_at(count) + count * sizeof(V) : kKeysAt + count * sizeof(K);
      char* block = static_cast<char*>(::operator new(bytes));
      auto* leaf = new (block) PlainLeaf();
      leaf->count = count;
      fill(reinterpret_cast<K*>(block + kKeysAt), reinterpret_cast<V*>(block + values_at(count)));
      return NodePtr(static_cast<const Node*>(leaf), [](const Node* node) { ::operator delete(const_cast<Node*>(node)); });
    } else {
      auto leaf = std::make_shared<Leaf>();
      leaf->count = count;
      fill(leaf->keys.data(), leaf->values.data());
      return leaf;
    }
  }

public:
  using key_type = K;     ///< the keys
  using mapped_type = V;  ///< the values (NoValue for a set)

  /// An empty map.
  PersistentMap() = default;

  /// The number of keys.
  std::size_t size() const noexcept { return size_; }
  /// Whether there are none.
  bool empty() const noexcept { return size_ == 0; }

  /// The value of `key`, or nullptr (maps only).
  template <class Key>
  const V* find(const Key& key) const {
    static_assert(kHasValue, "a set has no values: use contains()");
    const Node* leaf = leaf_for(key);
    if (!leaf) return nullptr;
    const std::uint32_t i = lower(*leaf, key);
    return i < leaf->count && equal(leaf_keys(*leaf)[i], key) ? &leaf_values(*leaf)[i] : nullptr;
  }
  /// Whether `key` is in the map.
  template <class Key>
  bool contains(const Key& key) const {
    const Node* leaf = leaf_for(key);
    if (!leaf) return false;
    const std::uint32_t i = lower(*leaf, key);
    return i < leaf->count && equal(leaf_keys(*leaf)[i], key);
  }

  /// Sets `key` to `value`, adding it when it is not there; returns whether it was added.
  bool set(K key, V value = V()) {
    if (!root_) {
      root_ = make_leaf(1, [&](K* keys, V* values) {
        keys[0] = std::move(key);
        if constexpr (kHasValue) values[0] = std::move(value);
      });
      size_ = 1;
      return true;
    }
    bool added = false;
    auto [left, right] = insert(*root_, std::move(key), std::move(value), added);
    if (right) {
      auto top = std::make_shared<Inner>();
      top->keys[0] = keys_of(*left)[0];
      top->keys[1] = keys_of(*right)[0];
      top->children[0] = std::move(left);
      top->children[1] = std::move(right);
      top->count = 2;
      root_ = std::move(top);
    } else {
      root_ = std::move(left);
    }
    size_ += added ? 1 : 0;
    return added;
  }
  /// Removes `key`; returns whether it was there.
  template <class Key>
  bool erase(const Key& key) {
    if (!root_) return false;
    NodePtr next = remove(root_, key);
    if (next == root_) return false;
    root_ = std::move(next);
    size_ -= 1;
    return true;
  }

  /// An iterator over the keys (sets) or (key, value) pairs (maps), in key order.
  class const_iterator {
  public:
    using iterator_category = std::forward_iterator_tag;  ///< forward only
    using difference_type = std::ptrdiff_t;               ///< unused
    /// A key (sets) or a pair of references to a key and its value (maps).
    using value_type = std::conditional_t<kHasValue, std::pair<const K&, const V&>, const K&>;
    using reference = value_type;  ///< returned by value: the pair holds references
    using pointer = void;          ///< no operator->

    /// The end.
    const_iterator() = default;
    /// The key, or the key and its value.
    reference operator*() const {
      const Frame& f = stack_[depth_ - 1];
      if constexpr (kHasValue)
        return {leaf_keys(*f.node)[f.index], leaf_values(*f.node)[f.index]};
      else
        return leaf_keys(*f.node)[f.index];
    }
    /// The next key.
    const_iterator& operator++() {
      Frame& top = stack_[depth_ - 1];  // always a leaf
      if (++top.index < top.node->count) return *this;
      --depth_;
      while (depth_ > 0) {
        Frame& f = stack_[depth_ - 1];
        if (++f.index < f.node->count) {
          if (!f.node->leaf) descend(inner_of(*f.node).children[f.index].get());
          return *this;
        }
        --depth_;
      }
      return *this;
    }
    /// Post-increment.
    const_iterator operator++(int) {
      const_iterator was = *this;
      ++*this;
      return was;
    }
    /// Equality: the same place (every end is equal).
    friend bool operator==(const const_iterator& a, const const_iterator& b) noexcept {
      if (a.depth_ != b.depth_) return false;
      return a.depth_ == 0 || (a.stack_[a.depth_ - 1].node == b.stack_[b.depth_ - 1].node &&
                               a.stack_[a.depth_ - 1].index == b.stack_[b.depth_ - 1].index);
    }
    /// Inequality.
    friend bool operator!=(const const_iterator& a, const const_iterator& b) noexcept { return !(a == b); }

    /// Moves on to the first key not below `key` (the end when there is none), looking only at
    /// what lies ahead: walking a sorted list of keys through it costs what the walk skips, which
    /// is what intersecting sorted lists needs. A key behind the current one leaves it where it is.
    template <class Key>
    void seek(const Key& key) {
      if (depth_ == 0) return;
      Frame& leaf = stack_[depth_ - 1];
      const K* keys = leaf_keys(*leaf.node);
      if (!less(keys[leaf.node->count - 1], key)) {
        if (less(keys[leaf.index], key))  // in this leaf, ahead of here
          leaf.index = leaf.index + lower_in(keys + leaf.index, leaf.node->count - leaf.index, key);
        return;
      }
      // Up to the lowest inner node whose current child, or one ahead of it, holds `key` (the
      // root holds everything), then down again.
      --depth_;
      while (depth_ > 0) {
        Frame& f = stack_[depth_ - 1];
        const auto& keys = inner_of(*f.node).keys;
        const auto last = keys.begin() + f.node->count;
        auto after = keys.begin() + f.index + 1;  // a step or two ahead, usually: look in order
        while (after != last && !less(key, *after)) ++after;
        if (after != last || depth_ == 1) {
          f.index = static_cast<std::uint32_t>(after - keys.begin()) - 1;
          descend_to(inner_of(*f.node).children[f.index].get(), key);
          return;
        }
        --depth_;
      }
    }

  private:
    friend class PersistentMap;
    struct Frame {
      const Node* node;
      std::uint32_t index;
    };
    explicit const_iterator(const Node* root) {
      if (root) descend(root);
    }
    void push(const Node* node, std::uint32_t index) {
      // A level is added only when the root splits, which takes about kInnerWidth / 2 times as
      // many keys as the level below took: 10 levels hold more keys (16^9 leaves) than memory can.
      if (depth_ == stack_.size()) throw std::length_error("PersistentMap: the tree is too deep");
      stack_[depth_++] = Frame{node, index};
    }
    // Down from `node` to the first key not below `key`, which the path's range holds (or, past
    // the last key of the leaf reached, the first key after it).
    template <class Key>
    void descend_to(const Node* node, const Key& key) {
      while (!node->leaf) {
        const std::uint32_t i = child_for(*node, key);
        push(node, i);
        node = inner_of(*node).children[i].get();
      }
      const std::uint32_t i = lower(*node, key);
      push(node, std::min(i, node->count - 1));
      if (i == node->count) ++*this;  // past this leaf: the next one's first key
    }
    void descend(const Node* node) {
      for (;;) {
        push(node, 0);
        if (node->leaf) return;
        node = inner_of(*node).children[0].get();
      }
    }
    std::array<Frame, 10> stack_;  // the path from the root; only the first depth_ are set
    std::size_t depth_ = 0;
  };

  /// The first key.
  const_iterator begin() const { return const_iterator(root_.get()); }
  /// The end.
  const_iterator end() const { return const_iterator(); }
  /// The first key not below `key`, or the end.
  template <class Key>
  const_iterator lower_bound(const Key& key) const {
    const_iterator it = begin();
    it.seek(key);
    return it;
  }

  /// Calls `visit(key, value)` (maps) or `visit(key)` (sets) for each key in order, until it
  /// returns false; returns whether it went through them all. The quickest way through a map.
  template <class F>
  bool for_each_until(F&& visit) const {
    return !root_ || walk(*root_, visit);
  }

  /// Whether both hold the very same tree (a copy not changed since): true means equal contents.
  bool shares(const PersistentMap& other) const noexcept { return root_ == other.root_; }

private:
  template <class A, class B>
  static bool less(const A& a, const B& b) {
    return Compare()(a, b);
  }
  template <class A, class B>
  static bool equal(const A& a, const B& b) {
    return !less(a, b) && !less(b, a);
  }
  // The first slot of `node` whose key is not below `key`.
  template <class Key>
  static std::uint32_t lower(const Node& node, const Key& key) {
    return lower_in(keys_of(node), node.count, key);
  }
  // The first of `keys[0, count)` not below `key` (`count` when none). Plain keys are searched
  // without branches (a conditional move per halving), which wins over a mispredicted branch at
  // every step when the keys sought jump about, as intersected lists' ids do.
  template <class Key>
  static std::uint32_t lower_in(const K* keys, std::uint32_t count, const Key& key) {
    if constexpr (kPlain) {
      if (count == 0) return 0;
      const K* base = keys;
      for (std::uint32_t length = count; length > 1;) {
        const std::uint32_t half = length / 2;
        base = less(base[half - 1], key) ? base + half : base;
        length -= half;
      }
      return static_cast<std::uint32_t>(base - keys) + (less(*base, key) ? 1 : 0);
    } else {
      const K* it =
          std::lower_bound(keys, keys + count, key, [](const K& a, const Key& b) { return less(a, b); });
      return static_cast<std::uint32_t>(it - keys);
    }
  }
  // The child of an inner node whose range holds `key` (the last whose smallest key is not above
  // it; the first when `key` is below them all).
  template <class Key>
  static std::uint32_t child_for(const Node& node, const Key& key) {
    const K* keys = inner_of(node).keys.data();
    const K* it = std::upper_bound(keys, keys + node.count, key, [](const Key& a, const K& b) { return less(a, b); });
    return it == keys ? 0 : static_cast<std::uint32_t>(it - keys) - 1;
  }
  template <class F>
  static bool walk(const Node& node, F& visit) {
    if (!node.leaf) {
      for (std::uint32_t i = 0; i < node.count; ++i)
        if (!walk(*inner_of(node).children[i], visit)) return false;
      return true;
    }
    const K* keys = leaf_keys(node);
    for (std::uint32_t i = 0; i < node.count; ++i) {
      if constexpr (kHasValue) {
        if (!visit(keys[i], leaf_values(node)[i])) return false;
      } else {
        if (!visit(keys[i])) return false;
      }
    }
    return true;
  }
  template <class Key>
  const Node* leaf_for(const Key& key) const {
    const Node* node = root_.get();
    while (node && !node->leaf) node = inner_of(*node).children[child_for(*node, key)].get();
    return node;
  }

  // `leaf` with `key` and `value` put at slot `at`: the new leaf, and the right half when it split.
  static std::pair<NodePtr, NodePtr> leaf_insert(const Node& leaf, std::uint32_t at, K&& key, V&& value) {
    const std::uint32_t n = leaf.count;
    const K* keys = leaf_keys(leaf);
    const V* values = leaf_values(leaf);
    // Slots [from, to) of the n + 1 the leaf holds with the new key.
    auto fill = [&](std::uint32_t from, std::uint32_t to) {
      return [&, from, to](K* k, V* v) {
        for (std::uint32_t j = from; j < to; ++j) {
          const std::uint32_t d = j - from;
          if (j == at) {
            k[d] = std::move(key);
            if constexpr (kHasValue) v[d] = std::move(value);
          } else {
            const std::uint32_t s = j < at ? j : j - 1;
            k[d] = keys[s];
            if constexpr (kHasValue) v[d] = values[s];
          }
        }
      };
    };
    if (n < kLeafWidth) return {make_leaf(n + 1, fill(0, n + 1)), nullptr};
    const std::uint32_t half = (n + 1) / 2;
    NodePtr left = make_leaf(half, fill(0, half));
    NodePtr right = make_leaf(n + 1 - half, fill(half, n + 1));
    return {std::move(left), std::move(right)};
  }
  // `leaf` with the value at slot `at` replaced, or (`value` null) slot `at` taken out.
  static NodePtr leaf_change(const Node& leaf, std::uint32_t at, V* value) {
    const K* keys = leaf_keys(leaf);
    const V* values = leaf_values(leaf);
    const std::uint32_t n = value ? leaf.count : leaf.count - 1;
    return make_leaf(n, [&](K* k, V* v) {
      for (std::uint32_t d = 0; d < n; ++d) {
        const std::uint32_t s = value || d < at ? d : d + 1;
        k[d] = keys[s];
        if constexpr (kHasValue) v[d] = value && d == at ? std::move(*value) : values[s];
      }
    });
  }

  // Puts `key` and `child` at slot `at` of a copy of inner node `node`: the copy, and the right
  // half when it split (a full node splits into two halves).
  template <class N, class Item>
  static std::pair<NodePtr, NodePtr> place(const N& node, std::uint32_t at, K&& key, Item&& item,
                                           std::array<std::decay_t<Item>, N::kCapacity> N::*items) {
    constexpr std::uint32_t kWidth = N::kCapacity;
    if (node.count < kWidth) {
      auto copy = std::make_shared<N>(node);
      for (std::uint32_t j = node.count; j > at; --j) {
        copy->keys[j] = std::move(copy->keys[j - 1]);
        ((*copy).*items)[j] = std::move(((*copy).*items)[j - 1]);
      }
      copy->keys[at] = std::move(key);
      ((*copy).*items)[at] = std::move(item);
      copy->count += 1;
      return {std::move(copy), nullptr};
    }
    auto left = std::make_shared<N>(), right = std::make_shared<N>();
    constexpr std::uint32_t half = (kWidth + 1) / 2;
    for (std::uint32_t j = 0; j <= kWidth; ++j) {
      N& to = j < half ? *left : *right;
      const std::uint32_t k = j < half ? j : j - half;
      if (j == at) {
        to.keys[k] = std::move(key);
        (to.*items)[k] = std::move(item);
      } else {
        const std::uint32_t from = j < at ? j : j - 1;
        to.keys[k] = node.keys[from];
        (to.*items)[k] = (node.*items)[from];
      }
    }
    left->count = half;
    right->count = kWidth + 1 - half;
    return {std::move(left), std::move(right)};
  }

  // `node` with `key` set: the new node, and the right half when it split.
  static std::pair<NodePtr, NodePtr> insert(const Node& node, K&& key, V&& value, bool& added) {
    const std::uint32_t at = node.leaf ? lower(node, key) : child_for(node, key);
    if (node.leaf) {
      if (at < node.count && equal(leaf_keys(node)[at], key)) return {leaf_change(node, at, &value), nullptr};
      added = true;
      return leaf_insert(node, at, std::move(key), std::move(value));
    }
    const Inner& inner = inner_of(node);
    auto [left, right] = insert(*inner.children[at], std::move(key), std::move(value), added);
    auto copy = std::make_shared<Inner>(inner);
    copy->keys[at] = keys_of(*left)[0];
    copy->children[at] = std::move(left);
    if (!right) return {std::move(copy), nullptr};
    K first = keys_of(*right)[0];
    return place(*copy, at + 1, std::move(first), std::move(right), &Inner::children);
  }

  // Takes slot `at` out of a copy of inner node `node`, the vacated last slot reset.
  template <class N, class Item>
  static NodePtr take(const N& node, std::uint32_t at, std::array<Item, N::kCapacity> N::*items) {
    auto copy = std::make_shared<N>(node);
    for (std::uint32_t j = at; j + 1 < node.count; ++j) {
      copy->keys[j] = std::move(copy->keys[j + 1]);
      ((*copy).*items)[j] = std::move(((*copy).*items)[j + 1]);
    }
    copy->count -= 1;
    copy->keys[copy->count] = K();
    ((*copy).*items)[copy->count] = Item();
    return copy;
  }

  // `node` without `key`: itself when `key` is not there, nullptr when nothing is left. An inner
  // node left with one child is replaced by that child (leaves need not be at one depth).
  template <class Key>
  static NodePtr remove(const NodePtr& node, const Key& key) {
    if (node->leaf) {
      const std::uint32_t i = lower(*node, key);
      if (i >= node->count || !equal(leaf_keys(*node)[i], key)) return node;
      if (node->count == 1) return nullptr;
      return leaf_change(*node, i, nullptr);
    }
    const Inner& inner = inner_of(*node);
    const std::uint32_t i = child_for(inner, key);
    NodePtr child = remove(inner.children[i], key);
    if (child == inner.children[i]) return node;
    if (!child) {
      if (inner.count <= 2) return inner.count == 2 ? inner.children[1 - i] : nullptr;
      return take(inner, i, &Inner::children);
    }
    if (inner.count == 1) return child;
    auto copy = std::make_shared<Inner>(inner);
    copy->keys[i] = keys_of(*child)[0];
    copy->children[i] = std::move(child);
    return copy;
  }

  NodePtr root_;
  std::size_t size_ = 0;
};

/// A PersistentMap used as an ordered set of `K`.
template <class K, class Compare = std::less<>>
using PersistentSet = PersistentMap<K, NoValue, Compare>;

/// A map from strings to `V` with structure-sharing copies, found by the string's hash: a lookup
/// hashes once and compares integers down the tree, then the one string, where an ordered map of
/// strings compares strings at every level. Not iterable in any useful order (use PersistentMap
/// for that).
template <class V>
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
    if (!others.empty()) slot.others = std::make_shared<const std::vector<std::pair<std::string, V>>>(std::move(others));
    by_hash_.set(h, std::move(slot));
    --size_;
    return true;
  }

private:
  static std::uint64_t hash(std::string_view key) noexcept { return std::hash<std::string_view>()(key); }
  PersistentMap<std::uint64_t, Slot> by_hash_;
  std::size_t size_ = 0;
};

}  // namespace taskmatrix
