#pragma once
/// \file condition.hpp
/// Condition<R>: a Boolean function of robot and world state, usable as precondition or
/// incondition, that can say why it is false.

#include <taskmatrix/core/chain_set.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>

#include <memory>
#include <string>
#include <type_traits>
#include <utility>

namespace taskmatrix {

/// Who holds a chain, for messages: an array of names indexed by ChainId (nullptr or "" = nobody).
using ChainOwners = const char* const*;

/// Everything a condition may read. Plain references: building one costs nothing.
template <class R>
struct ConditionContext {
  const RobotModel<R>& model;    ///< the robot
  const RobotState<R>& robot;    ///< its state
  const WorldState& world;       ///< the world
  ChainSet chains_in_use{};      ///< chains held by running tasks
  ChainOwners owners = nullptr;  ///< optional: who holds each chain
};

/// The answer of Condition::explain(): the value and, when false, a sentence saying why.
struct ConditionReport {
  bool holds = false;  ///< the condition's value
  std::string reason;  ///< why it is false (which joint, how far off); empty when it holds
  /// The value.
  explicit operator bool() const noexcept { return holds; }
};

namespace detail {
/// The type-erased body of a condition. `why` is null on the fast path (no allocation there).
template <class R>
struct ConditionBase {
  explicit ConditionBase(std::string n) : name(std::move(n)) {}
  virtual ~ConditionBase() = default;
  virtual bool evaluate(const ConditionContext<R>& context, std::string* why) const = 0;
  std::string name;
};
}  // namespace detail

/// A shared, immutable condition. Copying it copies a pointer.
template <class R>
class Condition {
public:
  /// Wraps an implementation (see make_condition and the built-in conditions).
  explicit Condition(std::shared_ptr<const detail::ConditionBase<R>> impl) : impl_(std::move(impl)) {}

  /// The condition's name (`ready-to-wave`).
  const std::string& name() const noexcept { return impl_->name; }

  /// Evaluates without explanation. Allocation-free for the built-in conditions: safe in the tick.
  bool holds(const ConditionContext<R>& context) const { return impl_->evaluate(context, nullptr); }

  /// Evaluates and, when false, says why.
  ConditionReport explain(const ConditionContext<R>& context) const {
    ConditionReport report;
    report.holds = impl_->evaluate(context, &report.reason);
    if (report.holds) report.reason.clear();
    return report;
  }

  /// The implementation, for composition.
  const std::shared_ptr<const detail::ConditionBase<R>>& impl() const noexcept { return impl_; }

private:
  std::shared_ptr<const detail::ConditionBase<R>> impl_;
};

namespace detail {
template <class R, class F>
struct CallableCondition final : ConditionBase<R> {
  CallableCondition(std::string n, F f) : ConditionBase<R>(std::move(n)), function(std::move(f)) {}
  bool evaluate(const ConditionContext<R>& context, std::string* why) const override {
    if constexpr (std::is_invocable_r_v<bool, const F&, const ConditionContext<R>&, std::string*>) {
      return function(context, why);
    } else {
      const bool value = function(context);
      if (!value && why) *why = "'" + this->name + "' is false";
      return value;
    }
  }
  F function;
};
}  // namespace detail

/// A user-defined condition from any callable: `bool(const ConditionContext<R>&)`, or
/// `bool(const ConditionContext<R>&, std::string* why)` to explain itself (`why` may be null).
template <class R, class F>
Condition<R> make_condition(std::string name, F function) {
  static_assert(std::is_invocable_r_v<bool, const F&, const ConditionContext<R>&> ||
                    std::is_invocable_r_v<bool, const F&, const ConditionContext<R>&, std::string*>,
                "TASKMATRIX_CONDITION_CALLABLE_SIGNATURE: a condition callable must be "
                "bool(const ConditionContext<R>&) or bool(const ConditionContext<R>&, std::string* why)");
  return Condition<R>(std::make_shared<const detail::CallableCondition<R, F>>(std::move(name), std::move(function)));
}

}  // namespace taskmatrix
