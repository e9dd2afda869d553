#pragma once
/// \file error.hpp
/// The exception types every TaskMatrix loader and check throws.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace taskmatrix {

/// The most characters of offending text a message quotes (excerpt()).
inline constexpr std::size_t message_quote_limit = 200;
/// The most items a message lists before "and N more" (listed()).
inline constexpr std::size_t message_list_limit = 8;

/// `text` as a message quotes it: whole when it has at most `limit` characters, else its first
/// `limit` characters, "...", and how long it is (a refused 2 MB guard is not repeated whole).
inline std::string excerpt(std::string_view text, std::size_t limit = message_quote_limit) {
  if (text.size() <= limit) return std::string(text);
  std::size_t cut = limit;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
  return std::string(text.substr(0, cut)) + "... (" + std::to_string(text.size()) + " characters)";
}

/// `items` joined by `separator` as a message lists them: at most `limit`, then "and N more".
inline std::string listed(const std::vector<std::string>& items, std::string_view separator = ", ",
                          std::size_t limit = message_list_limit) {
  std::string out;
  for (std::size_t i = 0; i < items.size() && i < limit; ++i) {
    if (i > 0) out += separator;
    out += excerpt(items[i]);
  }
  if (items.size() > limit) out += std::string(separator) + "and " + std::to_string(items.size() - limit) + " more";
  return out;
}

/// Raised when a description (URDF, chain map, posture, matrix file) cannot be loaded.
/// Carries where the problem is (file, line, element) as well as what to do about it.
class LoadError : public std::runtime_error {
public:
  /// Builds the error; `line` is 0 when the problem is not tied to a line (a missing file).
  LoadError(std::string file, int line, std::string element, const std::string& message)
      : std::runtime_error(format(file, line, element, message)),
        file_(std::move(file)),
        line_(line),
        element_(std::move(element)),
        message_(message) {}

  /// The file the problem is in.
  const std::string& file() const noexcept { return file_; }
  /// The 1-based line of the offending element, or 0 when unknown.
  int line() const noexcept { return line_; }
  /// The element (or attribute) that is wrong, empty when the file itself is.
  const std::string& element() const noexcept { return element_; }
  /// The message without the location prefix.
  const std::string& message() const noexcept { return message_; }

private:
  static std::string format(const std::string& file, int line, const std::string& element, const std::string& message) {
    std::string out = file;
    if (line > 0) out += ":" + std::to_string(line);
    if (!element.empty()) out += ": <" + element + ">";
    out += ": " + message;
    return out;
  }
  std::string file_;
  int line_;
  std::string element_;
  std::string message_;
};

/// Raised when a model, request or value does not fit the robot it is used with
/// (unknown joint or chain, wrong vector size).
class ModelError : public std::invalid_argument {
public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace taskmatrix
