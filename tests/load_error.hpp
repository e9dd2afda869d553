#pragma once
// The LoadError a call throws, for tests that check where and why a load was refused.

#include <taskmatrix/core/error.hpp>

#include <catch2/catch.hpp>

namespace taskmatrix::test {

/// The LoadError that `f` throws (fails the test if it throws nothing).
template <class F>
LoadError load_error(F&& f) {
  try {
    f();
  } catch (const LoadError& error) {
    return error;
  }
  FAIL("expected a LoadError");
  return LoadError("", 0, "", "");
}

}  // namespace taskmatrix::test
