#pragma once
/// \file parameters.hpp
/// Typed task parameters: a schema (the paper's `parameters="duration=float period=float"`, plus
/// defaults and ranges) and bound values checked against it.

#include <taskmatrix/core/chain_table.hpp>
#include <taskmatrix/core/error.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace taskmatrix {

/// What a parameter holds.
enum class ParameterType {
  floating,  ///< `float`: a real number
  integer,   ///< `int`
  boolean,   ///< `bool`
  text,      ///< `string`
  vector3,   ///< `vector`: a point or direction
  pose,      ///< `pose`: a rigid transform
  object,    ///< `object`: the name of a world object
  person,    ///< `person`: the name of a person
};

/// The name used in the matrix file for `type`.
inline const char* type_name(ParameterType type) noexcept {
  switch (type) {
    case ParameterType::floating:
      return "float";
    case ParameterType::integer:
      return "int";
    case ParameterType::boolean:
      return "bool";
    case ParameterType::text:
      return "string";
    case ParameterType::vector3:
      return "vector";
    case ParameterType::pose:
      return "pose";
    case ParameterType::object:
      return "object";
    case ParameterType::person:
      return "person";
  }
  return "?";
}

/// A parameter value. Object and person references are names.
using ParameterValue = std::variant<double, long, bool, std::string, Eigen::Vector3d, Eigen::Isometry3d>;

/// One parameter of a task.
struct ParameterSpec {
  std::string name;                              ///< `duration`
  ParameterType type = ParameterType::floating;  ///< its type
  std::optional<ParameterValue> fallback;        ///< default; none means required
  double minimum = -INFINITY;                    ///< for numbers: the smallest accepted value
  double maximum = INFINITY;                     ///< for numbers: the largest accepted value
};

/// Values bound to a schema, by name.
class Parameters {
public:
  /// Sets `name` (no checking; use ParameterSchema::bind for that).
  void set(std::string name, ParameterValue value) {
    for (auto& entry : entries_)
      if (entry.first == name) {
        entry.second = std::move(value);
        return;
      }
    entries_.emplace_back(std::move(name), std::move(value));
  }
  /// The value of `name`, or nullptr.
  const ParameterValue* find(std::string_view name) const noexcept {
    for (const auto& entry : entries_)
      if (entry.first == name) return &entry.second;
    return nullptr;
  }
  /// The value of `name` as a T; throws ModelError when absent or of another type.
  template <class T>
  const T& get(std::string_view name) const {
    const ParameterValue* value = find(name);
    if (!value) throw ModelError("no parameter '" + std::string(name) + "'");
    if (const T* typed = std::get_if<T>(value)) return *typed;
    throw ModelError("parameter '" + std::string(name) + "' has another type");
  }
  /// A number parameter (float or int) as a double.
  double number(std::string_view name) const {
    const ParameterValue* value = find(name);
    if (value) {
      if (const double* d = std::get_if<double>(value)) return *d;
      if (const long* i = std::get_if<long>(value)) return static_cast<double>(*i);
    }
    throw ModelError("no number parameter '" + std::string(name) + "'");
  }
  /// All entries, in the order set.
  const std::vector<std::pair<std::string, ParameterValue>>& entries() const noexcept { return entries_; }

private:
  std::vector<std::pair<std::string, ParameterValue>> entries_;
};

/// The parameters a task accepts.
class ParameterSchema {
public:
  /// An empty schema.
  ParameterSchema() = default;
  /// From specs; throws ModelError on a duplicate name.
  explicit ParameterSchema(std::vector<ParameterSpec> specs) {
    for (auto& spec : specs) add(std::move(spec));
  }

  /// Parses the paper's form, `"duration=float period=float"`; throws ModelError naming the word.
  static ParameterSchema parse(std::string_view text) {
    ParameterSchema schema;
    ChainTable::for_each_word(text, [&](std::string_view word) {
      const auto equals = word.find('=');
      if (equals == std::string_view::npos || equals == 0)
        throw ModelError("parameter '" + std::string(word) +
                         "' must be written name=type (for example duration=float)");
      ParameterSpec spec;
      spec.name = std::string(word.substr(0, equals));
      spec.type = parse_type(word.substr(equals + 1));
      schema.add(std::move(spec));
    });
    return schema;
  }

  /// The type named `word` in the matrix file.
  static ParameterType parse_type(std::string_view word) {
    for (auto type : {ParameterType::floating, ParameterType::integer, ParameterType::boolean, ParameterType::text,
                      ParameterType::vector3, ParameterType::pose, ParameterType::object, ParameterType::person})
      if (word == type_name(type)) return type;
    throw ModelError("unknown parameter type '" + std::string(word) +
                     "' (known: float, int, bool, string, vector, pose, object, person)");
  }

  /// Adds a parameter; throws ModelError on a duplicate name.
  void add(ParameterSpec spec) {
    if (find(spec.name)) throw ModelError("parameter '" + spec.name + "' is declared twice");
    specs_.push_back(std::move(spec));
  }
  /// The spec of `name`, or nullptr.
  const ParameterSpec* find(std::string_view name) const noexcept {
    for (const auto& spec : specs_)
      if (spec.name == name) return &spec;
    return nullptr;
  }
  /// All specs.
  const std::vector<ParameterSpec>& specs() const noexcept { return specs_; }

  /// Checks `given` against the schema and fills defaults: unknown names, wrong types, values out of
  /// range and missing required parameters are ModelErrors that name the task and the parameter.
  Parameters bind(const std::string& task, const Parameters& given) const {
    for (const auto& [name, value] : given.entries())
      if (!find(name)) throw ModelError("task '" + task + "' has no parameter '" + name + "'" + known());
    Parameters bound;
    for (const auto& spec : specs_) {
      const ParameterValue* value = given.find(spec.name);
      if (!value) {
        if (!spec.fallback)
          throw ModelError("task '" + task + "' needs parameter '" + spec.name + "' (" + type_name(spec.type) + ")");
        bound.set(spec.name, *spec.fallback);
        continue;
      }
      ParameterValue checked = *value;
      if (!fits(spec.type, checked))
        throw ModelError("parameter '" + spec.name + "' of task '" + task + "' must be " + type_name(spec.type));
      if (const double* d = std::get_if<double>(&checked)) {
        if (!std::isfinite(*d) || *d < spec.minimum || *d > spec.maximum)
          throw ModelError("parameter '" + spec.name + "' of task '" + task + "' is " + std::to_string(*d) +
                           ", outside [" + std::to_string(spec.minimum) + ", " + std::to_string(spec.maximum) + "]");
      }
      bound.set(spec.name, std::move(checked));
    }
    return bound;
  }

private:
  // Whether `value` can stand for `type`; an int given for a float is widened in place.
  static bool fits(ParameterType type, ParameterValue& value) {
    switch (type) {
      case ParameterType::floating:
        if (const long* i = std::get_if<long>(&value)) {
          value = static_cast<double>(*i);
          return true;
        }
        return std::holds_alternative<double>(value);
      case ParameterType::integer:
        return std::holds_alternative<long>(value);
      case ParameterType::boolean:
        return std::holds_alternative<bool>(value);
      case ParameterType::text:
      case ParameterType::object:
      case ParameterType::person:
        return std::holds_alternative<std::string>(value);
      case ParameterType::vector3:
        return std::holds_alternative<Eigen::Vector3d>(value);
      case ParameterType::pose:
        return std::holds_alternative<Eigen::Isometry3d>(value);
    }
    return false;
  }
  std::string known() const {
    std::string out = specs_.empty() ? " (it takes none)" : " (it takes:";
    for (const auto& spec : specs_) out += " " + spec.name + "=" + type_name(spec.type);
    return specs_.empty() ? out : out + ")";
  }
  std::vector<ParameterSpec> specs_;
};

}  // namespace taskmatrix
