#include <jig/pictures/scene.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "support/expect_throw_message.h"
#include "support/png_pixels.h"

namespace jig::pictures {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using Eigen::Vector3d;
using test::PngPixels;
using test::SameColour;

class SceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("jig-scene-test-" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

std::uint32_t Packed(const Rgb& c) { return test::Packed(c.r, c.g, c.b); }

// Whether a pixel within `radius` of (x, y) has `colour` (for shapes whose edges are
// anti-aliased or whose projection rounds by a pixel).
bool ColourNear(const PngPixels& pixels, const Vector2d& at, std::uint32_t colour, int radius = 1) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = static_cast<int>(std::lround(at.x())) + dx;
      const int y = static_cast<int>(std::lround(at.y())) + dy;
      if (x < 0 || y < 0 || x >= pixels.width() || y >= pixels.height()) continue;
      if (SameColour(pixels.At(x, y), colour)) return true;
    }
  }
  return false;
}

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Vector3d(x, y, z);
  return pose;
}

// A floor of voxels, a vertical cylinder, a box, a point, a path, one robot at the start
// and end of a segment, and the gripper path between them.
SceneModel KnownScene() {
  SceneModel m;
  m.title = "known scene";
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j)
      m.voxels.push_back({Vector3d(0.05 + 0.1 * i, -0.45 + 0.1 * j, 0.05), 0.1});
  }
  FixtureGlyph cylinder;
  cylinder.name = "Handle";
  cylinder.shape = GlyphShape::kCylinder;
  cylinder.pose = At(0.8, 0.2, 0.6);
  cylinder.radius = 0.03;
  cylinder.length = 0.2;
  FixtureGlyph box;
  box.name = "Debris";
  box.shape = GlyphShape::kBox;
  box.pose = At(0.3, -0.3, 0.3);
  box.extent = Vector3d(0.2, 0.1, 0.2);
  FixtureGlyph point;
  point.name = "Spot";
  point.pose = At(0.5, 0.3, 0.9);
  FixtureGlyph path;
  path.name = "Cut";
  path.shape = GlyphShape::kPath;
  path.points = {Vector3d(0.2, 0.4, 1.0), Vector3d(0.4, 0.4, 1.0)};
  m.fixtures = {cylinder, box, point, path};
  RobotDrawing start{
      RobotPhase::kSegmentStart,
      {{Vector3d(0, 0, 0.2), Vector3d(0, 0, 0.8)}, {Vector3d(0, 0, 0.8), Vector3d(0.3, 0, 0.8)}}};
  RobotDrawing end{RobotPhase::kSegmentEnd,
                   {{Vector3d(0, 0, 0.2), Vector3d(0, 0, 0.8)},
                    {Vector3d(0, 0, 0.8), Vector3d(0.2, -0.2, 0.5)}}};
  m.robots = {start, end};
  m.gripper_path = {Vector3d(0.3, 0, 0.8), Vector3d(0.25, -0.1, 0.65), Vector3d(0.2, -0.2, 0.5)};
  return m;
}

TEST_F(SceneTest, ProjectionsAreOrthographicWithOneScale) {
  const SceneModel m = KnownScene();
  const SceneLayout l(m);
  const Vector3d a(0.1, 0.2, 0.3), b(0.4, 0.2, 0.3), c(0.1, 0.5, 0.7);
  // One metre along x is `scale` pixels to the right in both views.
  EXPECT_NEAR(l.Project(View::kTop, b).x() - l.Project(View::kTop, a).x(), 0.3 * l.scale(), 1e-9);
  EXPECT_NEAR(l.Project(View::kSide, b).x() - l.Project(View::kSide, a).x(), 0.3 * l.scale(), 1e-9);
  // +y is up the top view and invisible in the side view; +z the reverse.
  EXPECT_NEAR(l.Project(View::kTop, c).y() - l.Project(View::kTop, a).y(), -0.3 * l.scale(), 1e-9);
  EXPECT_NEAR(l.Project(View::kSide, c).y() - l.Project(View::kSide, a).y(), -0.4 * l.scale(),
              1e-9);
  // Everything in the model lies inside both panels.
  for (const View v : {View::kTop, View::kSide}) {
    for (const auto& p : m.gripper_path) {
      const Vector2d q = l.Project(v, p);
      EXPECT_GT(q.x(), l.PanelLeft(v));
      EXPECT_LT(q.x(), l.PanelRight(v));
      EXPECT_GT(q.y(), l.PanelTop());
      EXPECT_LT(q.y(), l.PanelBottom());
    }
  }
}

// Each fixture glyph's colour is where its projected position is, in both views.
TEST_F(SceneTest, FixtureGlyphsAreWhereTheirProjectedPositionsAre) {
  const SceneModel m = KnownScene();
  const std::string png = Path("scene.png");
  const SceneCounts counts = DrawScene(m, png);
  EXPECT_EQ(counts.voxels, 100);
  EXPECT_EQ(counts.fixtures, 4);
  EXPECT_EQ(counts.robots, 2);
  EXPECT_EQ(counts.path_points, 3);
  const SceneLayout l(m);
  const PngPixels pixels(png);
  ASSERT_EQ(pixels.width(), l.width());
  ASSERT_EQ(pixels.height(), l.height());
  for (const View v : {View::kTop, View::kSide}) {
    // The cylinder (index 0) is solid at its centre; the point marker (2) too.
    EXPECT_PRED2(SameColour,
                 pixels.At(std::lround(l.Project(v, m.fixtures[0].pose.translation()).x()),
                           std::lround(l.Project(v, m.fixtures[0].pose.translation()).y())),
                 Packed(FixtureColour(0)));
    const Vector2d spot = l.Project(v, m.fixtures[2].pose.translation());
    EXPECT_PRED2(SameColour, pixels.At(std::lround(spot.x()), std::lround(spot.y())),
                 Packed(FixtureColour(2)));
    // The box's outline passes through its corners; the path through its middle.
    EXPECT_TRUE(ColourNear(pixels, l.Project(v, m.fixtures[1].pose * Vector3d(0.1, 0.05, 0.1)),
                           Packed(FixtureColour(1))));
    EXPECT_TRUE(
        ColourNear(pixels, l.Project(v, Vector3d(0.3, 0.4, 1.0)), Packed(FixtureColour(3))));
  }
  // In the side view the vertical cylinder is a rectangle 2 r wide and `length` tall.
  const Vector2d c = l.Project(View::kSide, m.fixtures[0].pose.translation());
  const double half_w = 0.03 * l.scale(), half_h = 0.1 * l.scale();
  EXPECT_PRED2(SameColour, pixels.At(std::lround(c.x()), std::lround(c.y() - half_h + 2)),
               Packed(FixtureColour(0)));
  EXPECT_FALSE(SameColour(pixels.At(std::lround(c.x() + half_w + 3), std::lround(c.y())),
                          Packed(FixtureColour(0))));
  EXPECT_FALSE(SameColour(pixels.At(std::lround(c.x()), std::lround(c.y() - half_h - 3)),
                          Packed(FixtureColour(0))));
}

// The gripper path ends in a disc of its colour at the last point; the robot at each phase is
// drawn in its colour along its links.
TEST_F(SceneTest, GripperPathEndAndRobotLinksAreDrawnWhereTheyAre) {
  SceneModel m = KnownScene();
  const std::string png = Path("scene.png");
  DrawScene(m, png);
  const SceneLayout l(m);
  const PngPixels pixels(png);
  for (const View v : {View::kTop, View::kSide}) {
    const Vector2d end = l.Project(v, m.gripper_path.back());
    EXPECT_PRED2(SameColour, pixels.At(std::lround(end.x()), std::lround(end.y())),
                 Packed(GripperPathColour()));
    // The start is a ring 5 px about the first point.
    const Vector2d start = l.Project(v, m.gripper_path.front());
    EXPECT_TRUE(ColourNear(pixels, start + Vector2d(0, 5), Packed(GripperPathColour())));
  }
  // The upper arm at the start goes along +x at z 0.8 (seen from the side), at the end it goes
  // down towards (0.2, -0.2, 0.5).
  const Vector2d upper = l.Project(View::kSide, Vector3d(0.15, 0, 0.8));
  EXPECT_TRUE(ColourNear(pixels, upper, Packed(RobotColour(RobotPhase::kSegmentStart))));
  const Vector2d lower = l.Project(View::kSide, Vector3d(0.1, -0.1, 0.65));
  EXPECT_TRUE(ColourNear(pixels, lower, Packed(RobotColour(RobotPhase::kSegmentEnd))));
  // Both share the vertical link; the end is drawn last.
  const Vector2d trunk = l.Project(View::kSide, Vector3d(0, 0, 0.5));
  EXPECT_TRUE(ColourNear(pixels, trunk, Packed(RobotColour(RobotPhase::kSegmentEnd))));
}

// Seen from above the floor's voxels are grey where they are and the panel's background is
// outside them; seen from the side, the floor is a band at its height.
TEST_F(SceneTest, VoxelsAreGreyWhereTheyAre) {
  SceneModel m = KnownScene();
  m.fixtures.clear();
  m.robots.clear();
  m.gripper_path.clear();
  m.voxels.push_back({Vector3d(0.95, 0.45, 0.95), 0.1});  // a high one in a corner
  const std::string png = Path("voxels.png");
  DrawScene(m, png);
  const SceneLayout l(m);
  const PngPixels pixels(png);
  const Vector2d floor = l.Project(View::kTop, Vector3d(0.45, 0.05, 0.05));
  EXPECT_PRED2(SameColour, pixels.At(std::lround(floor.x()), std::lround(floor.y())),
               Packed(l.VoxelColour(View::kTop, Vector3d(0.45, 0.05, 0.05))));
  const Vector2d high = l.Project(View::kTop, Vector3d(0.95, 0.45, 0.95));
  EXPECT_PRED2(SameColour, pixels.At(std::lround(high.x()), std::lround(high.y())),
               Packed(l.VoxelColour(View::kTop, Vector3d(0.95, 0.45, 0.95))));
  // The higher voxel is darker.
  EXPECT_LT(l.VoxelColour(View::kTop, Vector3d(0, 0, 0.95)).r,
            l.VoxelColour(View::kTop, Vector3d(0, 0, 0.05)).r);
  const Vector2d empty = l.Project(View::kTop, Vector3d(-0.2, 0.05, 0.05));
  EXPECT_PRED2(SameColour, pixels.At(std::lround(empty.x()), std::lround(empty.y())),
               test::Packed(0.97, 0.97, 0.97));
  const Vector2d band = l.Project(View::kSide, Vector3d(0.45, 0, 0.05));
  const Vector2d above = l.Project(View::kSide, Vector3d(0.45, 0, 0.5));
  EXPECT_FALSE(SameColour(pixels.At(std::lround(band.x()), std::lround(band.y())),
                          test::Packed(0.97, 0.97, 0.97)));
  EXPECT_PRED2(SameColour, pixels.At(std::lround(above.x()), std::lround(above.y())),
               test::Packed(0.97, 0.97, 0.97));
}

// An Axis is a line along its direction with an arrow turning about it: seen from above, a
// vertical axis is a dot, and its turn arrow's arc passes through the point a quarter turn on.
TEST_F(SceneTest, AxisTurnArrowIsAnArcAboutTheAxis) {
  SceneModel m;
  FixtureGlyph axis;
  axis.name = "Valve";
  axis.shape = GlyphShape::kAxis;
  axis.pose = At(0.5, 0.5, 0.5);
  axis.radius = 0.2;
  axis.length = 0.3;
  axis.turn_rad = M_PI;
  m.fixtures = {axis};
  const std::string png = Path("axis.png");
  DrawScene(m, png);
  const SceneLayout l(m);
  const PngPixels pixels(png);
  const std::uint32_t colour = Packed(FixtureColour(0));
  EXPECT_TRUE(ColourNear(pixels, l.Project(View::kTop, Vector3d(0.5, 0.7, 0.5)), colour));
  EXPECT_TRUE(ColourNear(pixels,
                         l.Project(View::kTop, Vector3d(0.5 + 0.2 * std::cos(M_PI / 4),
                                                        0.5 + 0.2 * std::sin(M_PI / 4), 0.5)),
                         colour));
  // Half a turn: nothing on the -y side.
  EXPECT_FALSE(ColourNear(pixels, l.Project(View::kTop, Vector3d(0.5, 0.3, 0.5)), colour, 2));
  // From the side, the axis is a vertical line through its origin.
  EXPECT_TRUE(ColourNear(pixels, l.Project(View::kSide, Vector3d(0.5, 0.5, 0.6)), colour));
}

// A Path's arc is drawn on its circle, not as the chord between its points.
TEST_F(SceneTest, PathArcsAreDrawnOnTheirCircle) {
  SceneModel m;
  FixtureGlyph path;
  path.name = "Cut";
  path.shape = GlyphShape::kPath;
  // A half circle of radius 0.2 about (0.5, 0.5, 0.5) in the horizontal plane, from its
  // -x end through +y to its +x end, then a straight line on to (0.9, 0.5, 0.5).
  path.points = {Vector3d(0.3, 0.5, 0.5), Vector3d(0.5, 0.7, 0.5), Vector3d(0.7, 0.5, 0.5),
                 Vector3d(0.9, 0.5, 0.5)};
  path.arcs = {1};
  m.fixtures = {path};
  const Vector3d centre(0.5, 0.5, 0.5);
  const std::vector<Vector3d> line = PathLine(path);
  ASSERT_GE(line.size(), 20u);
  EXPECT_EQ(line.front(), path.points[0]);
  EXPECT_TRUE(line.back().isApprox(path.points[3]));
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    EXPECT_NEAR(line[i].z(), 0.5, 1e-12);
    // Every point but the straight part's end lies on the circle, on its +y side.
    EXPECT_NEAR((line[i] - centre).norm(), 0.2, 1e-9) << i;
    EXPECT_GE(line[i].y(), 0.5 - 1e-9) << i;
  }
  const std::string png = Path("arc.png");
  DrawScene(m, png);
  const SceneLayout l(m);
  const PngPixels pixels(png);
  const std::uint32_t colour = Packed(FixtureColour(0));
  for (const double a : {M_PI / 4, M_PI / 2, 3 * M_PI / 4}) {
    const Vector3d on = centre + 0.2 * Vector3d(std::cos(a), std::sin(a), 0);
    EXPECT_TRUE(ColourNear(pixels, l.Project(View::kTop, on), colour)) << a;
  }
  // Not the chords: the middle of the chord from the first point to the midpoint.
  EXPECT_FALSE(ColourNear(pixels, l.Project(View::kTop, Vector3d(0.4, 0.6, 0.5)), colour, 2));
  // The straight part stays straight.
  EXPECT_TRUE(ColourNear(pixels, l.Project(View::kTop, Vector3d(0.8, 0.5, 0.5)), colour));
  // Collinear points cannot make an arc: they are joined straight.
  FixtureGlyph flat = path;
  flat.points = {Vector3d(0, 0, 0), Vector3d(0.1, 0, 0), Vector3d(0.2, 0, 0)};
  EXPECT_EQ(PathLine(flat), flat.points);
}

TEST_F(SceneTest, SvgIsWrittenAndBadPathsAreRefusedWithTheReason) {
  const SceneModel m = KnownScene();
  const std::string svg = Path("scene.svg");
  DrawScene(m, svg);
  std::ifstream in(svg);
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_THROW_MESSAGE(DrawScene(m, Path("scene.jpg")),
                       Path("scene.jpg") + ": the picture must be .png or .svg");
  const std::string nowhere = Path("no/such/dir/scene.png");
  try {
    DrawScene(m, nowhere);
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + nowhere + ": No such file or directory");
  }
  EXPECT_FALSE(fs::exists(Path("scene.jpg")));
}

}  // namespace
}  // namespace jig::pictures
