#include <gtest/gtest.h>
#include <jig/world/scene.h>
#include <octomap/octomap.h>
#include <support/expect_throw_message.h>

#include <stdexcept>
#include <string>

namespace jig::world {
namespace {

Scene Parse(const std::string& text) { return Scene::FromString(text, "t.scene"); }

TEST(SceneTest, ReadsObjectsPosesAndResolution) {
  const Scene s = Parse(
      "# a table\n"
      "resolution 0.05\n"
      "\n"
      "box table pose=\"1 0 0.4 0 0 0\" size=\"0.8 1.2 0.05\"  # top\n"
      "cylinder post pose=\"1 0 0 0 0 90deg\" radius=0.05 length=1.0\n"
      "sphere ball radius=0.1\n");
  EXPECT_EQ(s.source, "t.scene");
  EXPECT_DOUBLE_EQ(s.resolution, 0.05);
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].type, "box");
  EXPECT_EQ(s.objects[0].name, "table");
  EXPECT_TRUE(s.objects[0].pose.IsApprox(core::Pose::FromXyzRpy(1, 0, 0.4, 0, 0, 0)));
  EXPECT_EQ(s.objects[0].Vector("size"), Eigen::Vector3d(0.8, 1.2, 0.05));
  EXPECT_EQ(s.objects[0].line, 4);
  EXPECT_TRUE(s.objects[1].pose.IsApprox(core::Pose::FromXyzRpy(1, 0, 0, 0, 0, M_PI / 2)));
  EXPECT_TRUE(s.objects[2].pose.IsApprox(core::Pose::Identity()));
  ASSERT_NE(s.Find("post"), nullptr);
  EXPECT_EQ(s.Find("post")->Number("radius"), 0.05);
  EXPECT_EQ(s.Find("nothing"), nullptr);
}

TEST(SceneTest, DefaultResolutionIsTwoCentimetres) {
  EXPECT_DOUBLE_EQ(Parse("box a size=\"1 1 1\"\n").resolution, 0.02);
}

TEST(SceneTest, FillsDefaultsOfTaskObjects) {
  const Scene s = Parse(
      "valve lever kind=lever handle_length=0.25\n"
      "valve wheel kind=wheel radius=0.2 friction_coulomb=3\n"
      "door d size=\"0.04 0.9 2\" hinge=left\n"
      "drill dr size=\"0.2 0.06 0.08\"\n");
  const SceneObject& lever = *s.Find("lever");
  EXPECT_EQ(lever.Numbers("stops"), (std::vector<double>{0, 90 * (M_PI / 180)}));
  EXPECT_EQ(lever.Number("handle_radius"), 0.015);
  EXPECT_EQ(lever.Number("friction_coulomb"), 2);
  EXPECT_EQ(lever.Number("friction_viscous"), 0.5);
  EXPECT_EQ(lever.Vector("body"), Eigen::Vector3d(0.15, 0.15, 0.1));
  const SceneObject& wheel = *s.Find("wheel");
  EXPECT_FALSE(wheel.Has("stops"));  // a wheel turns freely
  EXPECT_EQ(wheel.Number("friction_coulomb"), 3);
  const SceneObject& door = *s.Find("d");
  EXPECT_EQ(door.Number("handle_height"), 0.95);
  EXPECT_EQ(door.Number("latch_turn"), 45 * (M_PI / 180));
  EXPECT_EQ(door.Number("spring"), 0);
  EXPECT_EQ(door.Text("opens"), "pull");
  EXPECT_EQ(s.Find("dr")->Number("handle_length"), 0.12);
}

TEST(SceneTest, HoseWyeAndMarker) {
  const Scene s = Parse(
      "hose h\n"
      "wye w seat_angle=10deg\n"
      "marker m size=\"0.05 2 0.01\"\n");
  const SceneObject& hose = *s.Find("h");
  EXPECT_EQ(hose.Number("coupling_radius"), 0.055);
  EXPECT_EQ(hose.Number("pitch"), 0.0034);
  EXPECT_EQ(hose.Number("thread_length"), 0.02);
  EXPECT_EQ(hose.Number("friction_coulomb"), 1);
  const SceneObject& wye = *s.Find("w");
  EXPECT_EQ(wye.Number("seat_angle"), 10 * (M_PI / 180));
  EXPECT_EQ(wye.Number("seat_tolerance"), 0.01);
  EXPECT_EQ(wye.Vector("body"), Eigen::Vector3d(0.12, 0.2, 0.12));
  // The hose and the wye are obstacles (the wye's body behind its inlet); a marker is not.
  EXPECT_EQ(ObjectPrimitives(hose).size(), 2u);
  const std::vector<Primitive> body = ObjectPrimitives(wye);
  ASSERT_EQ(body.size(), 1u);
  EXPECT_NEAR(body[0].pose.position.z(), 0.08 + 0.06, 1e-12);
  EXPECT_TRUE(ObjectPrimitives(*s.Find("m")).empty());
  EXPECT_THROW_MESSAGE(
      Parse("hose h radius=0.06"),
      "t.scene:1: hose 'h': coupling_radius must be larger than radius (the hose)");
  EXPECT_THROW_MESSAGE(
      Parse("wye w inlet_radius=0.2"),
      "t.scene:1: wye 'w': inlet_radius must be smaller than half the body's width");
  EXPECT_THROW_MESSAGE(Parse("hose h pitch=0"),
                       "t.scene:1: hose 'h': pitch must be a positive number (got \"0\")");
  EXPECT_THROW_MESSAGE(Parse("marker m"), "t.scene:1: marker 'm': missing size");
}

TEST(SceneTest, AnglesAreInRadiansOrDegreesWithTheUnit) {
  const Scene s = Parse(
      "valve a kind=lever handle_length=0.25 stops=\"-10deg 110deg\"\n"
      "valve b kind=wheel radius=0.2 stops=\"0 6.5\"\n"
      "door d size=\"0.04 0.9 2\" hinge=left latch_turn=0.5\n");
  EXPECT_EQ(s.Find("a")->Numbers("stops"),
            (std::vector<double>{-10 * (M_PI / 180), 110 * (M_PI / 180)}));
  EXPECT_EQ(s.Find("b")->Numbers("stops"), (std::vector<double>{0, 6.5}));
  EXPECT_EQ(s.Find("d")->Number("latch_turn"), 0.5);
  // A latch turn in bare degrees (the old format) is out of range.
  EXPECT_THROW_MESSAGE(
      Parse("door d size=\"0.04 0.9 2\" hinge=left latch_turn=45"),
      "t.scene:1: door 'd': latch_turn must be an angle in (0, 90deg] (got \"45\")");
}

TEST(SceneTest, TypedAccessorsNameAMissingParameter) {
  const Scene s = Parse("box table size=\"1 1 1\"\n");
  const SceneObject& table = s.objects[0];
  EXPECT_THROW_MESSAGE(table.Number("radius"), "box 'table': no number parameter 'radius'");
  EXPECT_THROW_MESSAGE(table.Number("size"), "box 'table': no number parameter 'size'");
  EXPECT_THROW_MESSAGE(table.PointList("cut"), "box 'table': no points parameter 'cut'");
}

TEST(SceneTest, RefusesBadParameterValuesWithFileAndLine) {
  EXPECT_THROW_MESSAGE(Parse("\nbox table size=\"1 2\"\n"),
                       "t.scene:2: box 'table': size must have 3 positive numbers (got \"1 2\")");
  EXPECT_THROW_MESSAGE(
      Parse("box table size=\"1 -2 3\""),
      "t.scene:1: box 'table': size must have 3 positive numbers (got \"1 -2 3\")");
  EXPECT_THROW_MESSAGE(Parse("cylinder c radius=0 length=1"),
                       "t.scene:1: cylinder 'c': radius must be a positive number (got \"0\")");
  EXPECT_THROW_MESSAGE(Parse("sphere s radius=abc"),
                       "t.scene:1: sphere 's': radius must be a positive number (got \"abc\")");
  EXPECT_THROW_MESSAGE(Parse("valve v kind=knob radius=0.1"),
                       "t.scene:1: valve 'v': kind must be lever or wheel (got \"knob\")");
  EXPECT_THROW_MESSAGE(Parse("valve v kind=lever handle_length=0.2 stops=\"90deg 0\""),
                       "t.scene:1: valve 'v': stops must be 2 angles, lower < upper, e.g. \"0 "
                       "90deg\" (got \"90deg 0\")");
  EXPECT_THROW_MESSAGE(Parse("valve v kind=lever handle_length=0.2 stops=\"0 x\""),
                       "t.scene:1: valve 'v': stops must be 2 angles, lower < upper, e.g. \"0 "
                       "90deg\" (got \"0 x\")");
  EXPECT_THROW_MESSAGE(Parse("valve v kind=lever handle_length=0.2 friction_viscous=-1"),
                       "t.scene:1: valve 'v': friction_viscous must be a number >= 0 (got \"-1\")");
  EXPECT_THROW_MESSAGE(Parse("door d size=\"0.04 0.9 2\" hinge=up"),
                       "t.scene:1: door 'd': hinge must be left or right (got \"up\")");
  EXPECT_THROW_MESSAGE(
      Parse("wall w size=\"0.1 2 2\" cut=\"0 0 0; 0 1 0\""),
      "t.scene:1: wall 'w': cut must be at least 3 points \"x y z; x y z; ...\" (got \"0 0 0; 0 1 "
      "0\")");
}

TEST(SceneTest, RefusesMissingUnknownAndRepeatedParameters) {
  EXPECT_THROW_MESSAGE(Parse("box table pose=\"0 0 0 0 0 0\""),
                       "t.scene:1: box 'table': missing size");
  EXPECT_THROW_MESSAGE(Parse("box table size=\"1 1 1\" colour=red"),
                       "t.scene:1: box 'table': unknown parameter 'colour' (box takes pose, size)");
  EXPECT_THROW_MESSAGE(Parse("box table size=\"1 1 1\" size=\"1 1 1\""),
                       "t.scene:1: box 'table': size is given twice");
  EXPECT_THROW_MESSAGE(Parse("box table size=\"1 1 1\" heavy"),
                       "t.scene:1: box 'table': expected key=value, got 'heavy'");
  EXPECT_THROW_MESSAGE(Parse("valve v kind=wheel"),
                       "t.scene:1: valve 'v': kind=wheel needs radius");
  EXPECT_THROW_MESSAGE(Parse("valve v kind=lever radius=0.1"),
                       "t.scene:1: valve 'v': kind=lever needs handle_length");
  EXPECT_THROW_MESSAGE(
      Parse("valve v kind=lever handle_length=0.2 radius=0.1"),
      "t.scene:1: valve 'v': radius is for kind=wheel (a lever has handle_length)");
  EXPECT_THROW_MESSAGE(
      Parse("door d size=\"0.04 0.9 2\" hinge=left handle_height=2.5"),
      "t.scene:1: door 'd': handle_height (2.5) must be below the panel height (2)");
}

TEST(SceneTest, RefusesBadLines) {
  EXPECT_THROW_MESSAGE(Parse("# ok\ntabel t size=\"1 1 1\""),
                       "t.scene:2: unknown object type 'tabel' (known: resolution, box, cylinder, "
                       "sphere, wall, valve, door, debris, drill, hose, wye, drop_zone, doorway, "
                       "marker)");
  EXPECT_THROW_MESSAGE(Parse("box size=\"1 1 1\""),
                       "t.scene:1: box needs a name: box NAME key=value ...");
  EXPECT_THROW_MESSAGE(Parse("box"), "t.scene:1: box needs a name: box NAME key=value ...");
  EXPECT_THROW_MESSAGE(Parse("box 1a size=\"1 1 1\""),
                       "t.scene:1: box '1a': not a valid name (letters, digits, '_' and '-', "
                       "starting with a letter, at most 64 characters)");
  EXPECT_THROW_MESSAGE(Parse("box a size=\"1 1 1\"\n\nsphere a radius=1"),
                       "t.scene:3: sphere 'a': duplicate name (first on line 1)");
  EXPECT_THROW_MESSAGE(Parse("box a size=\"1 1 1"), "t.scene:1: unterminated quote");
  EXPECT_THROW_MESSAGE(
      Parse("box a pose=\"1 2 3\" size=\"1 1 1\""), "t.scene:1: box 'a': pose: " + [] {
        try {
          core::Pose::Parse("1 2 3");
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
        return std::string();
      }());
  EXPECT_THROW_MESSAGE(Parse("resolution 0\n"),
                       "t.scene:1: resolution must be a positive number (got \"0\")");
  EXPECT_THROW_MESSAGE(Parse("resolution\n"),
                       "t.scene:1: resolution takes one value, e.g. 'resolution 0.02'");
  EXPECT_THROW_MESSAGE(Parse("resolution 0.02\nresolution 0.05\n"),
                       "t.scene:2: resolution is given twice (first on line 1)");
}

TEST(SceneTest, MissingFileIsNamed) {
  EXPECT_THROW_MESSAGE(Scene::FromFile("/nonexistent/x.scene"),
                       "cannot read scene file '/nonexistent/x.scene'");
}

TEST(SceneTest, EveryConfigSceneLoadsAndVoxelises) {
  const std::string dir = std::string(JIG_SOURCE_DIR) + "/config/scenes/";
  for (const char* name : {"valves", "door", "debris", "wall", "hose"}) {
    SCOPED_TRACE(name);
    const Scene s = Scene::FromFile(dir + name + ".scene");
    EXPECT_FALSE(s.objects.empty());
    const auto tree = BuildOctree(s);
    const std::size_t voxels = CountOccupiedVoxels(*tree);
    const std::string bytes = EncodeOctree(*tree);
    std::cout << name << ".scene: " << s.objects.size() << " objects, " << voxels
              << " occupied voxels at " << tree->getResolution() << " m, " << bytes.size()
              << " bytes encoded" << std::endl;
    EXPECT_GT(voxels, 0u);
  }
}

}  // namespace
}  // namespace jig::world
