#pragma once
/// \file fixed_string.hpp
/// A string in a fixed buffer: messages and failure reasons made in the tick, without allocating.

#include <algorithm>
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

namespace taskmatrix {

/// Up to N - 1 characters in place; longer text is cut, never allocated.
template <std::size_t N>
class FixedString {
public:
  /// Empty.
  FixedString() noexcept { text_[0] = '\0'; }
  /// From text (cut to fit).
  FixedString(std::string_view text) noexcept { assign(text); }  // NOLINT: implicit by design
  /// From a C string (cut to fit).
  FixedString(const char* text) noexcept : FixedString(std::string_view(text ? text : "")) {}  // NOLINT

  /// Replaces the text (cut to fit).
  void assign(std::string_view text) noexcept {
    size_ = std::min(text.size(), N - 1);
    if (size_ > 0) std::memcpy(text_, text.data(), size_);  // an empty view may hold a null pointer
    text_[size_] = '\0';
  }
  /// printf-style formatting into the buffer (cut to fit).
  __attribute__((format(printf, 2, 3))) void format(const char* pattern, ...) noexcept {
    va_list arguments;
    va_start(arguments, pattern);
    const int written = std::vsnprintf(text_, N, pattern, arguments);
    va_end(arguments);
    size_ = written < 0 ? 0 : std::min<std::size_t>(static_cast<std::size_t>(written), N - 1);
  }
  /// The text.
  std::string_view view() const noexcept { return {text_, size_}; }
  /// The text as a C string.
  const char* c_str() const noexcept { return text_; }
  /// A std::string copy (allocates: for messages shown to people, off the tick).
  std::string str() const { return std::string(view()); }
  /// True when empty.
  bool empty() const noexcept { return size_ == 0; }
  /// Equality with text.
  friend bool operator==(const FixedString& a, std::string_view b) noexcept { return a.view() == b; }

private:
  char text_[N];
  std::size_t size_ = 0;
};

}  // namespace taskmatrix
