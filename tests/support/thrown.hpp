// Test support: the message of the exception a piece of code throws, for tests that
// compare error sentences.
#pragma once

#include <string>
#include <utility>

namespace selfsim::test_support {

// The what() of the `E` that `body` throws, or "" if it throws nothing. Any other
// exception passes through, so the test fails on it.
template <typename E, typename F>
std::string thrown_message(F&& body) {
  try {
    std::forward<F>(body)();
  } catch (const E& error) {
    return error.what();
  }
  return "";
}

}  // namespace selfsim::test_support
