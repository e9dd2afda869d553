#pragma once
/// \file parameter_text.hpp
/// Parameters as text, as matrix files and the `taskmatrix` program write them: a value parsed by
/// the type of the parameter it goes to (`1.5`, `true`, `0.5 -0.2 0.9`, `x y z roll pitch yaw`),
/// and a schema printed as the paper's `name=type` words (`duration=float period=float`).

#include <taskmatrix/core/error.hpp>
#include <taskmatrix/io/detail/word_lists.hpp>
#include <taskmatrix/io/detail/xml_text.hpp>
#include <taskmatrix/task/parameters.hpp>

#include <Eigen/Geometry>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

namespace taskmatrix::io {

namespace detail {

/// A finite number, the whole of `text`; nothing when it is not one.
inline std::optional<double> parse_double(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  return value;
}

/// The words of `text` as finite numbers; nothing when one is not a number.
inline std::optional<std::vector<double>> parse_numbers(const std::string& text) {
  std::vector<double> values;
  for (const auto& word : words_of(text)) {
    const auto value = parse_double(word);
    if (!value) return std::nullopt;
    values.push_back(*value);
  }
  return values;
}

/// `text` as a value of `type`: float (a number), int, bool (`true`/`false`), string, object and
/// person (the text), vector (`x y z`), pose (`x y z` or `x y z roll pitch yaw`, rad, about the
/// fixed x, y and z axes). Throws ModelError saying what was expected.
inline ParameterValue parse_value(ParameterType type, const std::string& text) {
  auto bad = [&](const char* expected) {
    return ModelError("'" + text + "' is not a valid " + std::string(type_name(type)) + " (expected " + expected + ")");
  };
  switch (type) {
    case ParameterType::floating: {
      const auto value = parse_double(text);
      if (!value) throw bad("a number such as 1.5");
      return *value;
    }
    case ParameterType::integer: {
      char* end = nullptr;
      errno = 0;
      const long value = std::strtol(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE) throw bad("a whole number such as 3");
      return value;
    }
    case ParameterType::boolean:
      if (text == "true") return true;
      if (text == "false") return false;
      throw bad("true or false");
    case ParameterType::text:
    case ParameterType::object:
    case ParameterType::person:
      return text;
    case ParameterType::vector3: {
      const auto values = parse_numbers(text);
      if (!values || values->size() != 3) throw bad("three numbers, 'x y z'");
      return Eigen::Vector3d((*values)[0], (*values)[1], (*values)[2]);
    }
    case ParameterType::pose: {
      const auto values = parse_numbers(text);
      if (!values || (values->size() != 3 && values->size() != 6)) throw bad("'x y z' or 'x y z roll pitch yaw'");
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = Eigen::Vector3d((*values)[0], (*values)[1], (*values)[2]);
      if (values->size() == 6)
        pose.linear() = (Eigen::AngleAxisd((*values)[5], Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd((*values)[4], Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd((*values)[3], Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
      return pose;
    }
  }
  throw bad("a value");
}

/// The number `value` holds (a float or an int), or nothing.
inline std::optional<double> number_of(const ParameterValue& value) noexcept {
  if (const double* d = std::get_if<double>(&value)) return *d;
  if (const long* i = std::get_if<long>(&value)) return static_cast<double>(*i);
  return std::nullopt;
}

/// The range `spec` declares, as messages write it (`[0.001, 3600]`).
inline std::string range_text(const ParameterSpec& spec) {
  return "[" + number_text(spec.minimum) + ", " + number_text(spec.maximum) + "]";
}

/// Whether `value` is within the range `spec` declares: a number (float or int) must be; any
/// other value is.
inline bool in_range(const ParameterSpec& spec, const ParameterValue& value) noexcept {
  const auto number = number_of(value);
  return !number || (*number >= spec.minimum && *number <= spec.maximum);
}

/// The parameters of `schema` as the paper's `name=type` words (`duration=float period=float`);
/// empty when it has none.
inline std::string schema_text(const ParameterSchema& schema) {
  std::string out;
  for (const auto& spec : schema.specs()) out += (out.empty() ? "" : " ") + spec.name + "=" + type_name(spec.type);
  return out;
}

}  // namespace detail

/// `text` as a value of parameter type `type`, as matrix files and the `taskmatrix` program spell
/// it: float (a number), int, bool (`true`/`false`), string, object and person (the text), vector
/// (`x y z`), pose (`x y z` or `x y z roll pitch yaw`, rad, about the fixed x, y and z axes).
/// Throws ModelError saying what was expected.
inline ParameterValue parse_parameter_value(ParameterType type, const std::string& text) {
  return detail::parse_value(type, text);
}

}  // namespace taskmatrix::io
