#pragma once

#include <gtest/gtest.h>
#include <jig/core/fixture_kind.h>
#include <support/expect_throw_message.h>

#include <map>
#include <string>

namespace jig::core::test {

// A fixture of `kind` at `pose` in the world with `params` applied over the defaults.
inline Fixture MakeFixture(const std::string& kind, const std::string& name,
                           const std::map<std::string, std::string>& params = {},
                           const Pose& pose = Pose::Identity()) {
  Fixture f;
  f.name = name;
  f.kind = kind;
  f.pose = pose;
  KindRegistry::Builtin().ApplyParams(f, params);
  return f;
}

inline ConstraintContext ContextAt(const Pose& pose) {
  ConstraintContext context;
  context.fixture_in_world = pose;
  return context;
}

inline Constraint Find(const std::vector<Constraint>& constraints, const std::string& name) {
  for (const Constraint& c : constraints) {
    if (c.name == name) return c;
  }
  throw std::invalid_argument("no constraint " + name);
}

inline const KindRegistry& Registry() { return KindRegistry::Builtin(); }

inline std::vector<Constraint> ConstraintsOf(const Fixture& f, const ConstraintContext& context) {
  return Registry().Get(f.kind).Constraints(f, context);
}

// The constraints of `f` placed at `pose` in the world.
inline std::vector<Constraint> ConstraintsOf(const Fixture& f,
                                             const Pose& pose = Pose::Identity()) {
  return ConstraintsOf(f, ContextAt(pose));
}

// Refusing `params` on a valid fixture of `kind` (made with `base`) gives
// `message` and changes nothing.
inline void ExpectRefused(const std::string& kind, const std::map<std::string, std::string>& base,
                          const std::map<std::string, std::string>& params,
                          const std::string& message) {
  Fixture f = MakeFixture(kind, "F1", base);
  const Fixture before = f;
  EXPECT_THROW_MESSAGE(Registry().ApplyParams(f, params), message);
  EXPECT_EQ(f, before);
}

inline void ExpectRefused(const std::string& kind, const std::map<std::string, std::string>& params,
                          const std::string& message) {
  ExpectRefused(kind, {}, params, message);
}

}  // namespace jig::core::test
