#pragma once
/// \file word_lists.hpp
/// Space-separated word lists, as matrix files write every list (`preconditions="a b"`,
/// `kinematic-chain="singlearm base"`), and their joining back for messages and names.

#include <taskmatrix/core/chain_table.hpp>

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace taskmatrix::io::detail {

/// The words of `text`, in order, split as ChainTable splits a chain list.
inline std::vector<std::string> words_of(std::string_view text) {
  std::vector<std::string> words;
  ChainTable::for_each_word(text, [&](std::string_view word) { words.emplace_back(word); });
  return words;
}

/// True when two chain lists name the same chains in the same order, whether or not a word is
/// marked optional (`base?`): a file's `kinematic-chain="singlearm base"` agrees with a library
/// task on `singlearm base?`.
inline bool same_chains(std::string_view a, std::string_view b) {
  std::vector<std::string> x = words_of(a), y = words_of(b);
  if (x.size() != y.size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (ChainTable::chain_word(x[i]) != ChainTable::chain_word(y[i])) return false;
  return true;
}

/// `words` joined by `separator` (`a b`, or `a, b` with ", ").
inline std::string join_words(const std::vector<std::string>& words, const char* separator = " ") {
  std::string out;
  for (const auto& word : words) out += (out.empty() ? "" : separator) + word;
  return out;
}

}  // namespace taskmatrix::io::detail
