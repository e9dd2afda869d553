#pragma once
/// \file guard.hpp
/// String guards of macro tasks: muParser expressions over the machine's guard variables,
/// compiled to byte code when a run is made, so that the tick only evaluates. The only header of
/// the library that includes muParser: everything else sees detail::Guard.

#include <taskmatrix/core/error.hpp>

#include <muParser.h>

#include <cstddef>
#include <memory>
#include <string>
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

// A compiled string guard bound to a run's variable table (which must outlive it and never be
// resized: the byte code holds pointers into it). Empty (default-made): no string guard.
class Guard {
public:
  Guard() = default;
  // Compiles `expression` over `names` bound to `values`; throws ModelError saying where it is wrong.
  Guard(const std::string& expression, const std::vector<std::string>& names, std::vector<double>& values,
        const std::string& where)
      : parser_(compile_guard(expression, names, values, where)) {}

  // Compiles `expression` over `names` once, against zeros, to check it; throws ModelError.
  static void check(const std::string& expression, const std::vector<std::string>& names, const std::string& where) {
    std::vector<double> trial(names.size(), 0.0);
    compile_guard(expression, names, trial, where);
  }

  // True when there is an expression.
  explicit operator bool() const noexcept { return parser_ != nullptr; }
  // The expression's value over the variables' current values (byte code: no allocation). It may
  // throw (muParser's errors); the run handles that as a guard that does not hold.
  double evaluate() const { return parser_->Eval(); }

private:
  std::unique_ptr<mu::Parser> parser_;
};

}  // namespace taskmatrix::detail
