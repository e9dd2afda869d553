#pragma once
/// \file composite.hpp
/// and / or / not composition of conditions, with explanations that name the failing part.

#include <taskmatrix/condition/condition.hpp>

#include <initializer_list>
#include <vector>

namespace taskmatrix {

namespace detail {
template <class R>
struct AllOf final : ConditionBase<R> {
  AllOf(std::string n, std::vector<Condition<R>> p) : ConditionBase<R>(std::move(n)), parts(std::move(p)) {}
  bool evaluate(const ConditionContext<R>& context, std::string* why) const override {
    for (const auto& part : parts)
      if (!part.impl()->evaluate(context, why)) return false;  // the first false part explains
    return true;
  }
  std::vector<Condition<R>> parts;
};

template <class R>
struct AnyOf final : ConditionBase<R> {
  AnyOf(std::string n, std::vector<Condition<R>> p) : ConditionBase<R>(std::move(n)), parts(std::move(p)) {}
  bool evaluate(const ConditionContext<R>& context, std::string* why) const override {
    for (const auto& part : parts)
      if (part.impl()->evaluate(context, nullptr)) return true;
    if (why) {
      *why = "'" + this->name + "': none holds";
      for (const auto& part : parts) {
        std::string reason;
        part.impl()->evaluate(context, &reason);
        *why += "; " + reason;
      }
    }
    return false;
  }
  std::vector<Condition<R>> parts;
};

template <class R>
struct Not final : ConditionBase<R> {
  Not(std::string n, Condition<R> p) : ConditionBase<R>(std::move(n)), part(std::move(p)) {}
  bool evaluate(const ConditionContext<R>& context, std::string* why) const override {
    if (!part.impl()->evaluate(context, nullptr)) return true;
    if (why) *why = "'" + this->name + "': '" + part.name() + "' holds";
    return false;
  }
  Condition<R> part;
};

template <class R>
std::string join_names(const std::vector<Condition<R>>& parts, const char* op) {
  std::string out = "(";
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? op : "") + parts[i].name();
  return out + ")";
}
}  // namespace detail

/// True when every part holds; explains the first part that does not.
template <class R>
Condition<R> all_of(std::vector<Condition<R>> parts) {
  auto name = detail::join_names(parts, " and ");
  return Condition<R>(std::make_shared<const detail::AllOf<R>>(std::move(name), std::move(parts)));
}

/// True when some part holds; explains every part when none does.
template <class R>
Condition<R> any_of(std::vector<Condition<R>> parts) {
  auto name = detail::join_names(parts, " or ");
  return Condition<R>(std::make_shared<const detail::AnyOf<R>>(std::move(name), std::move(parts)));
}

/// True when `part` does not hold.
template <class R>
Condition<R> negation(Condition<R> part) {
  auto name = "not " + part.name();
  return Condition<R>(std::make_shared<const detail::Not<R>>(std::move(name), std::move(part)));
}

/// `a && b`: all_of({a, b}).
template <class R>
Condition<R> operator&&(const Condition<R>& a, const Condition<R>& b) {
  return all_of<R>({a, b});
}
/// `a || b`: any_of({a, b}).
template <class R>
Condition<R> operator||(const Condition<R>& a, const Condition<R>& b) {
  return any_of<R>({a, b});
}
/// `!a`: negation(a).
template <class R>
Condition<R> operator!(const Condition<R>& a) {
  return negation<R>(a);
}

}  // namespace taskmatrix
