#pragma once
/// \file matrix_conditions.hpp
/// The builders of the condition elements (`postural`, `chains-free`, `balance`, `all`, `any`, `not`), the
/// rows of MatrixElements<R>::conditions(): each makes the condition of one element, whose
/// children and attributes the loader has checked.

#include <taskmatrix/condition/chain_free.hpp>
#include <taskmatrix/condition/composite.hpp>
#include <taskmatrix/condition/postural.hpp>
#include <taskmatrix/io/detail/matrix_entries.hpp>
#include <taskmatrix/io/detail/matrix_reader.hpp>
#include <taskmatrix/io/detail/word_lists.hpp>
#include <taskmatrix/io/matrix_applicability.hpp>
#include <taskmatrix/matrix/not_applicable.hpp>
#include <taskmatrix/skill/balance.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace taskmatrix::io::detail {

/// `<postural>`: true when the robot is at the posture (`posture`, `posture-chains`), at rest.
template <class R>
Condition<R> build_postural_condition(MatrixLoader<R>& loader, ConditionItem<R>& item) {
  const PostureTolerance t = loader.tolerance(item.node);
  return postural_condition<R>(item.name, loader.target_posture(item.node, item.info.uses, item.needs), t);
}

/// `<chains-free>`: true when the chain request `chains` could be granted now.
template <class R>
Condition<R> build_chains_free_condition(MatrixLoader<R>& loader, ConditionItem<R>& item) {
  const std::string chains =
      loader.reader().required(item.node, "chains", "the chains that must be free (chains=\"singlearm base\")");
  try {
    return Condition<R>(std::make_shared<const taskmatrix::detail::ChainsFreeCondition<R>>(
        item.name, loader.model().chains.parse(chains)));
  } catch (const ModelError& error) {
    if (loader.rules().note_lacking(chains, item.needs)) return not_applicable_condition<R>(item.name, "");
    loader.reader().fail(item.node, std::string("chains: ") + error.what() + ": use chains this robot has");
  }
}

/// `<balance>`: true when the centre of mass is over the feet (skill/balance.hpp), `margin` m
/// inside their support polygon. Not applicable on a robot without legs, with MissingParts::keep.
template <class R>
Condition<R> build_balance_condition(MatrixLoader<R>& loader, ConditionItem<R>& item) {
  const ElementReader& reader = loader.reader();
  BalanceOptions options;
  options.margin = reader.number(item.node, "margin", options.margin);
  if (!(options.margin >= 0) || !std::isfinite(options.margin))
    reader.fail(item.node, "attribute 'margin' must be a distance of 0 m or more");
  options.contact_height = reader.number(item.node, "contact-height", options.contact_height);
  if (!(options.contact_height > 0) || !std::isfinite(options.contact_height))
    reader.fail(item.node, "attribute 'contact-height' must be a positive distance");
  options.feet = reader.names(item.node, "feet");
  try {
    return balance_condition<R>(item.name, loader.model(), options);
  } catch (const ModelError& error) {
    if (options.feet.empty() && loader.rules().note_lacking("rightleg leftleg", item.needs))
      return not_applicable_condition<R>(item.name, "");
    reader.fail(item.node, error.what());
  }
}

/// The conditions `of` names (`one`: it must name exactly one), resolved and recorded as used.
template <class R>
std::vector<Condition<R>> combined_conditions(MatrixLoader<R>& loader, ConditionItem<R>& item, bool one) {
  loader.reader().required(item.node, "of", "the conditions it combines (of=\"a b\")");
  const auto names = loader.reader().names(item.node, "of");
  if (one && names.size() != 1)
    loader.reader().fail(item.node, "<not> negates one condition: give of=\"name\" with one name");
  std::vector<Condition<R>> parts;
  for (const auto& part : names) {
    parts.push_back(loader.resolve_condition(part, item.node));
    use(item.info.uses, Reference::Kind::condition, part);
    loader.rules().note_condition("condition", part, parts.back(), item.needs);
  }
  return parts;
}

/// `<all>`: true when every condition `of` names holds.
template <class R>
Condition<R> build_all_condition(MatrixLoader<R>& loader, ConditionItem<R>& item) {
  return Condition<R>(
      std::make_shared<const taskmatrix::detail::AllOf<R>>(item.name, combined_conditions(loader, item, false)));
}

/// `<any>`: true when one of the conditions `of` names holds.
template <class R>
Condition<R> build_any_condition(MatrixLoader<R>& loader, ConditionItem<R>& item) {
  return Condition<R>(
      std::make_shared<const taskmatrix::detail::AnyOf<R>>(item.name, combined_conditions(loader, item, false)));
}

/// `<not>`: true when the one condition `of` names does not hold.
template <class R>
Condition<R> build_not_condition(MatrixLoader<R>& loader, ConditionItem<R>& item) {
  return Condition<R>(
      std::make_shared<const taskmatrix::detail::Not<R>>(item.name, combined_conditions(loader, item, true).front()));
}

}  // namespace taskmatrix::io::detail
