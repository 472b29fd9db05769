#pragma once

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

// Expects `statement` to throw std::invalid_argument whose what() is exactly `message`.
#define EXPECT_THROW_MESSAGE(statement, message)                                    \
  do {                                                                              \
    try {                                                                           \
      statement;                                                                    \
      ADD_FAILURE() << "expected std::invalid_argument: " << (message);             \
    } catch (const std::invalid_argument& e) {                                      \
      EXPECT_EQ(std::string(e.what()), std::string(message));                       \
    }                                                                               \
  } while (false)
