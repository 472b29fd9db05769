#include <gtest/gtest.h>
#include <jig/world/scene.h>
#include <octomap/octomap.h>

#include <cmath>
#include <sstream>
#include <string>

namespace jig::world {
namespace {

Scene Parse(const std::string& text) { return Scene::FromString(text, "t.scene"); }

bool Occupied(const octomap::OcTree& tree, double x, double y, double z) {
  const octomap::OcTreeNode* n = tree.search(x, y, z);
  return n != nullptr && tree.isNodeOccupied(n);
}

TEST(OctreeTest, GridAlignedBoxHasExactlyItsVoxels) {
  // 0.2 x 0.4 x 0.1 m from (0, 0, 0) at 2 cm: 10 x 20 x 5 voxel centres inside.
  const auto tree = BuildOctree(Parse("box b pose=\"0.1 0.2 0.05 0 0 0\" size=\"0.2 0.4 0.1\""));
  EXPECT_EQ(CountOccupiedVoxels(*tree), 1000u);
  EXPECT_DOUBLE_EQ(tree->getResolution(), 0.02);
  EXPECT_TRUE(Occupied(*tree, 0.01, 0.01, 0.01));
  EXPECT_TRUE(Occupied(*tree, 0.19, 0.39, 0.09));
  EXPECT_FALSE(Occupied(*tree, 0.21, 0.2, 0.05));
  // Free space stays unknown: no node outside the box.
  EXPECT_EQ(tree->search(0.5, 0.5, 0.5), nullptr);
}

TEST(OctreeTest, RotatedBoxIsWithinAVoxelOfItsVolume) {
  // 0.3 x 0.5 x 0.2 m, rotated and off the grid: each extent within one voxel.
  const auto tree = BuildOctree(
      Parse("box b pose=\"0.333 -0.217 0.771 0.3 -0.2 0.7\" size=\"0.3 0.5 0.2\""), 0.02);
  const double n = CountOccupiedVoxels(*tree);
  EXPECT_GT(n, 14 * 24 * 9);
  EXPECT_LT(n, 16 * 26 * 11);
}

TEST(OctreeTest, ResolutionArgumentOverridesTheScene) {
  const Scene s = Parse("resolution 0.02\nbox b pose=\"0.1 0.1 0.1 0 0 0\" size=\"0.2 0.2 0.2\"");
  const auto tree = BuildOctree(s, 0.05);
  EXPECT_DOUBLE_EQ(tree->getResolution(), 0.05);
  EXPECT_EQ(CountOccupiedVoxels(*tree), 64u);
}

TEST(OctreeTest, SphereAndCylinderVolumes) {
  const double res = 0.01;
  const auto sphere = BuildOctree(Parse("sphere s pose=\"0.5 0.5 0.5 0 0 0\" radius=0.1"), res);
  const double sphere_volume = 4.0 / 3.0 * M_PI * std::pow(0.1, 3);
  EXPECT_NEAR(CountOccupiedVoxels(*sphere) * std::pow(res, 3), sphere_volume, 0.05 * sphere_volume);
  const auto cyl =
      BuildOctree(Parse("cylinder c pose=\"0.5 0.5 0.5 1.5708 0 0\" radius=0.05 length=0.4"), res);
  const double cyl_volume = M_PI * 0.05 * 0.05 * 0.4;
  EXPECT_NEAR(CountOccupiedVoxels(*cyl) * std::pow(res, 3), cyl_volume, 0.08 * cyl_volume);
  // Roll 90 deg puts the cylinder's axis along -y.
  EXPECT_TRUE(Occupied(*cyl, 0.5, 0.68, 0.5));
  EXPECT_FALSE(Occupied(*cyl, 0.68, 0.5, 0.5));
}

TEST(OctreeTest, DropZoneIsNotAnObstacle) {
  const auto tree = BuildOctree(Parse("drop_zone z pose=\"1 1 0 0 0 0\" size=\"1 1 0.1\""));
  EXPECT_EQ(CountOccupiedVoxels(*tree), 0u);
}

TEST(OctreeTest, ValveGeometryHasRimHubAndBody) {
  // Wheel axis (z) along world +x: pitch 90 deg.
  const auto tree = BuildOctree(
      Parse("valve w pose=\"1 0 1 0 1.5708 0\" kind=wheel radius=0.2 handle_radius=0.02 "
            "stem_length=0.1 body=\"0.15 0.15 0.1\""),
      0.01);
  EXPECT_TRUE(Occupied(*tree, 1.0, 0.2, 1.0));   // rim
  EXPECT_TRUE(Occupied(*tree, 1.0, -0.2, 1.0));  // rim
  EXPECT_TRUE(Occupied(*tree, 1.0, 0.0, 1.2));   // rim
  // Object x is world -z, so the spoke at 90 deg (object +y) points along world +y.
  EXPECT_TRUE(Occupied(*tree, 1.0, 0.1, 1.0));    // spoke
  EXPECT_FALSE(Occupied(*tree, 1.0, -0.1, 1.0));  // between spokes
  EXPECT_FALSE(Occupied(*tree, 1.0, 0.0, 1.1));   // between spokes
  EXPECT_TRUE(Occupied(*tree, 1.05, 0.0, 1.0));   // stem
  EXPECT_TRUE(Occupied(*tree, 1.15, 0.05, 1.0));  // body
  EXPECT_FALSE(Occupied(*tree, 0.95, 0.0, 1.0));  // in front of the handle
  const auto lever = BuildOctree(
      Parse("valve l pose=\"1 0 1 0 1.5708 0\" kind=lever handle_length=0.25 handle_radius=0.02"),
      0.01);
  // The lever points along the object's x, which pitch 90 deg turns to world -z.
  EXPECT_TRUE(Occupied(*lever, 1.0, 0.0, 0.8));
  EXPECT_FALSE(Occupied(*lever, 1.0, 0.0, 1.2));
}

TEST(OctreeTest, DoorHasPanelAndHandlesOnBothFaces) {
  // Approach side towards the robot (-x world): yaw 180 deg; hinge on the robot's left (+y).
  const auto tree =
      BuildOctree(Parse("door d pose=\"1 0 0 0 0 180deg\" size=\"0.04 0.9 2\" hinge=left "
                        "handle_height=1.0 handle_length=0.12 handle_radius=0.015"),
                  0.01);
  EXPECT_TRUE(Occupied(*tree, 1.0, 0.0, 1.5));  // panel
  // Handle near the latch edge (robot's right, -y), standing off 6 cm from each face.
  EXPECT_TRUE(Occupied(*tree, 1.0 - 0.08, -0.38, 1.0));
  EXPECT_TRUE(Occupied(*tree, 1.0 + 0.08, -0.38, 1.0));
  // The lever points towards the hinge (+y).
  EXPECT_TRUE(Occupied(*tree, 1.0 - 0.08, -0.30, 1.0));
  EXPECT_FALSE(Occupied(*tree, 1.0 - 0.08, -0.44, 1.0));
  EXPECT_FALSE(Occupied(*tree, 1.0 - 0.08, 0.38, 1.0));
}

TEST(OctreeTest, EncodeDecodeRoundTrip) {
  const auto tree =
      BuildOctree(Parse("box b pose=\"0.3 0.1 0.2 0.1 0.2 0.3\" size=\"0.3 0.2 0.1\"\n"
                        "valve w pose=\"1 0 1 0 1.5708 0\" kind=wheel radius=0.2\n"));
  const std::string bytes = EncodeOctree(*tree);
  const auto back = DecodeOctree(bytes);
  EXPECT_DOUBLE_EQ(back->getResolution(), tree->getResolution());
  EXPECT_EQ(CountOccupiedVoxels(*back), CountOccupiedVoxels(*tree));
  EXPECT_EQ(back->size(), tree->size());
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    const octomap::OcTreeNode* n = back->search(it.getKey(), it.getDepth());
    ASSERT_NE(n, nullptr);
    EXPECT_TRUE(back->isNodeOccupied(n));
  }
  EXPECT_EQ(EncodeOctree(*back), bytes);
}

TEST(OctreeTest, EncodingIsOctomapsBinaryFormat) {
  const auto tree = BuildOctree(Parse("sphere s pose=\"0.3 0.1 0.2 0 0 0\" radius=0.1"));
  std::stringstream theirs;
  ASSERT_TRUE(tree->writeBinaryConst(theirs));
  EXPECT_EQ(EncodeOctree(*tree), theirs.str());
  // And OctoMap's reader takes ours.
  std::stringstream ours(EncodeOctree(*tree));
  octomap::OcTree read(0.1);
  ASSERT_TRUE(read.readBinary(ours));
  EXPECT_EQ(CountOccupiedVoxels(read), CountOccupiedVoxels(*tree));
}

TEST(OctreeTest, EmptyTreeRoundTrips) {
  octomap::OcTree empty(0.05);
  const auto back = DecodeOctree(EncodeOctree(empty));
  EXPECT_DOUBLE_EQ(back->getResolution(), 0.05);
  EXPECT_EQ(CountOccupiedVoxels(*back), 0u);
}

TEST(OctreeTest, DecodeRefusesOtherBytes) {
  EXPECT_THROW(DecodeOctree(""), std::invalid_argument);
  EXPECT_THROW(DecodeOctree("hello world"), std::invalid_argument);
  const std::string bytes = EncodeOctree(
      *BuildOctree(Parse("box b pose=\"0.3 0.1 0.2 0.1 0.2 0.3\" size=\"0.3 0.2 0.1\"")));
  EXPECT_THROW(DecodeOctree(bytes.substr(0, bytes.size() - 7)), std::invalid_argument);
  EXPECT_THROW(DecodeOctree(bytes + "xx"), std::invalid_argument);
}

TEST(OctreeTest, RefusesAbsurdVoxelCounts) {
  EXPECT_THROW(BuildOctree(Parse("box b size=\"100 100 10\""), 0.01), std::invalid_argument);
}

TEST(WorldScenesTest, LeaveTheRobotsSpaceFree) {
  // Robot at the origin facing +x: base 0.8 x 0.6 m, torso up to ~1.6 m.
  const std::string dir = std::string(JIG_SOURCE_DIR) + "/config/scenes/";
  for (const char* name : {"valves", "door", "debris", "wall", "hose"}) {
    SCOPED_TRACE(name);
    const auto tree = BuildOctree(Scene::FromFile(dir + name + ".scene"));
    const octomap::point3d lo(-0.45, -0.35, 0.0), hi(0.45, 0.35, 1.8);
    std::size_t inside = 0;
    for (auto it = tree->begin_leafs_bbx(lo, hi), end = tree->end_leafs_bbx(); it != end; ++it) {
      if (tree->isNodeOccupied(*it)) ++inside;
    }
    EXPECT_EQ(inside, 0u);
  }
}

}  // namespace
}  // namespace jig::world
