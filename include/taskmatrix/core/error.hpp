#pragma once
/// \file error.hpp
/// The exception types every TaskMatrix loader and check throws.

#include <stdexcept>
#include <string>
#include <utility>

namespace taskmatrix {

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
