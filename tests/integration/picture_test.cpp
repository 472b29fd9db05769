// Scene pictures over real processes: jig-world, jig-planner, jig-executor and a client that
// plans the lever valve's pregrasp and draws it with `plan render` and `fixture render`.
#include <gtest/gtest.h>
#include <jig/pictures/scene.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "../unit/support/png_pixels.h"
#include "harness.h"
#include "readiness.h"
#include "valve_services.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;
using Eigen::Vector2d;
using Eigen::Vector3d;
using test::PngPixels;
using test::SameColour;

Vector3d Xyz(const Json& a) {
  return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()};
}

// The layout a result's picture was drawn with.
pictures::SceneLayout LayoutOf(const Json& result) {
  pictures::SceneModel model;
  model.region =
      Eigen::AlignedBox3d(Xyz(result["layout"]["region_min"]), Xyz(result["layout"]["region_max"]));
  return pictures::SceneLayout(model);
}

std::uint32_t Packed(const pictures::Rgb& c) { return test::Packed(c.r, c.g, c.b); }

bool ColourNear(const PngPixels& pixels, const Vector2d& at, std::uint32_t colour) {
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = static_cast<int>(std::lround(at.x())) + dx;
      const int y = static_cast<int>(std::lround(at.y())) + dy;
      if (SameColour(pixels.At(x, y), colour)) return true;
    }
  }
  return false;
}

// Pixels of a panel in the voxels' greys (R = G = B within the voxel shades).
int VoxelPixels(const PngPixels& pixels, const pictures::SceneLayout& l, pictures::View view) {
  int count = 0;
  for (int y = static_cast<int>(l.PanelTop()) + 1; y < static_cast<int>(l.PanelBottom()); ++y) {
    for (int x = static_cast<int>(l.PanelLeft(view)) + 1; x < static_cast<int>(l.PanelRight(view));
         ++x) {
      const std::uint32_t c = pixels.At(x, y);
      const int r = c >> 16 & 0xFF, g = c >> 8 & 0xFF, b = c & 0xFF;
      if (r == g && g == b && r >= 106 && r <= 210) ++count;
    }
  }
  return count;
}

TEST(IntegrationTest, PlanRenderDrawsTheWorldFixturesRobotAndGripperPath) {
  Services services("pictures");
  const std::string& dir = services.dir;
  Process ana = StartClient(
      dir, "ana",
      std::string(kLeverFixtures) +
          "sleep 1\nplan Plan(to=LeverHandle.pregrasp) budget=10\nwait plan timeout=60\n"
          "plan render ana-1 " +
          dir +
          "/plan.png\n"
          "plan render ana-1 " +
          dir +
          "/plan.svg\n"
          "fixture render LeverHandle " +
          dir +
          "/handle.png\n"
          "plan render nope " +
          dir +
          "/x.png\n"
          "plan render ana-1 " +
          dir +
          "/plan.jpg\n"
          "plan render ana-1 " +
          dir +
          "/no/such/dir/plan.png\n"
          "fixture render Nope " +
          dir +
          "/x.png\n"
          "plan render ana-1\n");
  ASSERT_TRUE(ana.Wait(120s).has_value());
  const std::string log = dir + "/ana.log";
  const auto renders = Results(log, "plan render");
  ASSERT_EQ(renders.size(), 2u) << ReadFile(log);
  const Json& png = renders[0];
  ASSERT_EQ(Field(png, "ok"), "true") << png;
  EXPECT_EQ(Field(png, "path"), dir + "/plan.png");
  EXPECT_EQ(Field(png, "world"), "valves");
  EXPECT_EQ(Field(png, "robot_state"), "true");
  EXPECT_EQ(Field(png, "fixtures"), "2");
  EXPECT_GT(png["voxels"].get<int>(), 100) << png;
  EXPECT_GE(png["robots"].get<int>(), 2) << png;
  EXPECT_GE(png["gripper_points"].get<int>(), 2) << png;
  EXPECT_EQ(Field(renders[1], "ok"), "true") << renders[1];
  EXPECT_NE(ReadFile(dir + "/plan.svg").find("<svg"), std::string::npos);

  // The gripper path ends at the handle's pregrasp, 12 cm from its axis, in the world (the
  // robot's base included), and its end disc is there in both views.
  const Vector3d end = Xyz(png["gripper_end"]);
  const Vector3d handle(1.10, -0.67, 1.00);
  Vector3d off_axis = end - handle;
  off_axis.y() = 0;  // the handle lies along world y
  EXPECT_NEAR(off_axis.norm(), 0.12, 0.02) << end.transpose();
  const pictures::SceneLayout l = LayoutOf(png);
  const PngPixels pixels(dir + "/plan.png");
  ASSERT_EQ(pixels.width(), l.width());
  ASSERT_EQ(pixels.height(), l.height());
  const std::uint32_t path = Packed(pictures::GripperPathColour());
  for (const auto view : {pictures::View::kTop, pictures::View::kSide}) {
    EXPECT_TRUE(ColourNear(pixels, l.Project(view, end), path)) << end.transpose();
  }
  // The handle (the first fixture by name) is drawn along world y where it is; the valve's
  // axis (the second) along world x through its centre, seen from the side.
  EXPECT_TRUE(ColourNear(pixels, l.Project(pictures::View::kTop, Vector3d(1.10, -0.74, 1.00)),
                         Packed(pictures::FixtureColour(0))));
  EXPECT_TRUE(ColourNear(pixels, l.Project(pictures::View::kSide, Vector3d(1.16, -0.55, 1.00)),
                         Packed(pictures::FixtureColour(1))));
  // The world's voxels fill part of both views.
  EXPECT_GT(VoxelPixels(pixels, l, pictures::View::kTop), 500);
  EXPECT_GT(VoxelPixels(pixels, l, pictures::View::kSide), 500);

  // One fixture in its surroundings: only it, at the centre of both views.
  const auto fixture = Results(log, "fixture render");  // the refusal below is the second
  ASSERT_EQ(fixture.size(), 2u) << ReadFile(log);
  ASSERT_EQ(Field(fixture[0], "ok"), "true") << fixture[0];
  EXPECT_EQ(Field(fixture[0], "fixtures"), "1");
  EXPECT_EQ(Field(fixture[0], "kind"), "GraspCylinder");
  const pictures::SceneLayout fl = LayoutOf(fixture[0]);
  EXPECT_TRUE(fl.region().contains(handle));
  const PngPixels handle_pixels(dir + "/handle.png");
  for (const auto view : {pictures::View::kTop, pictures::View::kSide}) {
    EXPECT_TRUE(
        ColourNear(handle_pixels, fl.Project(view, handle), Packed(pictures::FixtureColour(0))));
  }

  // The refusals, each with its reason (the failures are reported under the verb).
  std::vector<std::string> errors;
  for (const auto& r : JsonLines(log)) {
    if (Field(r, "type") == "result" && Field(r, "ok") == "false")
      errors.push_back(Field(r, "error"));
  }
  ASSERT_EQ(errors.size(), 5u) << ReadFile(log);
  EXPECT_EQ(errors[0], "no plan named 'nope' (see `plans`)");
  EXPECT_EQ(errors[1], dir + "/plan.jpg: the picture must be .png or .svg");
  EXPECT_EQ(errors[2], "cannot write " + dir + "/no/such/dir/plan.png: No such file or directory");
  EXPECT_EQ(errors[3], "no fixture named 'Nope'");
  EXPECT_EQ(errors[4], "usage: plan render ID PATH.png|svg");

  services.executor.Signal(SIGTERM);
  services.planner.Signal(SIGTERM);
  services.world.Signal(SIGTERM);
  EXPECT_EQ(services.executor.Wait(10s), 0);
  EXPECT_EQ(services.planner.Wait(10s), 0);
  EXPECT_EQ(services.world.Wait(10s), 0);
}

}  // namespace
}  // namespace jig::testing
