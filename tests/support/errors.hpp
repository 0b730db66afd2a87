#pragma once
// The message of the error a call raises, for the tests that check what a refusal says.
#include <string>
#include <utility>

#include "gecco/core/error.hpp"

namespace gecco::test {

/// What the gecco::Error thrown by f() says, or "(no error)" when it throws none: a check for a
/// phrase then fails with that in its message, and a check that a phrase is absent passes.
template <typename F>
std::string errorOf(F&& f) {
  try {
    std::forward<F>(f)();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace gecco::test
