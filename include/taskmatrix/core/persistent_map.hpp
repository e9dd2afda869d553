#pragma once
/// \file persistent_map.hpp
/// PersistentMap<K, V>: an ordered map whose copies share structure, so that a copy costs one
/// pointer and a change to a copy costs what it touches (O(log n) nodes), not the whole map. The
/// task matrix keeps every snapshot's entries and indexes in these (docs/task-matrix.md);
/// persistent_string_map.hpp has the same found by a string's hash.
///
/// It is a B+-tree of immutable nodes held by shared_ptr: a change copies the path from the root
/// to the leaf it changes (path copying) and shares every other node with the map it was copied
/// from. A map is a value: copying it and changing the copy never changes the original, and two
/// copies may be read from any number of threads at once (a change needs the map to itself).

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <new>
#include <stdexcept>
#include <type_traits>
#include <utility>

// Whether ThreadSanitizer instruments this build (GCC says so one way, Clang another).
#if defined(__SANITIZE_THREAD__)
#define TASKMATRIX_PERSISTENT_MAP_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define TASKMATRIX_PERSISTENT_MAP_TSAN 1
#endif
#endif
#ifndef TASKMATRIX_PERSISTENT_MAP_TSAN
#define TASKMATRIX_PERSISTENT_MAP_TSAN 0
#endif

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
  static constexpr bool kPlain =
      std::is_trivially_copyable_v<K> && sizeof(K) <= 8 && std::is_trivially_copyable_v<V> && sizeof(V) <= 8;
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
  struct PlainLeaf : Node {  // plain: followed by `capacity` keys, then (maps) `capacity` values
    std::uint32_t capacity = 0;
  };
  static constexpr std::size_t kKeysAt = (sizeof(PlainLeaf) + alignof(K) - 1) / alignof(K) * alignof(K);
  static constexpr std::size_t values_at(std::uint32_t capacity) {
    return (kKeysAt + capacity * sizeof(K) + alignof(V) - 1) / alignof(V) * alignof(V);
  }
  struct Inner : Node {
    Inner() { this->leaf = false; }
    std::array<K, kInnerWidth> keys{};
    std::array<NodePtr, kInnerWidth> children{};
  };
  static const Inner& inner_of(const Node& node) { return static_cast<const Inner&>(node); }
  static std::uint32_t capacity_of(const Node& node) {
    if constexpr (kPlain)
      return static_cast<const PlainLeaf&>(node).capacity;
    else
      return kLeafWidth;
  }
  static const K* leaf_keys(const Node& node) {
    if constexpr (kPlain)
      return reinterpret_cast<const K*>(reinterpret_cast<const char*>(&node) + kKeysAt);
    else
      return static_cast<const Leaf&>(node).keys.data();
  }
  static const V* leaf_values(const Node& node) {
    if constexpr (kPlain)
      return reinterpret_cast<const V*>(reinterpret_cast<const char*>(&node) + values_at(capacity_of(node)));
    else
      return static_cast<const Leaf&>(node).values.data();
  }
  static const K* keys_of(const Node& node) { return node.leaf ? leaf_keys(node) : inner_of(node).keys.data(); }
  // Room for a leaf of `count` keys: some to spare, so that the next keys an edit adds to a leaf
  // it made go in place.
  static constexpr std::uint32_t room(std::uint32_t count) { return std::min(kLeafWidth, count + count / 2 + 2); }
  // A new leaf of `count` keys (room for `capacity`), which `fill(keys, values)` writes (`values`
  // unused for a set).
  template <class Fill>
  static NodePtr make_leaf(std::uint32_t count, std::uint32_t capacity, Fill&& fill) {
    if constexpr (kPlain) {
      const std::size_t bytes = kHasValue ? values_at(capacity) + capacity * sizeof(V) : kKeysAt + capacity * sizeof(K);
      char* block = static_cast<char*>(::operator new(bytes));
      auto* leaf = new (block) PlainLeaf();
      leaf->count = count;
      leaf->capacity = capacity;
      fill(reinterpret_cast<K*>(block + kKeysAt), reinterpret_cast<V*>(block + values_at(capacity)));
      return NodePtr(static_cast<const Node*>(leaf),
                     [](const Node* node) { ::operator delete(const_cast<Node*>(node)); });
    } else {
      auto leaf = std::make_shared<Leaf>();
      leaf->count = count;
      fill(leaf->keys.data(), leaf->values.data());
      return leaf;
    }
  }
  // Whether the node `slot` holds is held there alone. Called only on a slot this map owns (its
  // root, or a slot of a node it owns), so that no other map can reach the node: it may then be
  // changed in place (the nodes an edit made, as it goes on adding to them). When the count came
  // to 1 because a copy on another thread let the node go, the fence pairs with that release,
  // so that the copy's reads happen before these writes. ThreadSanitizer does not model fences
  // (GCC refuses them under it); the matrix never needs this one, as the nodes it changes in
  // place were never published.
  static bool owned(const NodePtr& slot) {
    if (slot.use_count() != 1) return false;
#if !TASKMATRIX_PERSISTENT_MAP_TSAN
    std::atomic_thread_fence(std::memory_order_acquire);
#endif
    return true;
  }
  template <class N>
  static N& writable(const NodePtr& slot) {
    return const_cast<N&>(static_cast<const N&>(*slot));
  }
  static K* keys_in(const NodePtr& slot) { return const_cast<K*>(leaf_keys(*slot)); }
  static V* values_in(const NodePtr& slot) { return const_cast<V*>(leaf_values(*slot)); }
  // The node of `slot`, made this map's own (copied when shared), for changing in place.
  static Node& own(NodePtr& slot) {
    if (!owned(slot)) {
      if (slot->leaf)
        slot = leaf_copy(*slot, nullptr);
      else
        slot = std::make_shared<Inner>(inner_of(*slot));
    }
    return writable<Node>(slot);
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

  /// Sets `key` to `value`, adding it when it is not there; returns whether it was added. Nodes
  /// this map shares with a copy are copied (the path to the key); nodes it alone holds, as
  /// those an edit made, are changed in place, so that many sets in a row cost little more than
  /// in a mutable tree.
  bool set(K key, V value = V()) {
    if (!root_) {
      root_ = make_leaf(1, room(1), [&](K* keys, V* values) {
        keys[0] = std::move(key);
        if constexpr (kHasValue) values[0] = std::move(value);
      });
      size_ = 1;
      return true;
    }
    bool added = false;
    NodePtr right = insert(root_, std::move(key), std::move(value), added);
    if (right) {
      auto top = std::make_shared<Inner>();
      top->keys[0] = keys_of(*root_)[0];
      top->keys[1] = keys_of(*right)[0];
      top->children[0] = std::move(root_);
      top->children[1] = std::move(right);
      top->count = 2;
      root_ = std::move(top);
    }
    size_ += added ? 1 : 0;
    return added;
  }
  /// Removes `key`; returns whether it was there.
  template <class Key>
  bool erase(const Key& key) {
    if (!contains(key)) return false;
    remove(root_, key);
    size_ -= 1;
    return true;
  }
  /// The value of `key`, to change in place, or nullptr (maps only). The path to it is made this
  /// map's own first (copied where shared), so that the change reaches no copy.
  template <class Key>
  V* find_mut(const Key& key) {
    static_assert(kHasValue, "a set has no values");
    if (!contains(key)) return nullptr;
    NodePtr* slot = &root_;
    for (;;) {
      Node& node = own(*slot);
      if (node.leaf) return values_in(*slot) + lower(node, key);
      slot = &static_cast<Inner&>(node).children[child_for(node, key)];
    }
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
      const K* it = std::lower_bound(keys, keys + count, key, [](const K& a, const Key& b) { return less(a, b); });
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

  // A copy of `leaf`, without slot `*take` when `take` is given.
  static NodePtr leaf_copy(const Node& leaf, const std::uint32_t* take) {
    const std::uint32_t n = take ? leaf.count - 1 : leaf.count;
    const K* keys = leaf_keys(leaf);
    const V* values = leaf_values(leaf);
    return make_leaf(n, room(n), [&](K* k, V* v) {
      for (std::uint32_t d = 0; d < n; ++d) {
        const std::uint32_t s = take && d >= *take ? d + 1 : d;
        k[d] = keys[s];
        if constexpr (kHasValue) v[d] = values[s];
      }
    });
  }
  // `leaf`, with `key` and `value` put at slot `at`, as new leaves: the left one, and the right
  // half when it split (a full leaf splits into two halves).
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
    if (n < kLeafWidth) return {make_leaf(n + 1, room(n + 1), fill(0, n + 1)), nullptr};
    const std::uint32_t half = (n + 1) / 2;
    NodePtr left = make_leaf(half, room(half), fill(0, half));
    NodePtr right = make_leaf(n + 1 - half, room(n + 1 - half), fill(half, n + 1));
    return {std::move(left), std::move(right)};
  }

  // Sets `key` in the subtree `slot` holds (a slot this map owns), putting the new version of
  // its node there; returns the right half when the node split.
  static NodePtr insert(NodePtr& slot, K&& key, V&& value, bool& added) {
    const Node& node = *slot;
    if (node.leaf) {
      const std::uint32_t at = lower(node, key);
      const bool mine = owned(slot);
      if (at < node.count && equal(leaf_keys(node)[at], key)) {
        if constexpr (kHasValue) {
          if (!mine) slot = leaf_copy(node, nullptr);
          values_in(slot)[at] = std::move(value);
        }
        return nullptr;
      }
      added = true;
      if (mine && node.count < capacity_of(node)) {  // in place
        K* k = keys_in(slot);
        V* v = values_in(slot);
        for (std::uint32_t j = node.count; j > at; --j) {
          k[j] = std::move(k[j - 1]);
          if constexpr (kHasValue) v[j] = std::move(v[j - 1]);
        }
        k[at] = std::move(key);
        if constexpr (kHasValue) v[at] = std::move(value);
        writable<Node>(slot).count += 1;
        return nullptr;
      }
      auto [left, right] = leaf_insert(node, at, std::move(key), std::move(value));
      slot = std::move(left);
      return right;
    }
    Inner& inner = static_cast<Inner&>(own(slot));
    const std::uint32_t at = child_for(inner, key);
    NodePtr right = insert(inner.children[at], std::move(key), std::move(value), added);
    inner.keys[at] = keys_of(*inner.children[at])[0];
    if (!right) return nullptr;
    K first = keys_of(*right)[0];
    if (inner.count < kInnerWidth) {
      for (std::uint32_t j = inner.count; j > at + 1; --j) {
        inner.keys[j] = std::move(inner.keys[j - 1]);
        inner.children[j] = std::move(inner.children[j - 1]);
      }
      inner.keys[at + 1] = std::move(first);
      inner.children[at + 1] = std::move(right);
      inner.count += 1;
      return nullptr;
    }
    // Full: the upper half (with the new child where it falls) moves to a new node.
    auto upper = std::make_shared<Inner>();
    constexpr std::uint32_t half = (kInnerWidth + 1) / 2;
    std::array<K, kInnerWidth + 1> keys;
    std::array<NodePtr, kInnerWidth + 1> children;
    for (std::uint32_t j = 0, s = 0; j <= kInnerWidth; ++j) {
      if (j == at + 1) {
        keys[j] = std::move(first);
        children[j] = std::move(right);
      } else {
        keys[j] = std::move(inner.keys[s]);
        children[j] = std::move(inner.children[s]);
        ++s;
      }
    }
    for (std::uint32_t j = 0; j <= kInnerWidth; ++j) {
      Inner& to = j < half ? inner : *upper;
      to.keys[j < half ? j : j - half] = std::move(keys[j]);
      to.children[j < half ? j : j - half] = std::move(children[j]);
    }
    for (std::uint32_t j = half; j < kInnerWidth; ++j) inner.keys[j] = K();  // its children went
    inner.count = half;
    upper->count = kInnerWidth + 1 - half;
    return upper;
  }

  // Takes `key`, which is there, out of the subtree `slot` holds (a slot this map owns); the
  // slot is left empty when nothing is left. An inner node left with one child is replaced by
  // that child (leaves need not be at one depth).
  template <class Key>
  static void remove(NodePtr& slot, const Key& key) {
    if (slot->leaf) {
      const std::uint32_t at = lower(*slot, key);
      const std::uint32_t n = slot->count;
      if (n == 1) {
        slot = nullptr;
      } else if (owned(slot)) {
        K* k = keys_in(slot);
        V* v = values_in(slot);
        for (std::uint32_t j = at; j + 1 < n; ++j) {
          k[j] = std::move(k[j + 1]);
          if constexpr (kHasValue) v[j] = std::move(v[j + 1]);
        }
        k[n - 1] = K();  // keep nothing alive
        if constexpr (kHasValue) v[n - 1] = V();
        writable<Node>(slot).count -= 1;
      } else {
        slot = leaf_copy(*slot, &at);
      }
      return;
    }
    Inner& inner = static_cast<Inner&>(own(slot));
    const std::uint32_t at = child_for(inner, key);
    remove(inner.children[at], key);
    if (inner.children[at]) {
      inner.keys[at] = keys_of(*inner.children[at])[0];
      return;
    }
    for (std::uint32_t j = at; j + 1 < inner.count; ++j) {
      inner.keys[j] = std::move(inner.keys[j + 1]);
      inner.children[j] = std::move(inner.children[j + 1]);
    }
    inner.count -= 1;
    inner.keys[inner.count] = K();
    inner.children[inner.count] = nullptr;
    if (inner.count == 1) {
      NodePtr only = std::move(inner.children[0]);
      slot = std::move(only);
    } else if (inner.count == 0) {
      slot = nullptr;
    }
  }

  NodePtr root_;
  std::size_t size_ = 0;
};

/// A PersistentMap used as an ordered set of `K`.
template <class K, class Compare = std::less<>>
using PersistentSet = PersistentMap<K, NoValue, Compare>;

}  // namespace taskmatrix
