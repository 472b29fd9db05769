#pragma once

#include <jig/core/fixture_kind.h>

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

}  // namespace jig::core::test
