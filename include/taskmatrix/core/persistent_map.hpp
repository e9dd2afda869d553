#pragma once
/// \file persistent_map.hpp
/// PersistentMap<K, V>: an ordered map whose copies share structure, so that a copy costs one
/// pointer and a change to a copy costs what it touches (O(log n) nodes), not the whole map. The
/// task matrix keeps every snapshot's entries and indexes in these (docs/task-matrix.md).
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
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace taskmatrix {

/// The value type of a PersistentMap used as a set: the map stores no values at all.
struct NoValue {};

/// An ordered map of `K` to `V` with structure-sharing copies (see the file comment). `Compare`
/// orders the keys; `std::less<>` (the default) also looks up a `std::string` key by
/// `std::string_view` without making a string. Iteration is in key order.
template <class K, class V = NoValue, class Compare = std::less<>>
class PersistentMap {
  static constexpr bool kHasValue = !std::is_same_v<V, NoValue>;
  // Keys in a node: small keys (ids) get wide nodes, so that a walk over them stays in few.
  static constexpr std::uint32_t kWidth = std::is_trivially_copyable_v<K> && sizeof(K) <= 8 ? 64 : 32;

  // A node keeps its keys in place (one cache line reaches its count and first keys): a leaf its
  // keys and values, an inner node each child's smallest key and the child. Unused slots hold
  // default values, so that they keep nothing alive.
  struct Node {
    std::uint32_t count = 0;
    bool leaf = true;
    std::array<K, kWidth> keys{};
  };
  using NodePtr = std::shared_ptr<const Node>;
  struct Leaf : Node {
    std::array<V, kWidth> values{};
  };
  struct Inner : Node {
    Inner() { this->leaf = false; }
    std::array<NodePtr, kWidth> children{};
  };
  static const Leaf& leaf_of(const Node& node) { return static_cast<const Leaf&>(node); }
  static const Inner& inner_of(const Node& node) { return static_cast<const Inner&>(node); }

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
    return i < leaf->count && equal(leaf->keys[i], key) ? &leaf_of(*leaf).values[i] : nullptr;
  }
  /// Whether `key` is in the map.
  template <class Key>
  bool contains(const Key& key) const {
    const Node* leaf = leaf_for(key);
    if (!leaf) return false;
    const std::uint32_t i = lower(*leaf, key);
    return i < leaf->count && equal(leaf->keys[i], key);
  }

  /// Sets `key` to `value`, adding it when it is not there; returns whether it was added.
  bool set(K key, V value = V()) {
    if (!root_) {
      auto leaf = std::make_shared<Leaf>();
      leaf->keys[0] = std::move(key);
      if constexpr (kHasValue) leaf->values[0] = std::move(value);
      leaf->count = 1;
      root_ = std::move(leaf);
      size_ = 1;
      return true;
    }
    bool added = false;
    auto [left, right] = insert(*root_, std::move(key), std::move(value), added);
    if (right) {
      auto top = std::make_shared<Inner>();
      top->keys[0] = left->keys[0];
      top->keys[1] = right->keys[0];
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
        return {f.node->keys[f.index], leaf_of(*f.node).values[f.index]};
      else
        return f.node->keys[f.index];
    }
    /// The next key.
    const_iterator& operator++() {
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
      if (!less(leaf.node->keys[leaf.node->count - 1], key)) {
        leaf.index = std::max(leaf.index, lower(*leaf.node, key));
        return;
      }
      // Up to the lowest inner node whose current child, or one ahead of it, holds `key` (the
      // root holds everything), then down again.
      --depth_;
      while (depth_ > 0) {
        Frame& f = stack_[depth_ - 1];
        const auto& keys = f.node->keys;
        const auto last = keys.begin() + f.node->count;
        const auto after = std::upper_bound(keys.begin() + f.index + 1, last, key,
                                            [](const Key& a, const K& b) { return less(a, b); });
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
      // A level is added only when the root splits, which takes more than kWidth / 2 times as
      // many keys as the level below: 16 levels hold more keys than memory can.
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
    std::array<Frame, 16> stack_;  // the path from the root; only the first depth_ are set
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
    const auto it = std::lower_bound(node.keys.begin(), node.keys.begin() + node.count, key,
                                     [](const K& a, const Key& b) { return less(a, b); });
    return static_cast<std::uint32_t>(it - node.keys.begin());
  }
  // The child of an inner node whose range holds `key` (the last whose smallest key is not above
  // it; the first when `key` is below them all).
  template <class Key>
  static std::uint32_t child_for(const Node& node, const Key& key) {
    const auto it = std::upper_bound(node.keys.begin(), node.keys.begin() + node.count, key,
                                     [](const Key& a, const K& b) { return less(a, b); });
    return it == node.keys.begin() ? 0 : static_cast<std::uint32_t>(it - node.keys.begin()) - 1;
  }
  template <class Key>
  const Node* leaf_for(const Key& key) const {
    const Node* node = root_.get();
    while (node && !node->leaf) node = inner_of(*node).children[child_for(*node, key)].get();
    return node;
  }

  // Puts `key` (and `item`: a value in a leaf, a child in an inner node) at slot `at` of a copy of
  // `node`: the copy, and the right half when it split (a full node splits into two halves).
  template <class N, class Item>
  static std::pair<NodePtr, NodePtr> place(const N& node, std::uint32_t at, K&& key, Item&& item,
                                           std::array<std::decay_t<Item>, kWidth> N::*items) {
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
      const Leaf& leaf = leaf_of(node);
      if (at < leaf.count && equal(leaf.keys[at], key)) {
        auto copy = std::make_shared<Leaf>(leaf);
        if constexpr (kHasValue) copy->values[at] = std::move(value);
        return {std::move(copy), nullptr};
      }
      added = true;
      return place(leaf, at, std::move(key), std::move(value), &Leaf::values);
    }
    const Inner& inner = inner_of(node);
    auto [left, right] = insert(*inner.children[at], std::move(key), std::move(value), added);
    auto copy = std::make_shared<Inner>(inner);
    copy->keys[at] = left->keys[0];
    copy->children[at] = std::move(left);
    if (!right) return {std::move(copy), nullptr};
    K first = right->keys[0];
    return place(*copy, at + 1, std::move(first), std::move(right), &Inner::children);
  }

  // Takes slot `at` out of a copy of `node`, the vacated last slot reset.
  template <class N, class Item>
  static NodePtr take(const N& node, std::uint32_t at, std::array<Item, kWidth> N::*items) {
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
      if (i >= node->count || !equal(node->keys[i], key)) return node;
      if (node->count == 1) return nullptr;
      return take(leaf_of(*node), i, &Leaf::values);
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
    copy->keys[i] = child->keys[0];
    copy->children[i] = std::move(child);
    return copy;
  }

  NodePtr root_;
  std::size_t size_ = 0;
};

/// A PersistentMap used as an ordered set of `K`.
template <class K, class Compare = std::less<>>
using PersistentSet = PersistentMap<K, NoValue, Compare>;

}  // namespace taskmatrix
