#pragma once
/// \file word_lists.hpp
/// Space-separated word lists, as matrix files write every list (`preconditions="a b"`,
/// `kinematic-chain="singlearm base"`), and their joining back for messages and names.

#include <taskmatrix/core/chain_table.hpp>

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

/// `words` joined by `separator` (`a b`, or `a, b` with ", ").
inline std::string join_words(const std::vector<std::string>& words, const char* separator = " ") {
  std::string out;
  for (const auto& word : words) out += (out.empty() ? "" : separator) + word;
  return out;
}

}  // namespace taskmatrix::io::detail
