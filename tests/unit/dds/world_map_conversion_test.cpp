#include <gtest/gtest.h>
#include <jig/dds/world_map_conversion.h>

namespace jig::dds {
namespace {

TEST(WorldMapConversionTest, RoundTripIsExact) {
  world::WorldMap a;
  a.scene = "valves";
  a.revision = 7;
  a.resolution = 0.02;
  // Binary bytes, NULs and high bytes included.
  a.octree = std::string("# Octomap OcTree binary file\n\0\x01\xff\x80 data", 38);
  a.stamp_ns = 1234567890123456789;
  const world::WorldMap b = FromMsg(ToMsg(a));
  EXPECT_EQ(b.scene, a.scene);
  EXPECT_EQ(b.revision, a.revision);
  EXPECT_EQ(b.resolution, a.resolution);
  EXPECT_EQ(b.octree, a.octree);
  EXPECT_EQ(b.octree.size(), 38u);
  EXPECT_EQ(b.stamp_ns, a.stamp_ns);
}

TEST(WorldMapConversionTest, MessageCarriesTheBytes) {
  world::WorldMap a;
  a.octree = "abc";
  const idl::WorldMapMsg msg = ToMsg(a);
  ASSERT_EQ(msg.octree().size(), 3u);
  EXPECT_EQ(msg.octree()[0], 'a');
  EXPECT_EQ(msg.octree()[2], 'c');
}

}  // namespace
}  // namespace jig::dds
