#pragma once

#include <jig/collision/collision_checker.h>
#include <jig/core/fixture.h>
#include <jig/plan/plan_request.h>
#include <jig/plan/plan_result.h>
#include <jig/robot/robot_model.h>

#include <chrono>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace octomap {
class OcTree;
}

namespace jig::planning {

/** m and rad: how far from its along region (per TSR coordinate) any waypoint of
 * an `along=` step that went around an obstacle on the manifold may be. */
inline constexpr double kManifoldTolerance = 1e-3;

/** How `along=` steps are planned. */
enum class AlongMethod {
  kContinuation,   ///< ours: continuation along the manifold's free coordinate with DLS IK,
                   ///< around obstacles on the manifold (PlannerOptions::manifold_detours)
  kProjected,      ///< OMPL RRTConnect on a ProjectedStateSpace (baseline)
  kAtlas,          ///< OMPL RRTConnect on an AtlasStateSpace (baseline)
  kTangentBundle,  ///< OMPL RRTConnect on a TangentBundleStateSpace (baseline)
};

struct PlannerOptions {
  std::string tip_link = "gripper_tcp";
  std::string gripper = "right";  ///< the gripper name fixtures refer to
  AlongMethod along_method = AlongMethod::kContinuation;
  /** Goal samples tried per free-space step before giving up on that branch. */
  int goal_samples = 48;
  /** Only the first goal sample (commit early, as the paper's system did). */
  bool commit_early = false;
  /** Plan the rest of the request from each goal sample of a free-space step
   * before the free motion to it, so the constrained steps that follow (a turn
   * that needs joint range, a cut) choose among the samples cheaply. */
  bool lookahead = true;
  double continuation_step = 0.01;        ///< m between continuation waypoints
  double continuation_angle_step = 0.05;  ///< rad between continuation waypoints
  double max_joint_jump = 0.25;           ///< rad between consecutive continuation waypoints
  /** Continuation: each waypoint's IK starts from the previous one moved this
   * fraction of its way to the middle of the joint ranges in the tip's null space
   * (keeps range for long turns); 0 turns it off. */
  double limit_avoidance = 0.05;
  /** m: on every joint path the planner returns (free motions, and between the
   * waypoints of constrained ones) no point of the robot, tools in the hand
   * included, moves more than this between two states checked for collision
   * (CollisionChecker::MotionInCollision). An obstacle at least this thick
   * cannot slip between them. */
  double max_sweep = 0.01;
  /** When the continuation of an `along=` step collides, plan that step on its
   * constraint manifold instead: OMPL RRTConnect (a bidirectional tree, as CBiRRT)
   * on an AtlasStateSpace, which uses the arm's redundant joints to go around the
   * obstacle. Only the pieces of the step (turns in quarters) whose continuation
   * collides are replanned, towards where the continuation would have ended them.
   * Every waypoint of such a detour is on the along region within
   * kManifoldTolerance and every motion between waypoints passes the max_sweep
   * check. Detours are tried only where continuation alone finds no plan and a
   * continuation collided: the search then runs again with them, so a request
   * that continuation solves gets the same plan as without them. Off: a
   * colliding continuation fails the step (the ablation). */
  bool manifold_detours = true;
  /** s: the most one step's detour on the manifold may take (within the request's
   * budget). */
  double detour_budget_s = 1.0;
  double velocity_scale = 0.5;  ///< fraction of the URDF velocity limits used
  std::uint32_t seed = 1;
};

/** Plans composite requests over fixtures: one segment per step, tagged with
 * the fixtures it satisfies. Holds no DDS; the service wires it.
 *
 * How fixtures are read:
 * - A constraint's subject `gripper:<name>` is the tip link; `fixture:<F>` is F
 *   held by the gripper: a world fixture (a valve handle an Axis turns) moves with
 *   the gripper and later steps see it where it was left; a fixture whose parent
 *   chain ends at a robot link (a tool attached to the gripper) rides on it, and a
 *   RotaryCutTool subject is its cutting tip frame.
 * - Vector constraints move the subject from where it is: the line starts at the
 *   subject's pose at the first step of the request that uses the Vector (so a
 *   later `to=V.start` goes back there) and keeps that orientation.
 * - `along=P.segmentK` of a PlanarPath is followed at the depth (along the path's
 *   normal, up to 0.1 m) the subject is at when the step starts, e.g. past the
 *   surface where an approach Vector pushed a bit in; `to=` regions of the same
 *   path (`P.vertexK`) move with it.
 * - A GraspCylinder reached at `grasp` is in the hand until a step goes to its
 *   `pregrasp`: its voxels are ignored meanwhile. A request that starts with the
 *   gripper at a GraspCylinder's `grasp` (within 2 mm / 2 mrad: the turn planned
 *   after the grasp was executed) starts with it in the hand.
 * - An Axis that turns a held fixture (a valve, a door about its hinge) turns the
 *   whole disc the fixture sweeps about it: the voxels there are ignored during
 *   the turn and, since the voxel world still has the object where it was before
 *   the turn (a door's leaf where the open fingers now are), in the steps after
 *   it until the gripper is back at that fixture's `pregrasp`.
 * - Live Box fixtures whose parent chain ends at a robot link are collision
 *   checked as part of the robot during Plan(). */
class Planner {
 public:
  /** @throws std::invalid_argument if the tip link is unknown. */
  Planner(const robot::RobotModel& model, PlannerOptions options = {});
  ~Planner();

  /** The voxel world plans are checked against; an empty tree is a world known
   * to be free. Until one is set (or after nullptr) Plan() refuses with kNoWorld:
   * a plan checked against nothing is not a success. */
  void SetWorld(std::shared_ptr<const octomap::OcTree> world);
  bool has_world() const;
  /** The robot's base pose in the world. */
  void SetBase(const core::Pose& base) { base_ = base; }
  /** Restarts the planner's random numbers (IK seeds, sampling) from `seed`. */
  void SetSeed(std::uint32_t seed) {
    options_.seed = seed;
    rng_.seed(seed);
  }
  const PlannerOptions& options() const { return options_; }
  PlannerOptions& mutable_options() { return options_; }
  const robot::RobotModel& model() const { return model_; }
  /** The arm variables that planning moves. */
  const std::vector<int>& arm_variables() const { return arm_; }

  /** Plans `request` against `fixtures` (live fixtures by name) starting from
   * request.start or `current`. Never throws for a planning failure. */
  plan::PlanResult Plan(const plan::PlanRequest& request, const core::FixtureMap& fixtures,
                        const Eigen::VectorXd& current);

  /** A free joint motion from `start` to the configuration `goal` (the arm's
   * joints; the others stay at start's), collision-free against the whole world
   * map at the options' max_sweep: straight if it can be, else OMPL RRTConnect in
   * joint space. How a refused free segment is planned again to the same
   * configuration, e.g. once an obstacle in its way is in the world map. One
   * "joint" segment on success; never throws for a planning failure. */
  plan::PlanResult PlanMotion(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                              double time_budget_s);

  /** True if q is collision-free. */
  bool Valid(const Eigen::VectorXd& q) const;
  /** True if the straight joint motion from a to b is collision-free, checked at
   * the options' max_sweep (a is not checked); `why` (optional) says where and
   * what collides. */
  bool ValidMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                   std::string* why = nullptr) const;

 private:
  struct Search;
  const robot::RobotModel& model_;
  PlannerOptions options_;
  core::Pose base_;
  int tip_ = -1;
  std::vector<int> arm_;
  std::unique_ptr<collision::CollisionChecker> checker_;
  std::vector<collision::OrientedBox> exclusions_;  // what checker_ holds now
  std::mt19937 rng_;
};

}  // namespace jig::planning
