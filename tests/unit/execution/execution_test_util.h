#pragma once

// Fixtures, scenes and plans shared by the execution tests.

#include <jig/core/fixture_store.h>
#include <jig/execution/segment_validation.h>
#include <jig/plan/lever_valve.h>
#include <jig/planning/planner.h>
#include <jig/robot/robot_model.h>
#include <jig/world/scene.h>
#include <support/chimp.h>

#include <string>

namespace jig::execution::testing {

using jig::test::Chimp;
using jig::test::Home;

constexpr double kHubX = 0.95, kHubY = -0.3, kHubZ = 1.0;

/** The shared lever valve fixtures (jig/plan/lever_valve.h). */
inline core::FixtureStore LeverStore() {
  return plan::LeverValveStore(Eigen::Vector3d(kHubX, kHubY, kHubZ));
}

/** The true valve of those fixtures: lever along world -y at angle 0, turning
 * about world +x (down); stops wider than the planned turn. */
inline world::Scene LeverScene(double coulomb = 2.0) {
  return world::Scene::FromString(
      "valve lever pose=\"0.95 -0.3 1.0 -90deg 0 -90deg\" kind=lever handle_length=0.25 "
      "stops=\"-10deg 110deg\" friction_coulomb=" +
          std::to_string(coulomb) + " friction_viscous=0.5\n",
      "lever.scene");
}

/** The four-step valve plan (pregrasp, approach, turn, retreat), tags stamped with
 * the fixtures' world poses. */
inline plan::PlanResult PlanValve(const core::FixtureMap& fixtures) {
  planning::Planner planner(Chimp());
  plan::PlanRequest r;
  r.id = "valve";
  r.time_budget_s = 5;
  r.steps = plan::LeverValveSteps();
  plan::PlanResult result = planner.Plan(r, fixtures, Home());
  for (auto& s : result.segments) StampTagPoses(s, fixtures);
  return result;
}

/** The plan, computed once for every test. */
inline const plan::PlanResult& ValvePlan() {
  static const plan::PlanResult plan = PlanValve(LeverStore().all());
  return plan;
}

}  // namespace jig::execution::testing
