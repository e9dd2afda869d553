#pragma once
/// \file guard.hpp
/// String guards of macro tasks: muParser expressions over the machine's guard variables,
/// compiled to byte code when a run is made, so that the tick only evaluates. The only header of
/// the library that includes muParser: everything else sees detail::Guard.

#include <taskmatrix/core/error.hpp>

#include <muParser.h>

#include <cctype>
#include <charconv>
#include <cstddef>
#include <memory>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace taskmatrix::detail {

// `not(x)` in guards: 1 when x is 0, else 0.
inline double guard_not(double x) { return x == 0 ? 1.0 : 0.0; }

// Compiles `expression` over `names` bound to `values`; throws ModelError saying where it is wrong.
inline std::unique_ptr<mu::Parser> compile_guard(const std::string& expression, const std::vector<std::string>& names,
                                                 std::vector<double>& values, const std::string& where) {
  // A guard reads; it never writes. muParser would let `holding = 0` (or `t += 1`) assign to the
  // variable the run reads its state from, so any `=` outside ==, <=, >= and != is refused.
  for (std::size_t i = 0; i < expression.size(); ++i) {
    if (expression[i] != '=') continue;
    if (i + 1 < expression.size() && expression[i + 1] == '=') {
      ++i;
      continue;
    }
    if (i > 0 && (expression[i - 1] == '<' || expression[i - 1] == '>' || expression[i - 1] == '!')) continue;
    throw ModelError(where + ": guard '" + excerpt(expression) + "' assigns (the '=' at character " +
                     std::to_string(i + 1) + "): a guard only reads its variables; compare with ==");
  }
  auto parser = std::make_unique<mu::Parser>();
  try {
    for (std::size_t i = 0; i < names.size(); ++i) parser->DefineVar(names[i], &values[i]);
    parser->DefineFun("not", &guard_not);
    parser->SetExpr(expression);
    parser->Eval();  // parses now, so that the tick only runs byte code
    if (parser->GetNumResults() != 1)
      throw ModelError(where + ": guard '" + excerpt(expression) + "' gives " +
                       std::to_string(parser->GetNumResults()) +
                       " values (a comma outside a function's arguments?); a guard is one expression");
  } catch (const mu::Parser::exception_type& error) {
    throw ModelError(where + ": guard '" + excerpt(expression) + "' is not valid: " + excerpt(error.GetMsg()) +
                     " (at character " + std::to_string(error.GetPos() + 1) + "; guards may use " + listed(names) +
                     ", numbers, comparisons, &&, ||, not(x) and muParser's functions)");
  }
  return parser;
}

// The commonest guard, one variable compared with a number (`holding > 0`, `t >= 2.5`), read
// directly: `values[variable] op constant`, the same comparison muParser's byte code makes, with
// neither its stack nor its call. Anything else stays muParser's.
struct Comparison {
  enum Op : unsigned char { none, less, less_equal, greater, greater_equal, equal, not_equal };
  Op op = none;
  std::size_t variable = 0;
  double constant = 0;

  // The comparison `expression` is, over `names`; op == none when it is anything else.
  static Comparison of(const std::string& expression, const std::vector<std::string>& names) {
    Comparison c;
    std::size_t at = 0;
    const auto blanks = [&] {
      while (at < expression.size() && (expression[at] == ' ' || expression[at] == '\t')) ++at;
    };
    blanks();
    const std::size_t name_start = at;
    while (at < expression.size() &&
           (std::isalnum(static_cast<unsigned char>(expression[at])) || expression[at] == '_'))
      ++at;
    const std::string name = expression.substr(name_start, at - name_start);
    std::size_t index = names.size();
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) index = i;
    if (index == names.size()) return c;
    blanks();
    static constexpr std::pair<const char*, Op> ops[] = {{"<=", less_equal}, {">=", greater_equal}, {"==", equal},
                                                         {"!=", not_equal},  {"<", less},           {">", greater}};
    Op op = none;
    for (const auto& [text, value] : ops)
      if (expression.compare(at, std::char_traits<char>::length(text), text) == 0) {
        op = value;
        at += std::char_traits<char>::length(text);
        break;
      }
    if (op == none) return c;
    blanks();
    // A plain decimal number only (digits, one point): muParser reads exactly these the same way.
    const std::size_t number_start = at;
    bool digits = false, point = false;
    for (; at < expression.size(); ++at) {
      const char ch = expression[at];
      if (ch >= '0' && ch <= '9')
        digits = true;
      else if (ch == '.' && !point)
        point = true;
      else
        break;
    }
    if (!digits) return c;
    const std::size_t number_end = at;
    blanks();
    if (at != expression.size()) return c;
    double constant = 0;
    const char* first = expression.data() + number_start;
    const char* last = expression.data() + number_end;
    const auto [end, error] = std::from_chars(first, last, constant);  // the C locale's reading, always
    if (error != std::errc() || end != last) return c;
    c.op = op;
    c.variable = index;
    c.constant = constant;
    return c;
  }
  // Its value over `values`.
  double evaluate(const double* values) const noexcept {
    const double x = values[variable];
    switch (op) {
      case less:
        return x < constant ? 1.0 : 0.0;
      case less_equal:
        return x <= constant ? 1.0 : 0.0;
      case greater:
        return x > constant ? 1.0 : 0.0;
      case greater_equal:
        return x >= constant ? 1.0 : 0.0;
      case equal:
        return x == constant ? 1.0 : 0.0;
      case not_equal:
        return x != constant ? 1.0 : 0.0;
      case none:
        break;
    }
    return 0.0;
  }
};

// A compiled string guard bound to a run's variable table (which must outlive it and never be
// resized: the byte code holds pointers into it). Empty (default-made): no string guard. A guard
// that is one comparison of a variable with a number is read directly (Comparison); any other is
// muParser's byte code.
class Guard {
public:
  Guard() = default;
  // Compiles `expression` over `names` bound to `values`; throws ModelError saying where it is wrong.
  Guard(const std::string& expression, const std::vector<std::string>& names, std::vector<double>& values,
        const std::string& where)
      : parser_(compile_guard(expression, names, values, where)),
        comparison_(Comparison::of(expression, names)),
        values_(values.data()) {}

  // Compiles `expression` over `names` once, against zeros, to check it; throws ModelError.
  static void check(const std::string& expression, const std::vector<std::string>& names, const std::string& where) {
    std::vector<double> trial(names.size(), 0.0);
    compile_guard(expression, names, trial, where);
  }

  // True when there is an expression.
  explicit operator bool() const noexcept { return parser_ != nullptr; }
  // The expression's value over the variables' current values (byte code: no allocation). It may
  // throw (muParser's errors); the run handles that as a guard that does not hold.
  double evaluate() const {
    if (comparison_.op != Comparison::none) return comparison_.evaluate(values_);
    return parser_->Eval();
  }
  // True when the guard is read directly, without muParser (for the tests).
  bool direct() const noexcept { return comparison_.op != Comparison::none; }

private:
  std::unique_ptr<mu::Parser> parser_;  // also for a direct guard: it checked the expression
  Comparison comparison_;
  const double* values_ = nullptr;
};

}  // namespace taskmatrix::detail
