#pragma once
/// \file chain_table.hpp
/// Specific and abstract kinematic chains, and the all-or-nothing resolution of a chain request.

#include <taskmatrix/core/chain_set.hpp>
#include <taskmatrix/core/error.hpp>

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace taskmatrix {

/// Which side of the robot a chain is on; abstract chains prefer one side for all their terms.
enum class Side : std::uint8_t { none, left, right };

/// The semantic chain names tasks are written against (paper III-A). A robot may name its chains
/// otherwise and map them to these through a chain's `role`.
inline constexpr std::array<std::string_view, 9> standard_chain_names = {
    "leftarm", "rightarm", "lefthand", "righthand", "leftleg", "rightleg", "head", "torso", "base"};

/// The standard abstract chains: each resolves to a free chain of the matching kind.
inline constexpr std::array<std::string_view, 3> standard_abstract_chain_names = {"singlearm", "singlehand",
                                                                                  "singleleg"};

/// One specific chain: a named set of joints (or the planar base).
struct ChainInfo {
  std::string name;         ///< the robot's own name for it (`arm_r`)
  std::string role;         ///< the standard name it plays (`rightarm`), empty if none
  Side side = Side::none;   ///< left or right, for same-side resolution and mirroring
  std::vector<int> joints;  ///< indices into the robot's joint vector
  bool base = false;        ///< true for the planar base, which has no joints
  std::string tip_link;     ///< the link at the end of the chain (a hand, a foot), may be empty
  ChainSet conflicts;       ///< this chain and every chain sharing a joint with it
};

/// An abstract chain (`singlearm`): an ordered list of specific chains it may stand for.
struct AbstractChain {
  std::string name;                 ///< `singlearm`
  std::vector<ChainId> candidates;  ///< in order of preference
};

/// Most terms one chain request may name (`"singlearm base"` has two).
inline constexpr int max_request_terms = 8;

/// A parsed chain request, as a task declares it: specific and abstract terms, fixed capacity.
struct ChainRequest {
  /// One term of the request.
  struct Term {
    bool abstract = false;   ///< true for an abstract chain
    std::uint8_t index = 0;  ///< ChainId, or the abstract chain's index in the table
  };
  std::array<Term, max_request_terms> terms{};  ///< the terms, first `size` valid
  int size = 0;                                 ///< number of terms
  int left_out = 0;  ///< optional terms (`base?`) left out because this robot has no such chain
};

/// Why a chain request could not be granted.
enum class ChainFailure : std::uint8_t {
  none,           ///< granted
  in_use,         ///< a specific chain (or one sharing its joints) is in use
  no_free_chain,  ///< every candidate of an abstract chain is in use or taken by another term
  absent,         ///< an abstract chain has no candidate on this robot
};

/// The outcome of resolving a request against the chains in use: all terms granted, or none.
struct ChainResolution {
  ChainFailure failure = ChainFailure::none;        ///< none when granted
  ChainSet granted;                                 ///< the specific chains granted (empty on failure)
  std::array<ChainId, max_request_terms> chosen{};  ///< the chain each term resolved to
  int failed_term = -1;                             ///< the term that could not be granted
  int blocking_chain = -1;                          ///< a chain in use that blocked it, or -1
  /// True when every term was granted.
  explicit operator bool() const noexcept { return failure == ChainFailure::none; }
};

/// The chain table of one robot: specific chains (bitset-indexed), abstract chains, and resolution.
class ChainTable {
public:
  /// Adds a specific chain; throws ModelError on a duplicate name or when the table is full.
  ChainId add(ChainInfo chain) {
    if (chains_.size() >= static_cast<std::size_t>(max_chains)) throw ModelError("chain table: more than 64 chains");
    if (find(chain.name) || (!chain.role.empty() && find(chain.role)))
      throw ModelError("chain table: duplicate chain '" + chain.name + "'");
    chains_.push_back(std::move(chain));
    update_conflicts();
    return static_cast<ChainId>(chains_.size() - 1);
  }

  /// Adds an abstract chain over the named specific chains; names absent on this robot are skipped,
  /// so `singlehand` on a robot without hands is an abstract chain with no candidate.
  void add_abstract(std::string name, const std::vector<std::string>& candidates) {
    if (find_abstract(name)) throw ModelError("chain table: duplicate abstract chain '" + name + "'");
    AbstractChain chain{std::move(name), {}};
    for (const auto& candidate : candidates)
      if (auto id = find(candidate)) chain.candidates.push_back(*id);
    abstract_.push_back(std::move(chain));
  }

  /// Number of specific chains.
  int size() const noexcept { return static_cast<int>(chains_.size()); }
  /// The specific chain `id`.
  const ChainInfo& operator[](ChainId id) const { return chains_.at(id); }
  /// All specific chains.
  const std::vector<ChainInfo>& chains() const noexcept { return chains_; }
  /// All abstract chains.
  const std::vector<AbstractChain>& abstract_chains() const noexcept { return abstract_; }
  /// The names of the chains in `set`, space-separated in chain order (`"head rightleg leftleg"`),
  /// as a chain request reads them back.
  std::string names(ChainSet set) const {
    std::string out;
    set.for_each([&](ChainId id) { out += (out.empty() ? "" : " ") + chains_[id].name; });
    return out;
  }

  /// The specific chain with this name or role.
  std::optional<ChainId> find(std::string_view name) const noexcept {
    for (std::size_t i = 0; i < chains_.size(); ++i)
      if (chains_[i].name == name) return static_cast<ChainId>(i);
    for (std::size_t i = 0; i < chains_.size(); ++i)
      if (!chains_[i].role.empty() && chains_[i].role == name) return static_cast<ChainId>(i);
    return std::nullopt;
  }

  /// The index of the abstract chain with this name.
  std::optional<std::uint8_t> find_abstract(std::string_view name) const noexcept {
    for (std::size_t i = 0; i < abstract_.size(); ++i)
      if (abstract_[i].name == name) return static_cast<std::uint8_t>(i);
    return std::nullopt;
  }

  /// The specific chain by name or role; throws ModelError naming what exists when it does not.
  ChainId at(std::string_view name) const {
    if (auto id = find(name)) return *id;
    if (auto abstract = find_abstract(name); abstract && !abstract_[*abstract].candidates.empty()) {
      std::string candidates;
      for (ChainId candidate : abstract_[*abstract].candidates) candidates += " " + chains_.at(candidate).name;
      throw ModelError("'" + std::string(name) + "' is an abstract chain (one of:" + candidates +
                       "); name a specific chain here");
    }
    throw ModelError(unknown_message(name));
  }

  /// The union of the named specific chains (space-separated); throws on an unknown name.
  ChainSet set_of(std::string_view names) const {
    ChainSet set;
    for_each_word(names, [&](std::string_view word) { set.insert(at(word)); });
    return set;
  }

  /// The standard chains (and abstract chains) this robot does not have: missing parts, not errors.
  std::vector<std::string> absent_standard_chains() const {
    std::vector<std::string> absent;
    for (auto name : standard_chain_names)
      if (!find(name)) absent.emplace_back(name);
    for (auto name : standard_abstract_chain_names) {
      auto index = find_abstract(name);
      if (!index || abstract_[*index].candidates.empty()) absent.emplace_back(name);
    }
    return absent;
  }

  /// Parses a space-separated request (`"singlearm base"`). Throws ModelError for an unknown name,
  /// saying whether it is a standard chain this robot lacks or a name nobody knows.
  ///
  /// A word ending in `?` is optional (`"singlearm base?"`): where the robot has that chain, it is
  /// a term like any other (granted only when free); where it has none (`base` on an arm bolted
  /// to a table, an abstract chain without candidates), it is left out of the request and counted
  /// in `left_out`. Optional terms come after the required ones, so a required term keeps its
  /// place in `TaskContext::resolved`. A word nobody knows is refused, optional or not.
  ChainRequest parse(std::string_view text) const {
    ChainRequest request;
    bool optional_seen = false;
    for_each_word(text, [&](std::string_view written) {
      const bool optional = is_optional(written);
      const std::string_view word = chain_word(written);
      if (word.empty()) throw ModelError("chain request '" + std::string(text) + "': '?' follows no chain name");
      if (!optional && optional_seen)
        throw ModelError("chain request '" + std::string(text) + "': required chain '" + std::string(word) +
                         "' after an optional one; write the optional chains (name?) last");
      optional_seen = optional_seen || optional;
      ChainRequest::Term term;
      if (auto id = find(word)) {
        term.index = *id;
      } else if (auto abstract = find_abstract(word);
                 abstract && !(optional && abstract_[*abstract].candidates.empty())) {
        term.abstract = true;
        term.index = *abstract;
      } else if (optional && (abstract || is_standard(word))) {
        ++request.left_out;
        return;
      } else {
        throw ModelError(unknown_message(word));
      }
      if (request.size == max_request_terms)
        throw ModelError("chain request '" + std::string(text) + "' names more than 8 chains");
      request.terms[static_cast<std::size_t>(request.size++)] = term;
    });
    if (request.size == 0 && request.left_out == 0) throw ModelError("empty chain request: name at least one chain");
    return request;
  }

  /// True for an optional word of a chain request (`base?`).
  static bool is_optional(std::string_view word) noexcept { return !word.empty() && word.back() == '?'; }
  /// The chain a word of a request names, without the optional mark (`base?` names `base`).
  static std::string_view chain_word(std::string_view word) noexcept {
    return is_optional(word) ? word.substr(0, word.size() - 1) : word;
  }
  /// True for a standard chain name (paper III-A) or a standard abstract one.
  static bool is_standard(std::string_view word) noexcept {
    return std::find(standard_chain_names.begin(), standard_chain_names.end(), word) != standard_chain_names.end() ||
           std::find(standard_abstract_chain_names.begin(), standard_abstract_chain_names.end(), word) !=
               standard_abstract_chain_names.end();
  }
  /// Adds the request word `word` to `words` unless it names a chain already there; a required
  /// word (`base`) replaces an optional one (`base?`). The optional words stay after the required
  /// ones, as parse() wants them: how the chains of several tasks are merged into one request.
  static void merge_word(std::vector<std::string>& words, std::string_view word) {
    const std::string_view name = chain_word(word);
    const auto same =
        std::find_if(words.begin(), words.end(), [&](const std::string& other) { return chain_word(other) == name; });
    if (same == words.end())
      words.emplace_back(word);
    else if (is_optional(*same) && !is_optional(word))
      *same = std::string(word);
    std::stable_partition(words.begin(), words.end(), [](const std::string& w) { return !is_optional(w); });
  }
  /// True when this robot has the chain `name`: a specific chain by name or role, or an abstract
  /// chain with at least one candidate. An optional word (`base?`) the robot lacks is left out of
  /// a request (parse()).
  bool has(std::string_view name) const noexcept {
    if (find(name)) return true;
    const auto abstract = find_abstract(name);
    return abstract && !abstract_[*abstract].candidates.empty();
  }
  /// True when the robot has a base chain (a mobile base): false for an arm bolted to a table.
  bool has_base() const noexcept {
    return std::any_of(chains_.begin(), chains_.end(), [](const ChainInfo& chain) { return chain.base; });
  }

  /// Resolves a request against the chains in use, all or nothing. Specific terms must be free;
  /// abstract terms take free candidates, preferring one side for all of them (so `singlearm
  /// singlehand` gives the right arm with the right hand). Allocation-free: safe in the tick.
  ChainResolution resolve(const ChainRequest& request, ChainSet in_use) const noexcept {
    ChainResolution result;
    ChainSet taken;
    for (int t = 0; t < request.size; ++t) {
      const auto& term = request.terms[static_cast<std::size_t>(t)];
      if (term.abstract) continue;
      const ChainInfo& chain = chains_[term.index];
      const ChainSet blocked = chain.conflicts & (in_use | taken);
      if (!blocked.empty()) {
        result.failure = ChainFailure::in_use;
        result.failed_term = t;
        result.blocking_chain = first_member(blocked);
        return result;
      }
      taken.insert(term.index);
      result.chosen[static_cast<std::size_t>(t)] = term.index;
    }
    // Same side first (in the first abstract term's order of preference), then any side: a
    // handful of terms and candidates, so plain backtracking.
    std::array<Side, 3> sides{Side::none, Side::none, Side::none};
    int side_count = 0;
    for (int t = 0; t < request.size && side_count == 0; ++t) {
      const auto& term = request.terms[static_cast<std::size_t>(t)];
      if (!term.abstract) continue;
      for (ChainId candidate : abstract_[term.index].candidates) {
        const Side side = chains_[candidate].side;
        if (side != Side::none && side_count < 2 &&
            std::find(sides.begin(), sides.begin() + side_count, side) == sides.begin() + side_count)
          sides[static_cast<std::size_t>(side_count++)] = side;
      }
    }
    sides[static_cast<std::size_t>(side_count)] = Side::none;
    for (int s = 0; s <= side_count; ++s) {
      const Side side = sides[static_cast<std::size_t>(s)];
      ChainResolution attempt = result;
      int failed = -1;
      if (assign_abstract(request, 0, in_use, taken, side, attempt, failed)) return attempt;
      if (side == Side::none) {
        result.failed_term = failed;
        const auto& term = request.terms[static_cast<std::size_t>(failed)];
        const auto& abstract = abstract_[term.index];
        result.failure = abstract.candidates.empty() ? ChainFailure::absent : ChainFailure::no_free_chain;
        for (ChainId candidate : abstract.candidates) {
          const ChainSet blocked = chains_[candidate].conflicts & in_use;
          if (!blocked.empty()) {
            result.blocking_chain = first_member(blocked);
            break;
          }
        }
        result.granted = ChainSet{};
        return result;
      }
    }
    return result;  // unreachable
  }

  /// Resolves a textual request (parse, then resolve); for set-up code, not the tick.
  ChainResolution resolve(std::string_view request, ChainSet in_use) const { return resolve(parse(request), in_use); }

  /// A sentence saying why a resolution failed (or what it granted), naming chains.
  /// `owner` may name who holds a chain: `owner(ChainId) -> std::string` (empty when unknown).
  template <class Owner>
  std::string describe(const ChainRequest& request, const ChainResolution& resolution, Owner&& owner) const {
    if (resolution) {
      std::string out = "granted";
      resolution.granted.for_each([&](ChainId id) { out += " " + chains_[id].name; });
      return out;
    }
    const auto& term = request.terms[static_cast<std::size_t>(resolution.failed_term)];
    const std::string wanted = term.abstract ? abstract_[term.index].name : chains_[term.index].name;
    std::string out;
    switch (resolution.failure) {
      case ChainFailure::absent:
        out = "chain '" + wanted + "' is absent on this robot (it has no chain of that kind)";
        break;
      case ChainFailure::in_use:
        out = "chain '" + wanted + "' is not free";
        break;
      case ChainFailure::no_free_chain:
        out = "no free chain for '" + wanted + "'";
        break;
      case ChainFailure::none:
        break;
    }
    if (resolution.blocking_chain >= 0) {
      const auto blocking = static_cast<ChainId>(resolution.blocking_chain);
      out += ": '" + chains_[blocking].name + "' is in use";
      const std::string holder = owner(blocking);
      if (!holder.empty()) out += " by " + holder;
    } else if (resolution.failure != ChainFailure::absent) {
      out += ": it is taken by another chain of the same request";
    }
    return out;
  }

  /// describe() without owner names.
  std::string describe(const ChainRequest& request, const ChainResolution& resolution) const {
    return describe(request, resolution, [](ChainId) { return std::string(); });
  }

  /// The chains of the table whose joints include `joint`.
  ChainSet chains_of_joint(int joint) const noexcept {
    ChainSet set;
    for (std::size_t i = 0; i < chains_.size(); ++i)
      if (std::find(chains_[i].joints.begin(), chains_[i].joints.end(), joint) != chains_[i].joints.end())
        set.insert(static_cast<ChainId>(i));
    return set;
  }

  /// Calls `f(word)` for each space-separated word of `text`.
  template <class F>
  static void for_each_word(std::string_view text, F&& f) {
    std::size_t pos = 0;
    while (pos < text.size()) {
      while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t' || text[pos] == '\n')) ++pos;
      std::size_t end = pos;
      while (end < text.size() && text[end] != ' ' && text[end] != '\t' && text[end] != '\n') ++end;
      if (end > pos) f(text.substr(pos, end - pos));
      pos = end;
    }
  }

private:
  static int first_member(ChainSet set) noexcept { return set.empty() ? -1 : __builtin_ctzll(set.bits()); }

  bool assign_abstract(const ChainRequest& request, int t, ChainSet in_use, ChainSet taken, Side side,
                       ChainResolution& result, int& failed) const noexcept {
    while (t < request.size && !request.terms[static_cast<std::size_t>(t)].abstract) ++t;
    if (t == request.size) {
      result.granted = taken;
      return true;
    }
    const auto& abstract = abstract_[request.terms[static_cast<std::size_t>(t)].index];
    for (ChainId candidate : abstract.candidates) {
      const ChainInfo& chain = chains_[candidate];
      if (side != Side::none && chain.side != side) continue;
      if (chain.conflicts.intersects(in_use | taken)) continue;
      ChainSet next = taken;
      next.insert(candidate);
      result.chosen[static_cast<std::size_t>(t)] = candidate;
      if (assign_abstract(request, t + 1, in_use, next, side, result, failed)) return true;
    }
    if (failed < 0 || t > failed) failed = t;
    return false;
  }

  void update_conflicts() {
    for (std::size_t i = 0; i < chains_.size(); ++i) {
      ChainSet conflicts = ChainSet::of(static_cast<ChainId>(i));
      for (std::size_t j = 0; j < chains_.size(); ++j) {
        if (i == j) continue;
        const auto& a = chains_[i].joints;
        const auto& b = chains_[j].joints;
        const bool share =
            std::any_of(a.begin(), a.end(), [&](int joint) { return std::find(b.begin(), b.end(), joint) != b.end(); });
        if (share || (chains_[i].base && chains_[j].base)) conflicts.insert(static_cast<ChainId>(j));
      }
      chains_[i].conflicts = conflicts;
    }
  }

  std::string unknown_message(std::string_view name) const {
    const bool standard = is_standard(name);
    std::string out = standard ? "chain '" + std::string(name) + "' is absent on this robot"
                               : "unknown chain '" + std::string(name) + "'";
    out += "; this robot has:";
    for (const auto& chain : chains_) {
      out += " " + chain.name;
      if (!chain.role.empty() && chain.role != chain.name) out += "(" + chain.role + ")";
    }
    for (const auto& chain : abstract_)
      if (!chain.candidates.empty()) out += " " + chain.name;
    return out;
  }

  std::vector<ChainInfo> chains_;
  std::vector<AbstractChain> abstract_;
};

}  // namespace taskmatrix
