#include <gtest/gtest.h>
#include <jig/core/fixture.h>
#include <jig/core/frame_ref.h>
#include <support/expect_throw_message.h>

namespace jig::core {
namespace {

TEST(FrameRefTest, ParsesTheThreeForms) {
  EXPECT_EQ(FrameRef::Parse("world"), FrameRef::World());
  EXPECT_EQ(FrameRef::Parse("link:right_palm"), FrameRef::Link("right_palm"));
  EXPECT_EQ(FrameRef::Parse("fixture:G1"), FrameRef::OfFixture("G1"));
  for (const FrameRef& f :
       {FrameRef::World(), FrameRef::Link("l-1"), FrameRef::OfFixture("valve_axis")}) {
    EXPECT_EQ(FrameRef::Parse(f.ToString()), f);
  }
  EXPECT_EQ(FrameRef::OfFixture("A").ToString(), "fixture:A");
  EXPECT_NE(FrameRef::Link("A"), FrameRef::OfFixture("A"));
}

TEST(FrameRefTest, RefusesOtherText) {
  EXPECT_THROW_MESSAGE(FrameRef::Parse("World"),
                       "frame \"World\" is not world, link:<name> or fixture:<name>");
  EXPECT_THROW_MESSAGE(FrameRef::Parse("gripper:right"),
                       "frame \"gripper:right\" is not world, link:<name> or fixture:<name>");
  EXPECT_THROW_MESSAGE(FrameRef::Parse(""),
                       "frame \"\" is not world, link:<name> or fixture:<name>");
  EXPECT_THROW_MESSAGE(FrameRef::Parse("fixture:"),
                       "frame \"fixture:\": '' is not a valid name (letters, digits, '_' and '-', "
                       "starting with a letter, at most 64 characters)");
  EXPECT_THROW_MESSAGE(FrameRef::Parse("link:1x"),
                       "frame \"link:1x\": '1x' is not a valid name (letters, digits, '_' and '-', "
                       "starting with a letter, at most 64 characters)");
}

TEST(FrameRefTest, ValidNames) {
  EXPECT_TRUE(IsValidName("GraspCylinder1"));
  EXPECT_TRUE(IsValidName("valve_axis-2"));
  EXPECT_TRUE(IsValidName(std::string(64, 'a')));
  EXPECT_FALSE(IsValidName(std::string(65, 'a')));
  EXPECT_FALSE(IsValidName(""));
  EXPECT_FALSE(IsValidName("1abc"));
  EXPECT_FALSE(IsValidName("_abc"));
  EXPECT_FALSE(IsValidName("a b"));
  EXPECT_FALSE(IsValidName("a.b"));
  EXPECT_FALSE(IsValidName("a:b"));
  EXPECT_FALSE(IsValidName("\xc3\xa9t\xc3\xa9"));
  EXPECT_NO_THROW(CheckName("G1"));
  EXPECT_THROW_MESSAGE(CheckName("a b"),
                       "'a b' is not a valid name (letters, digits, '_' and '-', starting with a "
                       "letter, at most 64 characters)");
}

TEST(FixtureTest, EqualityIsExactOverContentAndStamp) {
  Fixture a;
  a.name = "G1";
  a.kind = "GraspCylinder";
  a.parent = FrameRef::OfFixture("T");
  a.pose = Pose::FromXyzRpy(1, 2, 3, 0, 0, 0.5);
  a.params["radius"] = 0.02;
  a.params["gripper"] = std::string("right");
  a.stamp.revision = 3;
  a.stamp.author = "ann";
  Fixture b = a;
  EXPECT_TRUE(a == b);
  b.stamp.session = 9;
  EXPECT_TRUE(a != b);
  b = a;
  b.params["radius"] = std::nextafter(0.02, 1.0);
  EXPECT_NE(a, b);
  b = a;
  b.params.erase("gripper");
  EXPECT_NE(a, b);
  b = a;
  b.pose.position.x() += 1e-12;
  EXPECT_NE(a, b);
  b = a;
  b.deleted = true;
  EXPECT_NE(a, b);
  b = a;
  b.auto_named = true;
  EXPECT_NE(a, b);
  b = a;
  b.stamp.stamp_ns = 1;
  EXPECT_NE(a, b);
  b = a;
  b.parent = FrameRef::World();
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace jig::core
