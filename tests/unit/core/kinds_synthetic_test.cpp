// Point, Line, Path, Surface, ClosestSurface (Sayers & Paul's synthetic fixtures).

#include <gtest/gtest.h>
#include <jig/core/fixture_kind.h>
#include <support/expect_throw_message.h>
#include <support/kind_test_util.h>

#include <cmath>

namespace jig::core {
namespace {

using namespace test;

const char* const kSynthetic[] = {"Point", "Line", "Path", "Surface", "ClosestSurface"};

TEST(SyntheticFixtureTest, EveryKindHasTheFieldParameters) {
  for (const char* kind : kSynthetic) {
    const Fixture f = MakeFixture(kind, "F1");
    EXPECT_EQ(std::get<std::string>(f.params.at("mode")), "attractive") << kind;
    EXPECT_EQ(std::get<double>(f.params.at("activation_distance")), 0.05);
    EXPECT_EQ(std::get<double>(f.params.at("k1")), 10000);
    EXPECT_EQ(std::get<double>(f.params.at("k2")), 2);
    EXPECT_EQ(std::get<std::string>(f.params.at("action")), "");
    EXPECT_EQ(std::get<std::string>(f.params.at("subject")), "gripper:right");
    EXPECT_EQ(std::get<double>(f.params.at("k")), 200);
    EXPECT_EQ(std::get<double>(f.params.at("snap_distance")), 0.005);
    EXPECT_EQ(std::get<double>(f.params.at("travel")), 0.01);
    EXPECT_EQ(std::get<std::string>(f.params.at("tool")), "");
    EXPECT_EQ(std::get<std::string>(f.params.at("context")), "");
    EXPECT_NO_THROW(
        MakeFixture(kind, "F4", {{"tool", "impact_wrench"}, {"context", "!hole.bolt"}}));
    EXPECT_NO_THROW(MakeFixture(kind, "F2", {{"mode", "repulsive"}}));
    EXPECT_NO_THROW(MakeFixture(kind, "F3", {{"mode", "command"}, {"action", "wrench on"}}));
  }
}

TEST(SyntheticFixtureTest, RefusesBadFieldParameters) {
  for (const std::string kind : kSynthetic) {
    const std::string where = kind + " 'F1': ";
    ExpectRefused(kind, {{"mode", "sticky"}},
                  where + "mode must be one of attractive, repulsive, command (got \"sticky\")");
    ExpectRefused(kind, {{"activation_distance", "0"}},
                  where + "activation_distance must be > 0 (got 0)");
    ExpectRefused(kind, {{"k1", "-1"}}, where + "k1 must be > 0 (got -1)");
    ExpectRefused(kind, {{"k2", "0"}}, where + "k2 must be > 0 (got 0)");
    ExpectRefused(kind, {{"mode", "command"}},
                  where + "action must not be empty when mode is command (got \"\")");
    ExpectRefused(kind, {{"mode", "command"}, {"action", "  "}},
                  where + "action must not be empty when mode is command (got \"  \")");
    ExpectRefused(kind, {{"subject", "gripper:"}},
                  where + "subject must be gripper:<name> or fixture:<name> (got \"gripper:\")");
    ExpectRefused(kind, {{"k1", "1e300"}, {"k2", "300"}, {"activation_distance", "10"}},
                  where +
                      "k1 d^k2 overflows within activation_distance, W(d) = 1/(1 + k1 d^k2) is "
                      "undefined (got k1 1e+300, k2 3e+02)");
    ExpectRefused(kind, {{"k", "0"}}, where + "k must be > 0 (got 0)");
    ExpectRefused(kind, {{"snap_distance", "-0.001"}},
                  where + "snap_distance must be >= 0 (got -0.001)");
    ExpectRefused(kind, {{"snap_distance", "0.05"}},
                  where + "snap_distance must be below activation_distance 0.05 (got 0.05)");
    ExpectRefused(kind, {{"travel", "0"}}, where + "travel must be > 0 (got 0)");
    ExpectRefused(kind, {{"tool", "hammer"}},
                  where +
                      "tool must be one of gripper, impact_wrench, drill, cutter, probe or "
                      "empty for any tool (got \"hammer\")");
    ExpectRefused(kind, {{"context", "has bolt"}},
                  where +
                      "context must be a fact name (letters, digits, _ . -), optionally after ! "
                      "(got \"has bolt\")");
    ExpectRefused(kind, {{"context", "!"}},
                  where +
                      "context must be a fact name (letters, digits, _ . -), optionally after ! "
                      "(got \"!\")");
  }
}

TEST(SyntheticFixtureTest, OnlyClosestSurfaceHasABoxDepth) {
  EXPECT_EQ(std::get<double>(MakeFixture("ClosestSurface", "C1").params.at("size_z")), 0);
  EXPECT_NO_THROW(MakeFixture("ClosestSurface", "C2", {{"size_z", "0.3"}}));
  ExpectRefused("ClosestSurface", {{"size_z", "-1"}},
                "ClosestSurface 'F1': size_z must be >= 0 (got -1)");
  Fixture f = MakeFixture("Surface", "S1");
  EXPECT_EQ(f.params.count("size_z"), 0u);
}

TEST(PointFixtureTest, AtIsThePointInAnyOrientation) {
  const Pose pose = Pose::FromXyzRpy(1, 2, 3, 0.1, 0.2, 0.3);
  const Fixture f = MakeFixture("Point", "P1", {}, pose);
  EXPECT_EQ(Registry().Get("Point").ConstraintNames(f), (std::vector<std::string>{"at"}));
  const Tsr& at = Find(ConstraintsOf(f, pose), "at").tsr;
  EXPECT_TRUE(at.Contains(Pose::FromXyzRpy(1, 2, 3, 2, -1, 3)));
  EXPECT_FALSE(at.Contains(Pose::FromXyzRpy(1, 2, 3.01, 0, 0, 0)));
}

TEST(LineFixtureTest, OnIsTheSegment) {
  const Fixture f = MakeFixture("Line", "L1", {{"direction", "0 1 0"}, {"length", "0.5"}});
  const Constraint on = Find(ConstraintsOf(f), "on");
  EXPECT_TRUE(on.usable_along);
  EXPECT_TRUE(on.tsr.Contains(Pose::FromXyzRpy(0, 0.25, 0, 1, 0.5, -2)));
  EXPECT_TRUE(on.tsr.Contains(Pose::FromXyzRpy(0, 0.5, 0, 0, 0, 0)));
  EXPECT_FALSE(on.tsr.Contains(Pose::FromXyzRpy(0, 0.51, 0, 0, 0, 0)));
  EXPECT_FALSE(on.tsr.Contains(Pose::FromXyzRpy(0.01, 0.2, 0, 0, 0, 0)));
  ExpectRefused("Line", {{"direction", "0 0 0"}},
                "Line 'F1': direction must not be zero (got 0 0 0)");
  ExpectRefused("Line", {{"length", "0"}}, "Line 'F1': length must be > 0 (got 0)");
}

TEST(PathFixtureTest, LinesAndArcs) {
  // A line from (0,0,0) to (1,0,0), then a half circle through (2,1,0) to (1,2,0)?
  // No: an arc from (1,0,0) through (2,1,0) to (1,2,0) is a half circle about (1,1,0).
  const Fixture f =
      MakeFixture("Path", "P1", {{"points", "0 0 0; 1 0 0; 2 1 0; 1 2 0; 0 2 0"}, {"arcs", "2"}});
  EXPECT_EQ(
      Registry().Get("Path").ConstraintNames(f),
      (std::vector<std::string>{"start", "on_segment0", "on_segment1", "on_segment2", "end"}));
  const auto constraints = ConstraintsOf(f);
  const Tsr& line = Find(constraints, "on_segment0").tsr;
  EXPECT_TRUE(line.Contains(Pose::FromXyzRpy(0.5, 0, 0, 1, 1, 1)));
  EXPECT_FALSE(line.Contains(Pose::FromXyzRpy(0.5, 0.1, 0, 0, 0, 0)));
  const Constraint arc = Find(constraints, "on_segment1");
  EXPECT_TRUE(arc.usable_along);
  // On the arc the subject's x points away from the centre (1, 1, 0), z along +z.
  for (double a : {-M_PI / 2, -M_PI / 4, 0.0, M_PI / 3, M_PI / 2}) {
    const Pose on = Pose::FromXyzRpy(1 + std::cos(a), 1 + std::sin(a), 0, 0, 0, a);
    EXPECT_TRUE(arc.tsr.Contains(on)) << a;
  }
  // The other half of the circle is not on the arc.
  EXPECT_FALSE(arc.tsr.Contains(Pose::FromXyzRpy(0, 1, 0, 0, 0, M_PI)));
  EXPECT_FALSE(arc.tsr.Contains(Pose::FromXyzRpy(2.1, 1, 0, 0, 0, 0)));
  EXPECT_TRUE(Find(constraints, "on_segment2").tsr.Contains(Pose::FromXyzRpy(0.5, 2, 0, 0, 0, 0)));
  EXPECT_TRUE(Find(constraints, "start").tsr.Contains(Pose::FromXyzRpy(0, 0, 0, 0, 1, 0)));
  EXPECT_TRUE(Find(constraints, "end").tsr.Contains(Pose::FromXyzRpy(0, 2, 0, 0, 1, 0)));
}

TEST(PathFixtureTest, AnArcLongerThanHalfACircle) {
  // From (1,0) through (0,1) to (0,-1) counterclockwise about +z: 270 degrees.
  const Fixture f = MakeFixture("Path", "P1", {{"points", "1 0 0; 0 1 0; 0 -1 0"}, {"arcs", "1"}});
  const Tsr& arc = Find(ConstraintsOf(f), "on_segment0").tsr;
  EXPECT_TRUE(arc.Contains(Pose::FromXyzRpy(-1, 0, 0, 0, 0, M_PI)));
  EXPECT_TRUE(arc.Contains(Pose::FromXyzRpy(0, -1, 0, 0, 0, -M_PI / 2)));
  EXPECT_FALSE(arc.Contains(Pose::FromXyzRpy(std::sqrt(0.5), -std::sqrt(0.5), 0, 0, 0, -M_PI / 4)));
}

TEST(PathFixtureTest, RefusesBadParameters) {
  ExpectRefused("Path", {{"points", "0 0 0"}},
                "Path 'F1': points must have at least 2 points (got 1)");
  ExpectRefused(
      "Path", {{"arcs", "0"}},
      "Path 'F1': arcs must hold point indices from 1 to 3 - 2, midpoints of arcs (got 0)");
  ExpectRefused("Path", {{"arcs", "1.5"}},
                "Path 'F1': arcs must hold point indices from 1 to 3 - 2, midpoints of arcs (got "
                "1.5)");
  ExpectRefused("Path", {{"arcs", "1 1"}}, "Path 'F1': arcs lists point 1 twice");
  ExpectRefused("Path", {{"points", "0 0 0; 1 0 0; 1 1 0; 2 1 0"}, {"arcs", "1 2"}},
                "Path 'F1': arcs at points 1 and 2 overlap (an arc uses points i-1, i and i+1)");
  ExpectRefused("Path", {{"points", "0 0 0; 1 0 0; 2 0 0"}, {"arcs", "1"}},
                "Path 'F1': arc at point 1 is degenerate (points 0, 1, 2 are collinear)");
  ExpectRefused("Path", {{"points", "0 0 0; 0 0 0; 1 0 0"}}, "Path 'F1': points 0 and 1 coincide");
}

TEST(SurfaceFixtureTest, OnIsFaceContactWithinTheExtent) {
  for (const char* kind : {"Surface", "ClosestSurface"}) {
    const Pose pose = Pose::FromXyzRpy(0, 0, 0.7, 0, 0, 0.5);  // a table top
    const Fixture f = MakeFixture(kind, "S1", {{"size_x", "0.4"}, {"size_y", "0.2"}}, pose);
    EXPECT_EQ(Registry().Get(kind).ConstraintNames(f), (std::vector<std::string>{"on"}));
    const Constraint on = Find(ConstraintsOf(f, pose), "on");
    EXPECT_TRUE(on.usable_along);
    const Pose down = Pose::FromXyzRpy(0, 0, 0, M_PI, 0, 0);  // face z into the table
    EXPECT_TRUE(on.tsr.Contains(pose * Pose::FromXyzRpy(0.19, -0.09, 0, 0, 0, 2) * down)) << kind;
    EXPECT_FALSE(on.tsr.Contains(pose * Pose::FromXyzRpy(0.21, 0, 0, 0, 0, 0) * down));
    EXPECT_FALSE(on.tsr.Contains(pose * Pose::FromXyzRpy(0, 0, 0.01, 0, 0, 0) * down));
    EXPECT_FALSE(on.tsr.Contains(pose * Pose::FromXyzRpy(0, 0, 0, 0, 0, 0)));           // face up
    EXPECT_FALSE(on.tsr.Contains(pose * Pose::FromXyzRpy(0, 0, 0, 0.2, 0, 0) * down));  // tilted
    ExpectRefused(kind, {{"size_x", "0"}}, std::string(kind) + " 'F1': size_x must be > 0 (got 0)");
    ExpectRefused(kind, {{"size_y", "-1"}},
                  std::string(kind) + " 'F1': size_y must be > 0 (got -1)");
  }
}

}  // namespace
}  // namespace jig::core
