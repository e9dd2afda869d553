#pragma once
/// \file entry_views.hpp
/// The read-only views a MatrixSnapshot gives of its entries: EntriesInOrder (the tasks, in the
/// order added) and EntriesByName (conditions, postures, motions, by name). Both are cheap to copy
/// and valid while the snapshot they came from lives.

#include <taskmatrix/core/persistent_map.hpp>

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

namespace taskmatrix {

namespace detail {
/// What both views' iterators share: they step and compare the PersistentMap iterator they wrap.
template <class Derived, class Inner>
class WrappedIterator {
public:
  /// The next entry.
  Derived& operator++() {
    ++it_;
    return static_cast<Derived&>(*this);
  }
  /// Post-increment.
  Derived operator++(int) {
    Derived was = static_cast<Derived&>(*this);
    ++it_;
    return was;
  }
  /// Equality.
  friend bool operator==(const Derived& a, const Derived& b) { return a.it_ == b.it_; }
  /// Inequality.
  friend bool operator!=(const Derived& a, const Derived& b) { return a.it_ != b.it_; }

protected:
  WrappedIterator() = default;
  explicit WrappedIterator(Inner it) : it_(it) {}
  Inner it_;  ///< the map's iterator
};
}  // namespace detail

/// Entries of type `E` in the order they were added (a snapshot's tasks): iterate for `const E&`.
template <class E>
class EntriesInOrder {
public:
  /// The store it views: entry ids (increasing in the order added) to entries.
  using Map = PersistentMap<std::uint64_t, std::shared_ptr<const E>>;

  /// An iterator yielding `const E&`, in the order added.
  class const_iterator : public detail::WrappedIterator<const_iterator, typename Map::const_iterator> {
  public:
    using iterator_category = std::forward_iterator_tag;  ///< forward only
    using difference_type = std::ptrdiff_t;               ///< unused
    using value_type = E;                                 ///< the entry
    using reference = const E&;                           ///< a reference into the snapshot
    using pointer = const E*;                             ///< a pointer into the snapshot

    /// The end.
    const_iterator() = default;
    /// The entry.
    reference operator*() const { return *(*this->it_).second; }
    /// Its members.
    pointer operator->() const { return (*this->it_).second.get(); }

  private:
    friend class EntriesInOrder;
    explicit const_iterator(typename Map::const_iterator it)
        : detail::WrappedIterator<const_iterator, typename Map::const_iterator>(it) {}
  };

  /// A view of `map`.
  explicit EntriesInOrder(const Map& map) noexcept : map_(&map) {}
  /// The first entry.
  const_iterator begin() const { return const_iterator(map_->begin()); }
  /// The end.
  const_iterator end() const { return const_iterator(map_->end()); }
  /// How many there are.
  std::size_t size() const noexcept { return map_->size(); }
  /// Whether there are none.
  bool empty() const noexcept { return map_->empty(); }

private:
  const Map* map_;
};

/// Entries of type `E` by name (a snapshot's conditions, postures or motions): iterate for
/// `(name, entry)` pairs in name order, as `for (const auto& [name, entry] : view)`.
template <class E>
class EntriesByName {
public:
  /// The store it views.
  using Map = PersistentMap<std::string, std::shared_ptr<const E>>;

  /// An iterator yielding `std::pair<const std::string&, const E&>`, in name order.
  class const_iterator : public detail::WrappedIterator<const_iterator, typename Map::const_iterator> {
  public:
    using iterator_category = std::forward_iterator_tag;         ///< forward only
    using difference_type = std::ptrdiff_t;                      ///< unused
    using value_type = std::pair<const std::string&, const E&>;  ///< the name and the entry
    using reference = value_type;                                ///< by value: it holds references
    using pointer = void;                                        ///< no operator->

    /// The end.
    const_iterator() = default;
    /// The name and the entry.
    reference operator*() const {
      const auto [name, entry] = *this->it_;
      return {name, *entry};
    }

  private:
    friend class EntriesByName;
    explicit const_iterator(typename Map::const_iterator it)
        : detail::WrappedIterator<const_iterator, typename Map::const_iterator>(it) {}
  };

  /// A view of `map`.
  explicit EntriesByName(const Map& map) noexcept : map_(&map) {}
  /// The first entry, by name.
  const_iterator begin() const { return const_iterator(map_->begin()); }
  /// The end.
  const_iterator end() const { return const_iterator(map_->end()); }
  /// How many there are.
  std::size_t size() const noexcept { return map_->size(); }
  /// Whether there are none.
  bool empty() const noexcept { return map_->empty(); }
  /// 1 when there is an entry `name`, else 0.
  std::size_t count(std::string_view name) const { return map_->contains(name) ? 1 : 0; }
  /// The entry `name`, or nullptr.
  const E* find(std::string_view name) const {
    const auto* entry = map_->find(name);
    return entry ? entry->get() : nullptr;
  }

private:
  const Map* map_;
};

}  // namespace taskmatrix
