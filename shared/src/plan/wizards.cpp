#include <jig/core/fixture_kind.h>
#include <jig/core/text.h>
#include <jig/plan/wizards.h>

#include <algorithm>
#include <functional>
#include <stdexcept>

namespace jig::plan {
namespace {

PlanStep To(const std::string& fixture, const std::string& constraint) {
  PlanStep step;
  step.to = ConstraintRef{fixture, constraint};
  return step;
}

PlanStep Along(const std::string& fixture, const std::string& along, const std::string& to_fixture,
               const std::string& to) {
  PlanStep step = To(to_fixture, to);
  step.along = ConstraintRef{fixture, along};
  return step;
}

// The live fixture `name` of `fixtures`, or nullptr when this operator has not seen it.
const core::Fixture* Known(const core::FixtureMap& fixtures, const std::string& name) {
  const auto it = fixtures.find(name);
  return it == fixtures.end() || it->second.deleted ? nullptr : &it->second;
}

// Throws unless the fixture's kind has `trait`: "ROLE 'X' is a KIND, which WHAT (TRAIT: A, B)".
void RequireTrait(const core::FixtureMap& fixtures, const std::string& role,
                  const std::string& name,
                  const std::function<bool(const core::FixtureKind&)>& trait,
                  const std::string& lacks, const std::string& trait_name) {
  const core::Fixture* f = Known(fixtures, name);
  if (f == nullptr) return;
  const core::KindRegistry& registry = core::KindRegistry::Builtin();
  if (trait(registry.Get(f->kind))) return;
  std::vector<std::string> having;
  for (const std::string& kind : registry.Names()) {
    if (trait(registry.Get(kind))) having.push_back(kind);
  }
  throw std::invalid_argument(role + " '" + name + "' is a " + f->kind + ", which " + lacks + " (" +
                              trait_name + ": " + core::Join(having) + ")");
}

void RequireGraspable(const core::FixtureMap& fixtures, const std::string& grasp) {
  RequireTrait(
      fixtures, "GRASP", grasp, [](const core::FixtureKind& k) { return k.graspable(); },
      "a gripper cannot hold", "graspable");
}

// The constraint names of a live fixture (empty when unknown).
std::vector<std::string> ConstraintNames(const core::Fixture& f) {
  return core::KindRegistry::Builtin().Get(f.kind).ConstraintNames(f);
}

// Throws unless the fixture (when known) advertises every constraint of `needed`.
void RequireConstraints(const core::FixtureMap& fixtures, const std::string& role,
                        const std::string& name, const std::vector<std::string>& needed) {
  const core::Fixture* f = Known(fixtures, name);
  if (f == nullptr) return;
  const std::vector<std::string> names = ConstraintNames(*f);
  for (const std::string& c : needed) {
    if (std::find(names.begin(), names.end(), c) == names.end()) {
      throw std::invalid_argument(role + " '" + name + "' (a " + f->kind + ") has no constraint '" +
                                  c + "' (it has: " + core::Join(names) + ")");
    }
  }
}

// How many of `names` are PREFIX0, PREFIX1, ... in a row.
int CountNumbered(const std::vector<std::string>& names, const std::string& prefix) {
  int n = 0;
  while (std::find(names.begin(), names.end(), prefix + std::to_string(n)) != names.end()) ++n;
  return n;
}

// In to the grasp: pregrasp, then along the approach to the grasp.
std::vector<PlanStep> GraspSteps(const std::string& grasp) {
  return {To(grasp, "pregrasp"), Along(grasp, "approach", grasp, "grasp")};
}

}  // namespace

std::vector<PlanStep> TurnSteps(const std::string& grasp, const std::string& axis,
                                const core::FixtureMap& fixtures) {
  RequireGraspable(fixtures, grasp);
  RequireTrait(
      fixtures, "AXIS", axis, [](const core::FixtureKind& k) { return k.turns_subject(); },
      "turns nothing", "kinds that turn");
  std::vector<PlanStep> steps = GraspSteps(grasp);
  steps.push_back(Along(axis, "initial_to_goal", axis, "goal"));
  steps.push_back(Along(grasp, "approach", grasp, "pregrasp"));
  return steps;
}

std::vector<PlanStep> HingeSteps(const std::string& grasp, const std::string& latch,
                                 const std::string& hinge, const core::FixtureMap& fixtures) {
  RequireGraspable(fixtures, grasp);
  const auto turns = [](const core::FixtureKind& k) { return k.turns_subject(); };
  RequireTrait(fixtures, "LATCH", latch, turns, "turns nothing", "kinds that turn");
  RequireTrait(fixtures, "HINGE", hinge, turns, "turns nothing", "kinds that turn");
  if (latch == hinge) {
    throw std::invalid_argument("LATCH and HINGE are both '" + latch +
                                "' (the handle's axis and the door's are two fixtures)");
  }
  std::vector<PlanStep> steps = GraspSteps(grasp);
  steps.push_back(Along(latch, "initial_to_goal", latch, "goal"));
  // The door swung with the handle held turned.
  steps.push_back(Along(hinge, "initial_to_goal", hinge, "goal"));
  steps.push_back(Along(grasp, "approach", grasp, "pregrasp"));
  return steps;
}

std::vector<PlanStep> PickSteps(const std::string& grasp, const std::string& lift,
                                const std::string& drop, const core::FixtureMap& fixtures) {
  RequireGraspable(fixtures, grasp);
  RequireConstraints(fixtures, "LIFT", lift, {"along", "end"});
  std::vector<PlanStep> steps = GraspSteps(grasp);
  steps.push_back(Along(lift, "along", lift, "end"));
  if (!drop.empty()) {
    const std::vector<PlanStep> place = PlaceSteps(drop, fixtures);
    steps.insert(steps.end(), place.begin(), place.end());
  }
  return steps;
}

std::vector<PlanStep> PlaceSteps(const std::string& drop, const core::FixtureMap& fixtures) {
  RequireConstraints(fixtures, "DROP", drop, {"inside"});
  return {To(drop, "inside")};
}

std::vector<PlanStep> CutSteps(const std::string& path, const std::string& approach,
                               const core::FixtureMap& fixtures) {
  const core::Fixture* f = Known(fixtures, path);
  if (f == nullptr) {
    throw std::invalid_argument("no fixture named '" + path +
                                "' (a cut needs the PATH's vertices)");
  }
  RequireConstraints(fixtures, "PATH", path, {"start", "segment0", "vertex0"});
  RequireConstraints(fixtures, "APPROACH", approach, {"start", "along", "end"});
  const std::vector<std::string> names = ConstraintNames(*f);
  const int vertices = CountNumbered(names, "vertex");
  const int segments = CountNumbered(names, "segment");
  // Tool tip to the first vertex, in by the approach vector, every edge, out again.
  std::vector<PlanStep> steps{To(path, "start"), Along(approach, "along", approach, "end")};
  for (int k = 0; k < segments; ++k) {
    steps.push_back(Along(path, "segment" + std::to_string(k), path,
                          "vertex" + std::to_string((k + 1) % vertices)));
  }
  steps.push_back(Along(approach, "along", approach, "start"));
  return steps;
}

}  // namespace jig::plan
