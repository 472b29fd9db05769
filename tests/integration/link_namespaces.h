// What every test across a shaped link needs: a skip that says why when network
// namespaces are not available here, and a child process's environment.
#pragma once

#include <gtest/gtest.h>
#include <harness.h>
#include <jig/link/harness.h>

#include <map>
#include <string>

namespace jig::testing {

inline jig::core::SubprocessOptions WithEnv(std::map<std::string, std::string> env) {
  jig::core::SubprocessOptions options;
  options.env = std::move(env);
  return options;
}

}  // namespace jig::testing

#define SKIP_WITHOUT_NAMESPACES()                                                     \
  do {                                                                                \
    const std::string why = ::jig::link::NamespacesUnavailable();                     \
    if (!why.empty()) GTEST_SKIP() << "skipped: no network namespaces here: " << why; \
  } while (0)
