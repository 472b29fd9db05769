#pragma once

#include <jig/core/fixture.h>
#include <jig/core/param.h>
#include <jig/core/tsr.h>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace jig::core {

/** One parameter of a fixture kind. */
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kNumber;
  std::optional<ParamValue> default_value;  ///< none: the parameter is required
  std::string doc;                          ///< one line, with units
};

/** A named constraint a fixture advertises, as a Task Space Region in the world. */
struct Constraint {
  std::string name;         ///< e.g. "grasp", "initial_to_goal"
  std::string description;  ///< one line for `fixture show`
  Tsr tsr;                  ///< in the world frame
  /** What must satisfy the region: "gripper:<name>" (an end effector), or
   * "fixture:<name>" (a target fixture, e.g. the GraspCylinder an Axis turns). */
  std::string subject;
  bool usable_along = false;  ///< may be used as an `along=` manifold
  bool closes_chain = false;  ///< moving along it closes a kinematic chain (force control)
};

/** What a kind needs from the rest of the world to compute its constraints. */
struct ConstraintContext {
  Pose fixture_in_world;  ///< the fixture's own resolved pose
  /** World pose of another fixture (e.g. an Axis' target).
   * @throws std::invalid_argument when it cannot be resolved. */
  std::function<Pose(const std::string& fixture)> fixture_in_world_of;
  /** Live fixtures by name (for kinds that read another fixture's parameters). */
  const FixtureMap* fixtures = nullptr;
  /** Where the gripper is now, when the caller knows (a planner at the start of
   * a step): a GraspCylinder's `approach` is the radial line at the roll it is at. */
  std::optional<Pose> gripper_in_world;
};

/** A kind of fixture: typed parameters, validation and named constraints. */
class FixtureKind {
 public:
  virtual ~FixtureKind() = default;
  virtual const std::string& name() const = 0;
  /** One line for `help`. */
  virtual const std::string& summary() const = 0;
  virtual const std::vector<ParamSpec>& params() const = 0;
  /** Names of the constraints `fixture` advertises (Axis: initial_to_goal and one per label). */
  virtual std::vector<std::string> ConstraintNames(const Fixture& fixture) const = 0;
  /** Kind-specific checks of a fixture whose params are complete and well typed.
   * @throws std::invalid_argument "<Kind> '<name>': <param> <what> (got <value>)". */
  virtual void Validate(const Fixture& fixture) const = 0;
  /** The constraints, resolved in the world.
   * @throws std::invalid_argument if a referenced fixture cannot be resolved. */
  virtual std::vector<Constraint> Constraints(const Fixture& fixture,
                                              const ConstraintContext& context) const = 0;

  // What planners and wizards ask of a kind instead of checking its name.

  /** The frame that satisfies constraints naming this fixture as their subject
   * (`fixture:<name>`), in the fixture's frame: the fixture frame itself unless the
   * kind works at another point (a RotaryCutTool at its cutting tip). */
  virtual Pose SubjectFrame(const Fixture& fixture) const;
  /** A gripper can hold it: reaching its `grasp` constraint takes it in the hand,
   * reaching its `pregrasp` lets it go. */
  virtual bool graspable() const { return false; }
  /** A solid volume (edge lengths Extent()) that collides: riding on a robot link
   * through its parents, it is part of the robot. */
  virtual bool solid() const { return false; }
  /** Edge lengths of the box centred on the fixture origin that holds the object
   * (m, fixture x y z); zero for kinds without a volume. */
  virtual Eigen::Vector3d Extent(const Fixture& fixture) const;
  /** Its constraints turn their subject fixture about an axis: the disc the subject
   * sweeps is the object being turned. */
  virtual bool turns_subject() const { return false; }
  /** Its constraints start where their subject is when a request first uses them
   * ("from where it is"), keeping the subject's orientation. */
  virtual bool anchored_at_subject() const { return false; }
  /** A path on a surface, followed at the depth the tool is at (past the surface,
   * where an approach pushed it). */
  virtual bool follows_at_tool_depth() const { return false; }
  /** m: how deep a cutting tool cuts past a surface (a path it follows past the
   * surface must be no deeper); nullopt for a fixture that is not a cutting tool. */
  virtual std::optional<double> CutDepth(const Fixture&) const { return std::nullopt; }
};

/** The set of known fixture kinds. */
class KindRegistry {
 public:
  /** Every kind of the two papers: GraspCylinder, Axis, PlanarPath, Vector, Box,
   * RotaryCutTool, Point, Line, Path, Surface, ClosestSurface.
   *
   * Conventions (every parameter is in the fixture's own frame, i.e. its pose):
   * - GraspCylinder: cylinder axis = fixture z, centred on the origin. Gripper
   *   frame: origin at the grasp point, z = approach direction (pointing at the
   *   cylinder axis), y along the cylinder axis (+fixture z), x = y cross z. At
   *   angle 0 the gripper is on the fixture's +x side. `pregrasp`/`grasp` allow
   *   roll_range about the axis and slide_range along it; `approach` is the
   *   straight line from pregrasp to grasp standoff at the angle the gripper is
   *   at (ConstraintContext::gripper_in_world, clamped to roll_range; angle 0
   *   when unknown: a TSR cannot hold a radial line at every angle), free to
   *   slide like the others.
   * - Axis: the axis is the normal of the plane fitted to `points`
   *   (right-handed along their order, see FitPlane) through `center`
   *   projected on that plane; angles are about it, 0 = the target's current
   *   pose. Subject fixture:<target>.
   * - PlanarPath, Surface, ClosestSurface: the subject's z axis points into the
   *   surface (-fixture z), any spin about it. PlanarPath advertises `start`,
   *   `segment0`..`segmentN-1` and `end` (one TSR per segment).
   * - Vector: the subject keeps the fixture's orientation.
   * - Point, Line, Box, Path lines: the subject's origin, any orientation;
   *   Path arcs: the subject turns with the arc (x radial outwards, z along the
   *   arc normal, right-handed along start, midpoint, end).
   * - RotaryCutTool: bit from the origin along `axis`; `tip` is the tip frame
   *   (z along the bit, any spin), subject fixture:<itself>; a path it follows
   *   past a surface is no deeper than its `depth` (CutDepth). */
  static const KindRegistry& Builtin();

  void Add(std::unique_ptr<FixtureKind> kind);

  /** nullptr when unknown. */
  const FixtureKind* Find(const std::string& kind) const;
  /** @throws std::invalid_argument "unknown fixture kind 'X' (known: A, B, ...)". */
  const FixtureKind& Get(const std::string& kind) const;
  std::vector<std::string> Names() const;

  /** Parses `text_params` (name -> text) into `fixture.params`, filling defaults
   * for parameters not yet present, then validates the whole fixture.
   * @throws std::invalid_argument for an unknown kind or parameter, a value that
   *         does not parse, or a failed validation; `fixture` is unchanged then. */
  void ApplyParams(Fixture& fixture, const std::map<std::string, std::string>& text_params) const;

  /** Full validation of a fixture as received: known kind, valid name and
   * parent, finite pose, every parameter present with its type and no unknown
   * one, then the kind's own checks. Tombstones only need a valid name.
   * @throws std::invalid_argument with the reason. */
  void Validate(const Fixture& fixture) const;

 private:
  std::map<std::string, std::unique_ptr<FixtureKind>> kinds_;
};

/** Result of a least-squares plane fit. */
struct PlaneFit {
  Eigen::Vector3d centroid;
  Eigen::Vector3d normal;  ///< unit
  double rms = 0;          ///< RMS distance of the points from the plane (m)
};

/** Fits a plane to at least three points (SVD of the centred points).
 *
 * The normal's sign follows the right-hand rule along the order of the points
 * (Newell's polygon normal): points listed counterclockwise seen from above
 * give an upward normal. When the order winds both ways equally, the normal's
 * largest component is made positive. Points are collinear or coincident when
 * their RMS distance from the best line (or point) is below 1e-6 m.
 * @throws std::invalid_argument if fewer than three points are given or they are
 *         (nearly) collinear or coincident, with the numbers in the message. */
PlaneFit FitPlane(const Points& points);

}  // namespace jig::core
