#pragma once
/// \file chain_free.hpp
/// The chain condition (paper III-A): the chains a task needs can all be granted now.

#include <taskmatrix/condition/condition.hpp>

namespace taskmatrix {

namespace detail {
template <class R>
struct ChainsFreeCondition final : ConditionBase<R> {
  ChainsFreeCondition(std::string n, ChainRequest r) : ConditionBase<R>(std::move(n)), request(r) {}
  bool evaluate(const ConditionContext<R>& context, std::string* why) const override {
    const ChainResolution resolution = context.model.chains.resolve(request, context.chains_in_use);
    if (!resolution && why) {
      const ChainOwners owners = context.owners;
      *why = "'" + this->name + "': " + context.model.chains.describe(request, resolution, [owners](ChainId id) {
        return owners && owners[id] ? std::string(owners[id]) : std::string();
      });
    }
    return static_cast<bool>(resolution);
  }
  ChainRequest request;
};
}  // namespace detail

/// True when the chain request (`"singlearm base"`) can be granted in full against the chains in
/// use. Throws ModelError at construction for a chain the robot does not know.
template <class R>
Condition<R> chains_free(const RobotModel<R>& model, std::string_view request) {
  return Condition<R>(std::make_shared<const detail::ChainsFreeCondition<R>>(
      "chains-free(" + std::string(request) + ")", model.chains.parse(request)));
}

}  // namespace taskmatrix
