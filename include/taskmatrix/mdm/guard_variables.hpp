#pragma once
/// \file guard_variables.hpp
/// What a macro task's guards read: the machine's variable table (its layout, GuardLayout), the
/// read-only view a C++ guard is given (GuardVariables) and the type of a C++ guard
/// (GuardFunction). A string guard (a muParser expression, mdm/detail/guard.hpp) and a C++ guard
/// read the same table, refreshed by the run just before the guard is evaluated.

#include <taskmatrix/core/error.hpp>

#include <cctype>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace taskmatrix {

/// Where each guard variable sits in a machine's variable table. The three built-ins come first
/// at fixed slots, so the run refreshes them by index: `t` (s since the machine started),
/// `holding` (objects held by the machine's hands), `failures` (task-failed messages from its
/// states so far). Then the numeric parameters, constant for a run (filled once, when the run is
/// made), then `<state>_active` and `<state>_done` for each state in declared order (refreshed
/// before each guard), then the C++ variables (`variable()`, computed before each guard).
struct GuardLayout {
  /// The slot of `t`.
  static constexpr std::size_t time = 0;
  /// The slot of `holding`.
  static constexpr std::size_t holding = 1;
  /// The slot of `failures`.
  static constexpr std::size_t failures = 2;
  /// How many built-in slots come before the parameters.
  static constexpr std::size_t builtins = 3;

  std::size_t parameters = 0;  ///< numeric parameters
  std::size_t states = 0;      ///< states (two slots each)
  std::size_t variables = 0;   ///< C++ variables

  /// The slot of numeric parameter `i` (in the order of MacroTask::parameter_variables_of()).
  constexpr std::size_t parameter(std::size_t i) const noexcept { return builtins + i; }
  /// The slot of `<state>_active` for state `state`.
  constexpr std::size_t active(std::size_t state) const noexcept { return builtins + parameters + 2 * state; }
  /// The slot of `<state>_done` for state `state`.
  constexpr std::size_t done(std::size_t state) const noexcept { return active(state) + 1; }
  /// The slot of C++ variable `i`.
  constexpr std::size_t variable(std::size_t i) const noexcept { return builtins + parameters + 2 * states + i; }
  /// The number of slots.
  constexpr std::size_t size() const noexcept { return variable(variables); }
};

namespace detail {
// A guard variable's name for a parameter or state: every character muParser does not take in a
// name (dashes, spaces, quotes...) becomes an underscore, and a leading digit gets one in front.
inline std::string guard_name(std::string name) {
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name.front()))) name.insert(name.begin(), '_');
  return name;
}
// True when guard_name(name) is `spelled`, without making the string (no allocation).
inline bool spelled_as(std::string_view name, std::string_view spelled) noexcept {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name.front()))) {
    if (spelled.empty() || spelled.front() != '_') return false;
    spelled.remove_prefix(1);
  }
  if (spelled.size() != name.size()) return false;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = std::isalnum(static_cast<unsigned char>(name[i])) || name[i] == '_' ? name[i] : '_';
    if (c != spelled[i]) return false;
  }
  return true;
}
}  // namespace detail

/// What a C++ guard reads: the machine's guard variables, with the values a string guard would
/// see at the same moment (refreshed just before the guard is called). Read-only, valid only
/// during the call. Every lookup is a scan of the names: no allocation. A name that is not a
/// variable of the machine throws ModelError, which the run handles as it handles any failing
/// guard (the guard does not hold; MacroRun::guard_errors() counts it).
class GuardVariables {
public:
  /// A view of `values` (laid out as `layout`, named by `names`).
  GuardVariables(const std::vector<std::string>& names, const double* values, const GuardLayout& layout) noexcept
      : names_(&names), values_(values), layout_(layout) {}

  /// `t`: s since the machine started.
  double t() const noexcept { return values_[GuardLayout::time]; }
  /// `holding`: objects held by the machine's hands.
  double holding() const noexcept { return values_[GuardLayout::holding]; }
  /// `failures`: task-failed messages from the machine's states so far (the current one included).
  double failures() const noexcept { return values_[GuardLayout::failures]; }
  /// Numeric parameter `name`, as declared (`start-value`) or as guards spell it (`start_value`).
  double parameter(std::string_view name) const {
    for (std::size_t i = 0; i < layout_.parameters; ++i)
      if (detail::spelled_as(name, (*names_)[layout_.parameter(i)])) return values_[layout_.parameter(i)];
    throw ModelError("a C++ guard reads parameter '" + std::string(name) +
                     "', which is not a numeric parameter of the machine");
  }
  /// `<state>_active`: 1 while state `state` (its declared name, or as guards spell it) runs.
  double active(std::string_view state) const { return values_[layout_.active(state_slot(state))]; }
  /// `<state>_done`: how often state `state` (its declared name, or as guards spell it) completed.
  double done(std::string_view state) const { return values_[layout_.done(state_slot(state))]; }
  /// Variable `name` as a string guard writes it (`t`, `speed`, `get_ready_done`, a C++ variable).
  double operator[](std::string_view name) const {
    if (const double* value = find(name)) return *value;
    throw ModelError("a C++ guard reads '" + std::string(name) + "', which is not a guard variable of the machine");
  }
  /// Variable `name` as a string guard writes it, or null when the machine has none of that name.
  const double* find(std::string_view name) const noexcept {
    for (std::size_t i = 0; i < names_->size(); ++i)
      if ((*names_)[i] == name) return values_ + i;
    return nullptr;
  }
  /// The variables' names, in table order (MacroTask::variable_names()).
  const std::vector<std::string>& names() const noexcept { return *names_; }
  /// The value in slot `slot` (see GuardLayout); `slot` must be below layout().size().
  double slot(std::size_t slot) const noexcept { return values_[slot]; }
  /// Where each variable sits.
  const GuardLayout& layout() const noexcept { return layout_; }

private:
  std::size_t state_slot(std::string_view state) const {
    constexpr std::string_view suffix = "_active";
    for (std::size_t k = 0; k < layout_.states; ++k) {
      std::string_view spelled = (*names_)[layout_.active(k)];
      spelled.remove_suffix(suffix.size());
      if (detail::spelled_as(state, spelled)) return k;
    }
    throw ModelError("a C++ guard reads state '" + std::string(state) + "', which is not a state of the machine");
  }

  const std::vector<std::string>* names_;
  const double* values_;
  GuardLayout layout_;
};

/// A guard written in C++ (`MacroBuilder::when(callable)`): true when the transition may fire.
/// Called in the tick: it must not allocate, block or do I/O; it may be called from the thread of
/// any manager running the machine, so it must be safe to call concurrently (const, no shared
/// mutable state without care). A throw is a guard that does not hold.
using GuardFunction = std::function<bool(const GuardVariables&)>;

}  // namespace taskmatrix
