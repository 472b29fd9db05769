#pragma once

#include <jig/collision/collision_checker.h>
#include <jig/core/fixture.h>
#include <jig/core/frames.h>
#include <jig/plan/plan_result.h>
#include <jig/robot/robot_model.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace jig::execution {

struct ValidationOptions {
  double position_tolerance = 0.02;         ///< m a fixture may have moved (then adjusted)
  double angle_tolerance = 3 * M_PI / 180;  ///< rad
  double start_tolerance = 0.05;            ///< rad (Euclidean over the arm joints)
  /** rad: a joint-controlled segment up to this far from the robot gets a
   * straight joint move from the robot to its start prepended (after a compliant
   * segment that ended off its plan); farther is refused. */
  double join_tolerance = 0.5;
  /** m and rad: a workspace_force segment farther than start_tolerance from the
   * robot in joint space whose first tcp pose is within these of the robot's is
   * solved again from the robot's joints (after a compliant turn whose object
   * sprang back a little: a door's handle before its swing); farther is refused. */
  double compliant_position_tolerance = 0.02;
  double compliant_angle_tolerance = 6 * M_PI / 180;
  std::string tip_link = "gripper_tcp";
  double ik_tolerance = 1e-4;  ///< m and rad per adjusted waypoint
  int ik_iterations = 50;
};

struct ValidationResult {
  enum class Status {
    kOk,        ///< every tag as planned: run as is (first waypoint = the robot)
    kAdjusted,  ///< fixtures moved within tolerance: run `segment`, adjusted
    kRefused,   ///< do not run: `reason`
  };
  Status status = Status::kRefused;
  std::string reason;
  /** What to run: the segment with its first waypoint set to the robot's
   * configuration, adjusted when status is kAdjusted. */
  plan::Segment segment;
  std::vector<std::string> moved;  ///< fixtures whose change was applied
  std::string joined;  ///< "joined from 0.19 rad off its start" when a join move was prepended
  double max_ik_residual = 0;
  bool ok() const { return status != Status::kRefused; }
};

/** Checks a segment against the current fixtures just before it runs.
 *
 * Every tag must name a live fixture of the same generation whose world pose is
 * within the tolerance of the tag's `world_pose` (the pose at planning time).
 * A changed revision with an unchanged pose passes. When tags moved within
 * tolerance the segment is adjusted by Delta = new * old^-1 (about the world):
 * - a segment moving along a fixture (constraint has `along=`): every waypoint's
 *   tcp pose is moved by Delta;
 * - otherwise (a motion to a fixture): the change grows from none at the first
 *   waypoint to Delta at the last (the robot starts where it is).
 * Each moved waypoint is re-solved by damped least squares from the old one.
 * All moved tags must agree on Delta (within the tolerance). Fixtures whose
 * parent chain ends at a robot link are only checked for deletion and
 * generation (their world pose moves with the robot).
 * Finally the robot must be within `start_tolerance` of the (adjusted) start.
 *
 * Refusal reasons (exact):
 * - "fixture 'Handle' was deleted after the plan (revision 3)"
 * - "fixture 'Handle' was deleted and created again after the plan (generation 1, now 2)"
 * - "fixture 'Handle' moved 4.2 cm / 1.0° since revision 3 (now revision 5): beyond the
 *    2 cm / 3° tolerance"
 * - "fixtures 'Valve' and 'Handle' moved differently (1.5 cm / 0.0° apart): cannot adjust"
 * - "cannot adjust segment 2 for fixture 'Handle': waypoint 7 is unreachable (residual ...)"
 * - "the robot is 0.31 rad from the start of segment 2"
 * - "cannot start segment 4 from the robot's joints: waypoint 3 is unreachable from them
 *    (residual ...)"
 * (segment numbers are step + 1, as the planner's messages count steps). */
class SegmentValidator {
 public:
  /** @throws std::invalid_argument if the tip link is unknown. */
  SegmentValidator(const robot::RobotModel& model, ValidationOptions options = {});

  /** `base`: the robot's base in the world (for the tcp poses of waypoints);
   * `links`: world poses of robot links, for fixtures attached to the robot. */
  ValidationResult Validate(const plan::Segment& segment, const core::FixtureMap& fixtures,
                            const Eigen::VectorXd& current, const core::Pose& base,
                            const core::LinkPoseProvider& links = {}) const;

  const ValidationOptions& options() const { return options_; }

 private:
  const robot::RobotModel& model_;
  ValidationOptions options_;
  int tip_;
  std::vector<int> arm_;
};

/** Checks a segment (one the validator adjusted) against the world map the
 * checker holds: every joint line between waypoints, at states no point of the
 * robot moves more than `max_sweep` (m) between (CollisionChecker::MotionInCollision).
 * The voxels of the objects the segment handles are ignored, as the planner
 * ignores them: around each tagged graspable fixture (where it is now and where
 * it was planned), and for a tagged fixture that turns another (an Axis) the
 * volume its targets sweep about it. Solid fixtures riding on a robot link (a
 * tool in the hand) are checked as part of the robot. Returns "" or the reason:
 * "segment 3 collides between waypoints 4 and 5 (arm_link_5 with world at 40% of
 * the way, checked every 1.0 cm)". The checker's exclusions and attached boxes
 * are replaced. */
std::string CheckSegmentCollisions(collision::CollisionChecker& checker,
                                   const robot::RobotModel& model, const plan::Segment& segment,
                                   const core::FixtureMap& fixtures, const core::Pose& base,
                                   const core::LinkPoseProvider& links, double max_sweep = 0.01);

/** Fills each tag's world_pose from `fixtures` (as the planner does when it plans);
 * tags of fixtures that cannot be resolved are left as they are. */
void StampTagPoses(plan::Segment& segment, const core::FixtureMap& fixtures,
                   const core::LinkPoseProvider& links = {});

}  // namespace jig::execution
