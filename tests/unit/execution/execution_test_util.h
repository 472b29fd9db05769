#pragma once

// Fixtures, scenes and plans shared by the execution tests.

#include <string>

#include "jig/core/fixture_store.h"
#include "jig/execution/segment_validation.h"
#include "jig/planning/planner.h"
#include "jig/robot/robot_model.h"
#include "jig/world/scene.h"

namespace jig::execution::testing {

inline const robot::RobotModel& Chimp() {
  static const robot::RobotModel model =
      robot::RobotModel::FromUrdfFile(std::string(JIG_SOURCE_DIR) + "/config/robots/chimp.urdf");
  return model;
}

inline Eigen::VectorXd Home() { return Chimp().Clamp(Eigen::VectorXd::Zero(Chimp().num_variables())); }

constexpr double kHubX = 0.95, kHubY = -0.3, kHubZ = 1.0;

/** The planner tests' lever valve: a handle along world y 12 cm from the hub on
 * its -y side, the Axis (world +x) turning it 90 degrees down. */
inline core::FixtureStore LeverStore() {
  core::FixtureStore store;
  core::Author ana{"ana", 1};
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(-1, 0, 0);
  r.col(1) = Eigen::Vector3d(0, 0, 1);
  r.col(2) = Eigen::Vector3d(0, 1, 0);
  core::Pose handle{Eigen::Vector3d(kHubX, kHubY - 0.12, kHubZ), Eigen::Quaterniond(r)};
  store.Apply(store.PrepareCreate(ana, "GraspCylinder", "Handle", core::FrameRef::World(), handle,
                                  {{"radius", "0.015"}, {"length", "0.2"}, {"pregrasp_offset", "0.12"}}));
  core::Pose hub{Eigen::Vector3d(kHubX, kHubY, kHubZ), Eigen::Quaterniond::Identity()};
  store.Apply(store.PrepareCreate(ana, "Axis", "Valve", core::FrameRef::World(), hub,
                                  {{"points", "0 0.1 0; 0 0 0.1; 0 -0.1 0"},
                                   {"labels", "min:0 max:90deg goal:90deg"},
                                   {"target", "Handle"}}));
  return store;
}

/** The true valve of those fixtures: lever along world -y at angle 0, turning
 * about world +x (down); stops wider than the planned turn. */
inline world::Scene LeverScene(double coulomb = 2.0) {
  return world::Scene::FromString(
      "valve lever pose=\"0.95 -0.3 1.0 -90deg 0 -90deg\" kind=lever handle_length=0.25 "
      "stops=\"-10 110\" friction_coulomb=" + std::to_string(coulomb) + " friction_viscous=0.5\n",
      "lever.scene");
}

/** The four-step valve plan (pregrasp, approach, turn, retreat), tags stamped with
 * the fixtures' world poses. */
inline planning::PlanResult PlanValve(const core::FixtureMap& fixtures) {
  planning::Planner planner(Chimp());
  planning::PlanRequest r;
  r.id = "valve";
  r.time_budget_s = 5;
  r.steps = planning::ParsePlanSteps(
      "Plan(to=Handle.pregrasp); Plan(along=Handle.approach, to=Handle.grasp); "
      "Plan(along=Valve.initial_to_goal, to=Valve.goal); Plan(along=Handle.approach, to=Handle.pregrasp)");
  planning::PlanResult result = planner.Plan(r, fixtures, Home());
  for (auto& s : result.segments) StampTagPoses(s, fixtures);
  return result;
}

/** The plan, computed once for every test. */
inline const planning::PlanResult& ValvePlan() {
  static const planning::PlanResult plan = PlanValve(LeverStore().all());
  return plan;
}

}  // namespace jig::execution::testing
