// PersistentMap, the store under every matrix snapshot: the same answers as std::map over long
// random runs of sets and erases, while every copy taken along the way keeps exactly what it had.
#include <taskmatrix/core/persistent_map.hpp>
#include <taskmatrix/core/persistent_string_map.hpp>

#include <catch2/catch.hpp>

#include <map>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

using taskmatrix::PersistentMap;
using taskmatrix::PersistentSet;

namespace {
template <class K, class V>
std::vector<std::pair<K, V>> contents(const PersistentMap<K, V>& map) {
  std::vector<std::pair<K, V>> out;
  for (const auto [key, value] : map) out.emplace_back(key, value);
  return out;
}
template <class K, class V>
std::vector<std::pair<K, V>> contents(const std::map<K, V>& map) {
  return {map.begin(), map.end()};
}
}  // namespace

TEST_CASE("a persistent map agrees with std::map, and its copies never change", "[persistent_map]") {
  std::mt19937 rng(11);
  PersistentMap<int, int> map;
  std::map<int, int> model;
  std::vector<std::pair<PersistentMap<int, int>, std::map<int, int>>> copies;
  // Keys from a wide range, then a narrow one, so that nodes split, then empty and go; erases of
  // keys that are not there leave the map as it is.
  for (int step = 0; step < 60000; ++step) {
    const int range = step < 30000 ? 5000 : 300;
    const int key = static_cast<int>(rng() % static_cast<unsigned>(range));
    if (rng() % 3 != 0 || step < 2000) {
      const int value = static_cast<int>(rng());
      const bool added = map.set(key, value);
      CHECK(added == (model.count(key) == 0));
      model[key] = value;
    } else {
      CHECK(map.erase(key) == (model.erase(key) > 0));
    }
    REQUIRE(map.size() == model.size());
    if (step % 5000 == 0) copies.emplace_back(map, model);
    if (step % 997 == 0) {
      REQUIRE(contents(map) == contents(model));
      for (int probe = 0; probe < 50; ++probe) {
        const int k = static_cast<int>(rng() % 6000);
        const auto it = model.find(k);
        const int* found = map.find(k);
        REQUIRE((found != nullptr) == (it != model.end()));
        if (found) CHECK(*found == it->second);
        CHECK(map.contains(k) == (it != model.end()));
      }
    }
  }
  for (const auto& [copy, expected] : copies) CHECK(contents(copy) == contents(expected));
  // Everything out, then in again.
  for (const auto& [key, value] : model) REQUIRE(map.erase(key));
  CHECK(map.empty());
  CHECK(map.begin() == map.end());
  CHECK(map.set(3, 4));
  CHECK(contents(map) == std::vector<std::pair<int, int>>{{3, 4}});
}

TEST_CASE("a persistent map of strings is looked up by string_view; a set keeps keys only", "[persistent_map]") {
  PersistentMap<std::string, int> names;
  for (int i = 0; i < 1000; ++i) names.set("task" + std::to_string(i), i);
  const std::string_view wanted = "task417";
  REQUIRE(names.find(wanted));
  CHECK(*names.find(wanted) == 417);
  CHECK(names.find(std::string_view("task1000")) == nullptr);
  const auto before = names;
  CHECK(names.set("task417", -1) == false);  // replaced, not added
  CHECK(*names.find(wanted) == -1);
  CHECK(*before.find(wanted) == 417);
  CHECK(before.shares(before));
  CHECK_FALSE(names.shares(before));
  std::string last;
  for (const auto [name, value] : names) {  // in name order
    CHECK(last < name);
    last = name;
  }

  PersistentSet<unsigned> ids;
  for (unsigned i = 0; i < 200; i += 2) ids.set(i);
  CHECK(ids.size() == 100);
  CHECK(ids.contains(42u));
  CHECK_FALSE(ids.contains(43u));
  unsigned expected = 0;
  for (unsigned id : ids) {
    CHECK(id == expected);
    expected += 2;
  }
}

TEST_CASE("a persistent map's cursor seeks forward as lower_bound does", "[persistent_map]") {
  std::mt19937 rng(5);
  for (int round = 0; round < 20; ++round) {
    PersistentSet<unsigned> set;
    std::map<unsigned, taskmatrix::NoValue> model;
    const unsigned count = 1 + rng() % 3000, range = 1 + rng() % 20000;
    for (unsigned i = 0; i < count; ++i) {
      const unsigned k = rng() % range;
      set.set(k);
      model[k];
    }
    for (unsigned i = 0; i < count / 3; ++i) {  // leave some nodes sparse
      const unsigned k = rng() % range;
      set.erase(k);
      model.erase(k);
    }
    auto cursor = set.begin();
    unsigned target = 0;
    while (target <= range + 1) {
      cursor.seek(target);
      const auto expected = model.lower_bound(target);
      REQUIRE((cursor == set.end()) == (expected == model.end()));
      if (expected == model.end()) break;
      REQUIRE(*cursor == expected->first);
      REQUIRE(*set.lower_bound(target) == expected->first);
      target += 1 + rng() % (rng() % 4 == 0 ? 400 : 5);
    }
    const auto here = cursor;
    cursor.seek(0u);  // behind: it stays
    CHECK(cursor == here);
  }
}

namespace {
// A poor hash: keys of one length collide, so that the string map must tell them apart.
struct ByLength {
  std::size_t operator()(std::string_view key) const noexcept { return key.size(); }
};
}  // namespace

TEST_CASE("a persistent string map tells apart keys whose hashes collide, and its copies never change",
          "[persistent_map]") {
  taskmatrix::PersistentStringMap<int, ByLength> map;
  std::map<std::string, int> model;
  std::mt19937 rng(3);
  std::vector<std::pair<taskmatrix::PersistentStringMap<int, ByLength>, std::map<std::string, int>>> copies;
  for (int step = 0; step < 4000; ++step) {
    const std::string key = "k" + std::to_string(rng() % 300);  // 2 to 4 characters: 3 hashes
    if (rng() % 3 != 0) {
      const int value = static_cast<int>(rng() % 1000);
      CHECK(map.set(key, value) == (model.count(key) == 0));
      model[key] = value;
    } else {
      CHECK(map.erase(key) == (model.erase(key) > 0));
    }
    if (rng() % 5 == 0)
      if (int* value = map.find_mut(key)) {
        *value += 1;
        model[key] += 1;
      }
    REQUIRE(map.size() == model.size());
    if (step % 500 == 0) copies.emplace_back(map, model);
  }
  auto same = [](const auto& m, const std::map<std::string, int>& expected) {
    for (int k = 0; k < 300; ++k) {
      const std::string key = "k" + std::to_string(k);
      const auto it = expected.find(key);
      const int* found = m.find(key);
      if ((found != nullptr) != (it != expected.end())) return false;
      if (found && *found != it->second) return false;
    }
    return true;
  };
  CHECK(same(map, model));
  for (const auto& [copy, expected] : copies) CHECK(same(copy, expected));
}
