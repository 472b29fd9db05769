#pragma once

#include <jig/core/fixture.h>
#include <jig/plan/plan_request.h>

#include <string>
#include <vector>

namespace jig::plan {

/** The wizards: composite requests for the common tasks, built from fixtures.
 *
 * Each builder checks the fixtures that `fixtures` holds by what their kinds can
 * do (graspable, turns its subject, the constraints the steps use). A fixture it
 * does not hold (one that has not reached this operator yet) is not checked: the
 * planner refuses it if it never appears. Messages name the role of the bad
 * fixture, e.g. "GRASP 'Lid' is a Box, which a gripper cannot hold (graspable:
 * GraspCylinder)". */

/** Turning a valve: to `grasp`'s pregrasp, in along its approach to the grasp,
 * along `axis`'s initial_to_goal to its goal, back out to the pregrasp.
 * @throws std::invalid_argument when `grasp` is not graspable or `axis` turns nothing. */
std::vector<PlanStep> TurnSteps(const std::string& grasp, const std::string& axis,
                                const core::FixtureMap& fixtures);

/** Opening a door: to the handle's `grasp` pregrasp, in along its approach, the
 * handle turned along `latch`'s initial_to_goal to its goal, then, still holding
 * it turned, the door swung about its hinge along `hinge`'s initial_to_goal to
 * its goal, and back out along the grasp's approach to its pregrasp. `hinge`
 * turns the grasp too (its target is `grasp`): the planner carries the handle
 * where the latch turn left it.
 * @throws std::invalid_argument when `grasp` is not graspable, `latch` or `hinge`
 *         turns nothing, or both are the same fixture. */
std::vector<PlanStep> HingeSteps(const std::string& grasp, const std::string& latch,
                                 const std::string& hinge, const core::FixtureMap& fixtures);

/** Picking up: to `grasp`'s pregrasp, in to the grasp, along `lift` (a Vector) to its
 * end; with a `drop` (not empty), then into that box.
 * @throws std::invalid_argument when `grasp` is not graspable, `lift` has no `along`
 *         and `end`, or `drop` no `inside`. */
std::vector<PlanStep> PickSteps(const std::string& grasp, const std::string& lift,
                                const std::string& drop, const core::FixtureMap& fixtures);

/** Placing: the pick's place step alone, the gripper into `drop`'s box, for a
 * piece the robot has carried to where it can reach the box (by driving, after
 * the pick's liftoff was planned from where the piece was).
 * @throws std::invalid_argument when `drop` has no `inside`. */
std::vector<PlanStep> PlaceSteps(const std::string& drop, const core::FixtureMap& fixtures);

/** Cutting a path: the tool tip to `path`'s start, in along `approach` to its end,
 * along every segment of the path to the vertex it ends at, and out along
 * `approach` back to its start.
 * @throws std::invalid_argument when `path` is not in `fixtures` (its vertices are
 *         needed), has no segments and vertices, or `approach` no `along`, `start`
 *         and `end`. */
std::vector<PlanStep> CutSteps(const std::string& path, const std::string& approach,
                               const core::FixtureMap& fixtures);

}  // namespace jig::plan
