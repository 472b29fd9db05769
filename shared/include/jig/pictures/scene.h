#pragma once

#include <jig/pictures/timeline.h>

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace jig::pictures {

/** One occupied voxel of the world: its centre (m, world) and edge (m). */
struct Voxel {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double size = 0;
};

/** How a fixture is drawn. */
enum class GlyphShape {
  kCylinder,  ///< a cylinder of `radius` and `length` along the pose's z, centred on its origin
  kBox,       ///< a box of edges `extent` (pose x y z), centred on its origin
  kAxis,      ///< a rotation axis along the pose's z through its origin, `length` long, with an
              ///< arrow turning `turn_rad` about it at `radius`, from the pose's x
  kPath,      ///< the line through `points` (world), closed when `closed`; arcs through the
              ///< points listed in `arcs`, straight lines elsewhere
  kPoint,     ///< a marker at the pose's origin
};

/** A fixture as a scene picture draws it, resolved in the world. */
struct FixtureGlyph {
  std::string name;
  GlyphShape shape = GlyphShape::kPoint;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< world
  double radius = 0;                                       ///< m
  double length = 0;                                       ///< m
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();        ///< m
  double turn_rad = 0;                                     ///< rad, right-handed about z
  std::vector<Eigen::Vector3d> points;                     ///< m, world
  /** kPath: indices of points that are arc midpoints, as the Path kind has them: point i makes
   * an arc from point i-1 through i to i+1. */
  std::vector<std::size_t> arcs;
  bool closed = false;
};

/** The polyline a path glyph is drawn as (m, world): `points` joined by straight lines, and
 * each arc (a midpoint in `arcs` with a point on either side) as the circle through its three
 * points, sampled at least every 5 degrees. Collinear arc points are joined straight. */
std::vector<Eigen::Vector3d> PathLine(const FixtureGlyph& glyph);

/** Where in a plan a drawn robot configuration is. */
enum class RobotPhase { kSegmentStart, kSegmentEnd };

/** The robot in one configuration: a line per link, from its parent link's origin to its own
 * (m, world). */
struct RobotDrawing {
  RobotPhase phase = RobotPhase::kSegmentStart;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> bones;
};

/** Everything a scene picture shows, in the world frame (m). */
struct SceneModel {
  std::string title;
  std::vector<Voxel> voxels;
  std::vector<FixtureGlyph> fixtures;
  std::vector<RobotDrawing> robots;
  std::vector<Eigen::Vector3d> gripper_path;
  /** The region drawn (each side at least 0.2 m); default: one that holds everything in the
   * model with a margin. Voxels outside it are left out. */
  std::optional<Eigen::AlignedBox3d> region;
};

/** The two orthographic views of a scene picture. */
enum class View {
  kTop,   ///< from above: world x to the right, y up the picture
  kSide,  ///< from -y: world x to the right, z up the picture
};

/** What a scene picture drew. */
struct SceneCounts {
  int voxels = 0;  ///< inside the region
  int fixtures = 0;
  int robots = 0;
  int path_points = 0;
};

/** Where things are in a scene picture, in pixels (PNG) or points (SVG): the top view on the
 * left, the side view on the right, one scale (pixels per metre) for both. */
class SceneLayout {
 public:
  explicit SceneLayout(const SceneModel& model);

  int width() const { return width_; }
  int height() const { return height_; }
  /** Pixels per metre. */
  double scale() const { return scale_; }
  /** The region drawn (m, world): a SceneModel with this region has this layout. */
  const Eigen::AlignedBox3d& region() const { return region_; }
  /** Where world point `p` is in view `view`. */
  Eigen::Vector2d Project(View view, const Eigen::Vector3d& p) const;
  /** The left, top, right and bottom edges of a view's panel. */
  double PanelLeft(View view) const;
  double PanelTop() const { return kTitleHeight; }
  double PanelRight(View view) const { return PanelLeft(view) + kPanel; }
  double PanelBottom() const { return kTitleHeight + kPanel; }
  /** The grey of a voxel in a view: darker the higher (top) or the nearer (side) it is. */
  Rgb VoxelColour(View view, const Eigen::Vector3d& centre) const;

  static constexpr double kPanel = 520;
  static constexpr double kMargin = 30;
  static constexpr double kTitleHeight = 44;
  static constexpr double kLegendHeight = 46;

 private:
  Eigen::AlignedBox3d region_;
  double scale_ = 1;
  int width_ = 0, height_ = 0;
};

/** The colour of the robot at the start and at the end of a segment. */
Rgb RobotColour(RobotPhase phase);
/** The colour of the gripper path. */
Rgb GripperPathColour();

/** Draws the scene: both views with the voxels, the fixture glyphs (each in FixtureColour of its
 * index, with its name in the top view), the robot configurations and the gripper path (a ring
 * at its start, a disc at its end), and a legend. PNG for ".png", SVG for ".svg".
 * @throws std::invalid_argument "PATH: the picture must be .png or .svg" for another name;
 *         std::runtime_error "cannot write PATH: REASON" when the file cannot be written. */
SceneCounts DrawScene(const SceneModel& model, const std::string& path);

}  // namespace jig::pictures
