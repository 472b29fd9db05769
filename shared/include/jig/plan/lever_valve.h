#pragma once

#include <vector>

#include <Eigen/Core>

#include <jig/core/fixture_store.h>
#include <jig/plan/plan_request.h>

namespace jig::plan {

/** The lever valve of the planning and execution tests and of the executor
 * benchmark, as operator "ana" (session 1) models it: a GraspCylinder `Handle`
 * along world y, 12 cm from the hub on its -y side, grasped from the robot's
 * side (radius 0.015 m, length 0.2 m, pregrasp 0.12 m), and the Axis `Valve`
 * about world +x through `hub` (m, world) that turns it 90 degrees down. */
core::FixtureStore LeverValveStore(const Eigen::Vector3d& hub = Eigen::Vector3d(0.95, -0.3, 1.0));

/** The four steps that turn it: TurnSteps("Handle", "Valve"). */
std::vector<PlanStep> LeverValveSteps();

}  // namespace jig::plan
