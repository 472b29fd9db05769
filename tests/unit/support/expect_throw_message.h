#pragma once

// The exact-message checks of every unit test.

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

// Expects `statement` to throw std::invalid_argument whose what() is exactly `message`.
#define EXPECT_THROW_MESSAGE(statement, message)                        \
  do {                                                                  \
    try {                                                               \
      statement;                                                        \
      ADD_FAILURE() << "expected std::invalid_argument: " << (message); \
    } catch (const std::invalid_argument& e) {                          \
      EXPECT_EQ(std::string(e.what()), std::string(message));           \
    }                                                                   \
  } while (false)

namespace jig::test {

// The message of the std::invalid_argument `f` throws, or "(no error)".
inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace jig::test
