#pragma once

#include <jig/core/pose.h>

#include <Eigen/Geometry>
#include <vector>

namespace jig::guidance {

/** The weighting of a clue at distance `d` (m): W(d) = 1/(1 + k1 d^k2).
 * @pre d >= 0, k1 > 0, k2 > 0 (as the fixture kinds validate them). */
double Weight(double d, double k1, double k2);

/** A smooth step from 1 (at and below `inner`) to 0 (at and beyond `outer`), C1
 * continuous: the blend that brings clues in and out without a jump.
 * @pre inner < outer. */
double BlendOut(double x, double inner, double outer);

/** The paper's X-Y pairings: a feature X of the tool onto a feature Y of the world. */
enum class Pairing {
  kPointPoint,             ///< Point fixture
  kPointLine,              ///< Line fixture
  kPointPath,              ///< Path fixture (lines and arcs)
  kPointSurface,           ///< Surface fixture, tool point onto the plane of finite extent
  kSurfaceSurface,         ///< Surface fixture, a face of the tool onto it (orientation too)
  kClosestSurfaceSurface,  ///< ClosestSurface: the tool's closest face onto the nearest face
};

/** "point-point", "point-line", ... */
const char* PairingName(Pairing pairing);

/** One piece of a path in the world: a line from `a` to `b`, or an arc about
 * `center` in the plane of `x`, `y` (units), radius `radius`, from angle 0 to `sweep`. */
struct PathPiece {
  bool arc = false;
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  double radius = 0;
  double sweep = 0;  ///< rad, in (0, 2 pi)
};

/** The geometry of a feature in the world. */
struct Feature {
  enum class Shape { kPoint, kSegment, kPath, kRectangle, kBox };
  Shape shape = Shape::kPoint;
  /** Point: the point; segment: its ends; rectangle and box: the frame's origin
   * (the centre of the rectangle, the centre of the box's top face). */
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< rectangle, box: its frame
  /** Rectangle: half sizes x y (z unused); box: half sizes x y and its depth below the top. */
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  std::vector<PathPiece> pieces;  ///< path
};

/** `feature` moved by `x`: its points and frame expressed where `x` is. */
Feature Transformed(const Feature& feature, const Eigen::Isometry3d& x);

/** The nearest point of a feature to a point. */
struct Closest {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< on the feature (m, world)
  double distance = 0;                              ///< m, >= 0
  /** Unit, from the feature towards the query point; the face normal where the
   * point is on or inside a surface; zero where undefined (the query on a point or line). */
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  /** Rectangle and box: the query's height along the surface normal (m, signed,
   * negative below the surface or inside the box) and whether it is over the surface. */
  double height = 0;
  bool over = false;
  int piece = -1;  ///< path: the index of the nearest piece
};

/** The closest point of `feature` to `p` (world, m). Allocation-free. */
Closest ClosestOn(const Feature& feature, const Eigen::Vector3d& p);

/** The orientation clue of a face pairing: the torque (per unit stiffness, N m per
 * N m/rad) that turns the tool frame `tool` so that its axis nearest to `normal`
 * lines up with it, tau = sum_i (a_i . n)^3 (a_i x n). It is smooth in the tool's
 * orientation: where two faces are equally near the clue fades to zero instead of
 * jumping from one to the other. */
Eigen::Vector3d FaceAlignmentTorque(const Eigen::Matrix3d& tool, const Eigen::Vector3d& normal);

/** The frame the Path kind's arc constraint asks of the tool at point `on` of `arc`:
 * x radially outwards from the centre, z along the arc's normal, y along the arc. */
Eigen::Matrix3d ArcFrame(const PathPiece& arc, const Eigen::Vector3d& on);

/** The orientation clue towards a fully constrained frame: the rotation vector (rad,
 * world) that turns `tool` onto `target`, i.e. the torque per unit rotational stiffness.
 * Continuous wherever the two differ by less than half a turn. */
Eigen::Vector3d OrientationTorque(const Eigen::Matrix3d& tool, const Eigen::Matrix3d& target);

/** The smallest rotation of `tool` that puts its axis nearest to +-`normal` exactly along it. */
Eigen::Matrix3d AlignNearestAxis(const Eigen::Matrix3d& tool, const Eigen::Vector3d& normal);

}  // namespace jig::guidance
