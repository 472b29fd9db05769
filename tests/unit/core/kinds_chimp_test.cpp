// GraspCylinder, Axis, PlanarPath, Vector, Box, RotaryCutTool.

#include <gtest/gtest.h>
#include <jig/core/fixture_kind.h>
#include <jig/core/frames.h>
#include <support/expect_throw_message.h>
#include <support/kind_test_util.h>

#include <cmath>
#include <random>

namespace jig::core {
namespace {

using namespace test;

// ---------------------------------------------------------------------------
// GraspCylinder

// The gripper frame at angle theta about the cylinder axis, height h along it,
// standoff d from it (fixture frame): z at the axis, y along it.
Pose Gripper(double theta, double h, double d) {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(std::sin(theta), -std::cos(theta), 0);
  r.col(1) = Eigen::Vector3d::UnitZ();
  r.col(2) = Eigen::Vector3d(-std::cos(theta), -std::sin(theta), 0);
  Pose p;
  p.position = Eigen::Vector3d(d * std::cos(theta), d * std::sin(theta), h);
  p.orientation = Eigen::Quaterniond(r);
  return p;
}

TEST(GraspCylinderTest, FillsDefaults) {
  const Fixture f = MakeFixture("GraspCylinder", "G1");
  EXPECT_EQ(std::get<std::string>(f.params.at("gripper")), "right");
  EXPECT_EQ(std::get<double>(f.params.at("radius")), 0.02);
  EXPECT_EQ(std::get<double>(f.params.at("length")), 0.2);
  EXPECT_EQ(std::get<double>(f.params.at("grasp_offset")), 0);
  EXPECT_EQ(std::get<double>(f.params.at("pregrasp_offset")), 0.15);
  EXPECT_EQ(std::get<double>(f.params.at("roll_range")), 0);
  EXPECT_EQ(std::get<double>(f.params.at("slide_range")), 0);
  EXPECT_EQ(Registry().Get("GraspCylinder").ConstraintNames(f),
            (std::vector<std::string>{"pregrasp", "approach", "grasp"}));
}

TEST(GraspCylinderTest, RefusesBadParameters) {
  const std::string k = "GraspCylinder";
  ExpectRefused(k, {}, {{"radius", "-0.1"}}, "GraspCylinder 'F1': radius must be > 0 (got -0.1)");
  ExpectRefused(k, {}, {{"length", "0"}}, "GraspCylinder 'F1': length must be > 0 (got 0)");
  ExpectRefused(k, {}, {{"grasp_offset", "-0.01"}},
                "GraspCylinder 'F1': grasp_offset must be >= 0 (got -0.01)");
  ExpectRefused(k, {}, {{"grasp_offset", "0.1"}, {"pregrasp_offset", "0.05"}},
                "GraspCylinder 'F1': pregrasp_offset must be > grasp_offset (0.1) (got 0.05)");
  ExpectRefused(k, {}, {{"pregrasp_offset", "0.01"}},
                "GraspCylinder 'F1': pregrasp_offset must be > radius (0.02) (got 0.01)");
  ExpectRefused(k, {}, {{"roll_range", "7"}},
                "GraspCylinder 'F1': roll_range must be in [0, 2pi] (got 7)");
  ExpectRefused(k, {}, {{"roll_range", "-1deg"}},
                "GraspCylinder 'F1': roll_range must be in [0, 2pi] (got -0.017453292519943295)");
  ExpectRefused(k, {}, {{"slide_range", "1.5"}},
                "GraspCylinder 'F1': slide_range must be in [0, 1] (got 1.5)");
  ExpectRefused(k, {}, {{"gripper", ""}},
                "GraspCylinder 'F1': gripper must be a valid name (got \"\")");
  ExpectRefused(k, {}, {{"gripper", "left hand"}},
                "GraspCylinder 'F1': gripper must be a valid name (got \"left hand\")");
  // A full turn written in degrees is accepted.
  EXPECT_NO_THROW(MakeFixture(k, "G", {{"roll_range", "360deg"}}));
}

class GraspCylinderConstraintsTest : public ::testing::Test {
 protected:
  const Pose pose_ = Pose::FromXyzRpy(1, -0.5, 0.8, 0.4, -0.3, 2.0);
  const Fixture f_ = MakeFixture("GraspCylinder", "G1",
                                 {{"gripper", "left"},
                                  {"radius", "0.02"},
                                  {"length", "0.2"},
                                  {"grasp_offset", "0.03"},
                                  {"pregrasp_offset", "0.15"},
                                  {"roll_range", "360deg"},
                                  {"slide_range", "0.8"}},
                                 pose_);
  const std::vector<Constraint> constraints_ = ConstraintsOf(f_, ContextAt(pose_));
  bool In(const std::string& constraint, const Pose& gripper_in_fixture) const {
    return Find(constraints_, constraint).tsr.Contains(pose_ * gripper_in_fixture);
  }
};

TEST_F(GraspCylinderConstraintsTest, Flags) {
  for (const Constraint& c : constraints_) EXPECT_EQ(c.subject, "gripper:left");
  EXPECT_FALSE(Find(constraints_, "pregrasp").usable_along);
  EXPECT_TRUE(Find(constraints_, "approach").usable_along);
  EXPECT_FALSE(Find(constraints_, "grasp").usable_along);
  for (const Constraint& c : constraints_) EXPECT_FALSE(c.closes_chain);
}

TEST_F(GraspCylinderConstraintsTest, GraspHoldsTheGripperAtTheStandoffPointingAtTheAxis) {
  EXPECT_TRUE(In("grasp", Gripper(0, 0, 0.03)));
  EXPECT_TRUE(In("grasp", Gripper(2.5, 0.07, 0.03)));    // turned about the axis, slid along it
  EXPECT_TRUE(In("grasp", Gripper(-3.0, -0.08, 0.03)));  // at the slide limit (0.8 * 0.1)
  EXPECT_FALSE(In("grasp", Gripper(0, 0, 0.05)));        // wrong standoff
  EXPECT_FALSE(In("grasp", Gripper(1, 0.09, 0.03)));     // beyond the slide range
  EXPECT_FALSE(In("grasp", Gripper(1, 0.2, 0.03)));      // beyond the length
  EXPECT_FALSE(In("grasp", Gripper(1, 0, 0.03) * Pose::FromXyzRpy(0, 0, 0, 0.1, 0, 0)));
  EXPECT_FALSE(In("grasp", Gripper(1, 0, 0.03) * Pose::FromXyzRpy(0, 0, 0, 0, 0, M_PI)));
  // The gripper pointing away from the axis.
  EXPECT_FALSE(In("grasp", Gripper(1, 0, 0.03) * Pose::FromXyzRpy(0, 0, 0, 0, M_PI, 0)));
  // In the fixture frame, not the world's.
  EXPECT_FALSE(Find(constraints_, "grasp").tsr.Contains(Gripper(0, 0, 0.03)));
}

TEST_F(GraspCylinderConstraintsTest, PregraspIsTheSameRingFurtherOut) {
  EXPECT_TRUE(In("pregrasp", Gripper(0, 0, 0.15)));
  EXPECT_TRUE(In("pregrasp", Gripper(-1.2, 0.05, 0.15)));
  EXPECT_FALSE(In("pregrasp", Gripper(0, 0, 0.03)));
}

TEST_F(GraspCylinderConstraintsTest, ApproachIsTheLineFromPregraspToGrasp) {
  for (double d : {0.03, 0.07, 0.15}) EXPECT_TRUE(In("approach", Gripper(0, 0, d))) << d;
  EXPECT_TRUE(In("approach", Gripper(0, 0.05, 0.1)));
  EXPECT_FALSE(In("approach", Gripper(0, 0, 0.16)));
  EXPECT_FALSE(In("approach", Gripper(0, 0, 0.02)));
  EXPECT_FALSE(In("approach", Gripper(0.3, 0, 0.1)));
  // Its ends are the nominal pregrasp and grasp.
  const Tsr& approach = Find(constraints_, "approach").tsr;
  EXPECT_TRUE(
      approach.PoseAt(Eigen::Matrix<double, 6, 1>::Zero()).IsApprox(pose_ * Gripper(0, 0, 0.03)));
  Eigen::Matrix<double, 6, 1> far = Eigen::Matrix<double, 6, 1>::Zero();
  far[0] = 1;
  EXPECT_TRUE(approach.PoseAt(far).IsApprox(pose_ * Gripper(0, 0, 0.15)));
}

TEST(GraspCylinderTest, RollRangeLimitsTheTurnAboutTheAxis) {
  const Fixture f = MakeFixture("GraspCylinder", "G1", {{"roll_range", "1"}});
  const auto constraints = ConstraintsOf(f, ContextAt(Pose::Identity()));
  const Tsr& grasp = Find(constraints, "grasp").tsr;
  EXPECT_TRUE(grasp.Contains(Gripper(0.45, 0, 0)));
  EXPECT_TRUE(grasp.Contains(Gripper(-0.45, 0, 0)));
  EXPECT_FALSE(grasp.Contains(Gripper(0.6, 0, 0)));
  // slide_range 0: only mid-length.
  EXPECT_FALSE(grasp.Contains(Gripper(0, 0.01, 0)));
}

TEST(GraspCylinderTest, ApproachIsTheRadialLineAtTheGrippersRoll) {
  // roll_range 1 rad: the pregrasp ring from -0.5 to 0.5 rad about the axis.
  const Fixture f =
      MakeFixture("GraspCylinder", "G1",
                  {{"roll_range", "1"}, {"grasp_offset", "0.03"}, {"pregrasp_offset", "0.15"}});
  const Pose fixture = Pose::FromXyzRpy(1, 2, 0.5, 0.3, 0, 0);
  auto approach = [&](std::optional<Pose> gripper) {
    ConstraintContext context = ContextAt(fixture);
    context.gripper_in_world = gripper;
    return Find(ConstraintsOf(f, context), "approach").tsr;
  };
  // The gripper at the pregrasp ring at 0.4 rad: the approach is the line at 0.4 rad.
  const Tsr at = approach(fixture * Gripper(0.4, 0, 0.15));
  for (double d : {0.03, 0.09, 0.15}) EXPECT_TRUE(at.Contains(fixture * Gripper(0.4, 0, d))) << d;
  EXPECT_FALSE(at.Contains(fixture * Gripper(0, 0, 0.09)));
  // Beyond the roll range: clamped to its end (0.5 rad).
  const Tsr clamped = approach(fixture * Gripper(1.2, 0, 0.15));
  EXPECT_TRUE(clamped.Contains(fixture * Gripper(0.5, 0, 0.09)));
  EXPECT_FALSE(clamped.Contains(fixture * Gripper(1.2, 0, 0.09)));
  // Without a gripper pose, and for a cylinder without roll range: angle 0.
  EXPECT_TRUE(approach(std::nullopt).Contains(fixture * Gripper(0, 0, 0.09)));
  ConstraintContext context = ContextAt(fixture);
  context.gripper_in_world = fixture * Gripper(0.4, 0, 0.15);
  const Tsr nominal =
      Find(ConstraintsOf(MakeFixture("GraspCylinder", "G2",
                                     {{"grasp_offset", "0.03"}, {"pregrasp_offset", "0.15"}}),
                         context),
           "approach")
          .tsr;
  EXPECT_TRUE(nominal.Contains(fixture * Gripper(0, 0, 0.09)));
  EXPECT_FALSE(nominal.Contains(fixture * Gripper(0.4, 0, 0.09)));
}

// ---------------------------------------------------------------------------
// Axis

TEST(AxisTest, FillsDefaultsAndNamesOneConstraintPerLabel) {
  const Fixture f = MakeFixture("Axis", "A1", {{"target", "G1"}});
  EXPECT_EQ(std::get<Eigen::Vector3d>(f.params.at("center")), Eigen::Vector3d::Zero());
  EXPECT_EQ(std::get<Points>(f.params.at("points")).size(), 3u);
  EXPECT_EQ(FormatParam(f.params.at("labels")),
            "goal:1.5707963267948966 max:1.5707963267948966 min:0");
  EXPECT_EQ(Registry().Get("Axis").ConstraintNames(f),
            (std::vector<std::string>{"initial_to_goal", "goal", "max", "min"}));
  const Fixture g =
      MakeFixture("Axis", "A2", {{"target", "G1"}, {"labels", "goal:-270deg open:-10deg"}});
  EXPECT_EQ(Registry().Get("Axis").ConstraintNames(g),
            (std::vector<std::string>{"initial_to_goal", "goal", "open"}));
}

TEST(AxisTest, RefusesBadParameters) {
  const std::map<std::string, std::string> base{{"target", "G1"}};
  ExpectRefused("Axis", base, {{"points", "0 0 0; 1 0 0; 2 0 0"}},
                "Axis 'F1': points do not define a plane (3 points, collinear within 1e-06 m)");
  ExpectRefused("Axis", base, {{"points", "0 0 0; 1 0 0"}},
                "Axis 'F1': points do not define a plane (2 points, need at least 3)");
  ExpectRefused("Axis", base, {{"points", "1 1 1; 1 1 1; 1 1 1"}},
                "Axis 'F1': points do not define a plane (3 points, coincident within 1e-06 m)");
  ExpectRefused("Axis", base, {{"labels", "min:0 max:1"}},
                "Axis 'F1': labels must contain goal (got \"max:1 min:0\")");
  ExpectRefused("Axis", base, {{"labels", "goal:7"}},
                "Axis 'F1': label goal must be within [-2pi, 2pi] (got 7)");
  ExpectRefused("Axis", base, {{"labels", "goal:1 min:0.5"}},
                "Axis 'F1': label min must be <= 0, the initial angle (got 0.5)");
  ExpectRefused("Axis", base, {{"labels", "goal:-1 max:-0.5"}},
                "Axis 'F1': label max must be >= 0, the initial angle (got -0.5)");
  ExpectRefused("Axis", base, {{"labels", "goal:2 min:0 max:1.5"}},
                "Axis 'F1': label goal must be within [min, max] = [0, 1.5] (got 2)");
  ExpectRefused("Axis", base, {{"labels", "goal:1 initial_to_goal:0"}},
                "Axis 'F1': label initial_to_goal is reserved for the constraint from 0 to goal");
  ExpectRefused("Axis", base, {{"target", ""}},
                "Axis 'F1': target must be a valid fixture name (got \"\")");
  ExpectRefused("Axis", base, {{"target", "F1"}},
                "Axis 'F1': target must not be the Axis itself (got \"F1\")");
  ExpectRefused("Axis", base, {{"labels", "goal:1 goal:2"}},
                "Axis 'F1': parameter labels: label 'goal' appears twice in \"goal:1 goal:2\"");
}

// A valve handle (GraspCylinder G1) on a wheel whose axis is tilted; the Axis
// is placed from a center and 20 noisy points on the wheel's rim.
class AxisTurnTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(2024);
    std::normal_distribution<double> noise(0, 1e-3);
    const Eigen::Vector3d u = normal_.unitOrthogonal();
    const Eigen::Vector3d v = normal_.cross(u);
    std::string points;
    for (int i = 0; i < 20; ++i) {
      const double a = 2 * M_PI * i / 20;
      const Eigen::Vector3d p = center_ + 0.15 * (std::cos(a) * u + std::sin(a) * v) +
                                Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      points += (i ? "; " : "") + FormatParam(p);
      points_.push_back(p);
    }
    fixtures_["G1"] =
        MakeFixture("GraspCylinder", "G1", {}, Pose::FromXyzRpy(1.1, 0.3, 1.0, 0.2, 0.1, -0.4));
    fixtures_["A1"] = MakeFixture("Axis", "A1",
                                  {{"target", "G1"},
                                   {"center", FormatParam(center_)},
                                   {"points", points},
                                   {"labels", "min:-10deg goal:120deg max:130deg"}},
                                  Pose::Identity());
    ConstraintContext context = ContextAt(Pose::Identity());
    context.fixture_in_world_of = [this](const std::string& name) {
      return ResolveInWorld(name, fixtures_, nullptr);
    };
    constraints_ = ConstraintsOf(fixtures_.at("A1"), context);
  }

  // G1 turned by `angle` about the true axis.
  Pose Turned(double angle) const {
    Pose about;
    about.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(angle, normal_));
    Pose to_center;
    to_center.position = center_;
    return to_center * about * to_center.Inverse() * fixtures_.at("G1").pose;
  }

  const Eigen::Vector3d normal_ = Eigen::Vector3d(0.2, 1, 0.4).normalized();
  const Eigen::Vector3d center_ = Eigen::Vector3d(1, 0.5, 1);
  const double goal_ = 120 * M_PI / 180;
  Points points_;
  FixtureMap fixtures_;
  std::vector<Constraint> constraints_;
};

TEST_F(AxisTurnTest, FitsTheAxisWithinADegree) {
  const PlaneFit fit = FitPlane(points_);
  EXPECT_GT(fit.rms, 0.5e-3);
  EXPECT_LT(fit.rms, 1.5e-3);
  const Tsr& turn = Find(constraints_, "initial_to_goal").tsr;
  const Eigen::Vector3d axis = turn.origin.orientation * Eigen::Vector3d::UnitZ();
  // The points go counterclockwise about normal_, so the fit points the same way.
  EXPECT_LT(std::acos(std::min(1.0, axis.dot(normal_))), M_PI / 180);
  // The axis passes within a few mm of the center.
  const Eigen::Vector3d off = turn.origin.position - center_;
  EXPECT_LT((off - off.dot(normal_) * normal_).norm(), 3e-3);
}

TEST_F(AxisTurnTest, InitialToGoalHoldsTheTargetTurningFromZeroToGoal) {
  const Constraint& c = Find(constraints_, "initial_to_goal");
  EXPECT_EQ(c.subject, "fixture:G1");
  EXPECT_TRUE(c.usable_along);
  EXPECT_TRUE(c.closes_chain);
  // Within the fit's accuracy (about a milliradian, 0.15 m from the axis).
  const double tolerance = 5e-3;
  EXPECT_TRUE(c.tsr.Contains(Turned(0), 1e-9));
  EXPECT_TRUE(c.tsr.Contains(Turned(goal_ / 2), tolerance));
  EXPECT_TRUE(c.tsr.Contains(Turned(goal_), tolerance));
  EXPECT_FALSE(c.tsr.Contains(Turned(goal_ + 0.3), tolerance));
  EXPECT_FALSE(c.tsr.Contains(Turned(-0.3), tolerance));
  // Moved along the axis is not a turn.
  Pose shifted = Turned(goal_ / 2);
  shifted.position += 0.05 * normal_;
  EXPECT_FALSE(c.tsr.Contains(shifted, tolerance));
}

TEST_F(AxisTurnTest, EachLabelIsATurnToItsAngle) {
  const Constraint& goal = Find(constraints_, "goal");
  EXPECT_FALSE(goal.usable_along);
  EXPECT_EQ(goal.subject, "fixture:G1");
  EXPECT_TRUE(goal.tsr.Contains(Turned(goal_), 5e-3));
  EXPECT_FALSE(goal.tsr.Contains(Turned(goal_ / 2), 5e-3));
  EXPECT_TRUE(Find(constraints_, "min").tsr.Contains(Turned(-10 * M_PI / 180), 5e-3));
  EXPECT_TRUE(Find(constraints_, "max").tsr.Contains(Turned(130 * M_PI / 180), 5e-3));
}

TEST_F(AxisTurnTest, ATargetThatCannotBeResolvedIsReported) {
  fixtures_.erase("G1");
  ConstraintContext context = ContextAt(Pose::Identity());
  context.fixture_in_world_of = [this](const std::string& name) {
    return ResolveInWorld(name, fixtures_, nullptr);
  };
  EXPECT_THROW_MESSAGE(ConstraintsOf(fixtures_.at("A1"), context),
                       "Axis 'A1': target 'G1': fixture 'G1' does not exist");
  EXPECT_THROW_MESSAGE(ConstraintsOf(fixtures_.at("A1"), ContextAt(Pose::Identity())),
                       "Axis 'A1': cannot resolve target 'G1' (no resolver)");
}

TEST(AxisTest, TheFixturePoseMovesTheAxis) {
  // Default points: the unit circle of the fixture's xy plane, so the axis is the fixture z.
  const Pose pose = Pose::FromXyzRpy(0, 0, 1, M_PI / 2, 0, 0);  // fixture z = world -y
  const Fixture f = MakeFixture("Axis", "A1", {{"target", "G1"}, {"labels", "goal:-90deg"}}, pose);
  ConstraintContext context = ContextAt(pose);
  const Pose target = Pose::FromXyzRpy(0.1, 0, 1, 0, 0, 0);
  context.fixture_in_world_of = [&](const std::string&) { return target; };
  const auto constraints = ConstraintsOf(f, context);
  // -90 degrees about world -y (+90 about +y) takes (0.1, 0, 1) to (0, 0, 0.9).
  Pose turned;
  turned.position = Eigen::Vector3d(0, 0, 0.9);
  turned.orientation = Eigen::AngleAxisd(-M_PI / 2, -Eigen::Vector3d::UnitY());
  EXPECT_TRUE(Find(constraints, "goal").tsr.Contains(turned));
  EXPECT_TRUE(Find(constraints, "initial_to_goal").tsr.Contains(target));
}

// ---------------------------------------------------------------------------
// PlanarPath

// A tool at p (fixture frame) with its z into the surface, spun by `spin`.
Pose ToolAt(double x, double y, double spin) {
  return Pose::FromXyzRpy(x, y, 0, 0, 0, spin) * Pose::FromXyzRpy(0, 0, 0, M_PI, 0, 0);
}

TEST(PlanarPathTest, DefaultsAndConstraintNames) {
  const Fixture f = MakeFixture("PlanarPath", "P1");
  EXPECT_EQ(FormatParam(f.params.at("points")), "0 0 0; 0.2 0 0; 0.1 0.2 0");
  EXPECT_EQ(std::get<double>(f.params.at("closed")), 1);
  EXPECT_EQ(std::get<std::string>(f.params.at("subject")), "gripper:right");
  EXPECT_EQ(Registry().Get("PlanarPath").ConstraintNames(f),
            (std::vector<std::string>{"start", "segment0", "segment1", "segment2", "vertex0",
                                      "vertex1", "vertex2", "end"}));
  const Fixture open = MakeFixture("PlanarPath", "P2", {{"closed", "0"}});
  EXPECT_EQ(Registry().Get("PlanarPath").ConstraintNames(open),
            (std::vector<std::string>{"start", "segment0", "segment1", "vertex0", "vertex1",
                                      "vertex2", "end"}));
}

TEST(PlanarPathTest, RefusesBadParameters) {
  ExpectRefused("PlanarPath", {}, {{"points", "0 0 0"}},
                "PlanarPath 'F1': points must have at least 2 points (got 1)");
  ExpectRefused("PlanarPath", {}, {{"points", "0 0 0; 1 0 0"}},
                "PlanarPath 'F1': a closed path needs at least 3 points (got 2)");
  ExpectRefused("PlanarPath", {}, {{"points", "0 0 0; 1 0 0; 1 1 0.01"}},
                "PlanarPath 'F1': point 2 is 0.01 m off the fixture's xy plane (z must be 0 "
                "within 1e-06 m)");
  ExpectRefused("PlanarPath", {}, {{"points", "0 0 0; 1 0 0; 1 0 0"}},
                "PlanarPath 'F1': points 1 and 2 coincide (segment 1 would have zero length)");
  ExpectRefused("PlanarPath", {}, {{"points", "0 0 0; 1 0 0; 0 0 0"}},
                "PlanarPath 'F1': points 2 and 0 coincide (segment 2 would have zero length)");
  ExpectRefused("PlanarPath", {}, {{"closed", "2"}},
                "PlanarPath 'F1': closed must be 0 or 1 (got 2)");
  ExpectRefused(
      "PlanarPath", {}, {{"subject", "right"}},
      "PlanarPath 'F1': subject must be gripper:<name> or fixture:<name> (got \"right\")");
  ExpectRefused("PlanarPath", {}, {{"subject", "fixture:F1"}},
                "PlanarPath 'F1': subject must not be the fixture itself (got \"fixture:F1\")");
  EXPECT_NO_THROW(MakeFixture("PlanarPath", "P", {{"points", "0 0 0; 1 0 1e-7"}, {"closed", "0"}}));
}

TEST(PlanarPathTest, SegmentsHoldTheToolOnTheSurfaceAlongThem) {
  const Pose pose = Pose::FromXyzRpy(2, 0, 1, 0, -M_PI / 2, 0);  // a wall facing -x
  const Fixture f = MakeFixture("PlanarPath", "P1", {{"subject", "fixture:Drill"}}, pose);
  const auto constraints = ConstraintsOf(f, ContextAt(pose));
  const Constraint& s1 = Find(constraints, "segment1");  // (0.2, 0) to (0.1, 0.2)
  EXPECT_EQ(s1.subject, "fixture:Drill");
  EXPECT_TRUE(s1.usable_along);
  EXPECT_FALSE(Find(constraints, "start").usable_along);
  EXPECT_TRUE(s1.tsr.Contains(pose * ToolAt(0.15, 0.1, 0.7)));
  EXPECT_TRUE(s1.tsr.Contains(pose * ToolAt(0.2, 0, -2)));
  EXPECT_TRUE(s1.tsr.Contains(pose * ToolAt(0.1, 0.2, 3)));
  EXPECT_FALSE(s1.tsr.Contains(pose * ToolAt(0.15, 0.12, 0)));                    // off the line
  EXPECT_FALSE(s1.tsr.Contains(pose * ToolAt(0.05, 0.3, 0)));                     // past its end
  EXPECT_FALSE(s1.tsr.Contains(pose * Pose::FromXyzRpy(0.15, 0.1, 0, 0, 0, 0)));  // z out
  EXPECT_FALSE(s1.tsr.Contains(pose * Pose::FromXyzRpy(0.15, 0.1, 0.01, M_PI, 0, 0)));  // above
  EXPECT_TRUE(Find(constraints, "segment2").tsr.Contains(pose * ToolAt(0.05, 0.1, 0)));
  EXPECT_TRUE(Find(constraints, "start").tsr.Contains(pose * ToolAt(0, 0, 1)));
  EXPECT_TRUE(Find(constraints, "end").tsr.Contains(pose * ToolAt(0, 0, 1)));  // closed
  const Fixture open = MakeFixture("PlanarPath", "P2", {{"closed", "0"}});
  EXPECT_TRUE(Find(ConstraintsOf(open, ContextAt(Pose::Identity())), "end")
                  .tsr.Contains(ToolAt(0.1, 0.2, 0)));
}

TEST(PlanarPathTest, VerticesAreGoalsAtEachPoint) {
  const Pose pose = Pose::FromXyzRpy(2, 0, 1, 0, -M_PI / 2, 0);
  const Fixture f = MakeFixture("PlanarPath", "P1", {{"subject", "fixture:Drill"}}, pose);
  const auto constraints = ConstraintsOf(f, ContextAt(pose));
  const Constraint& v1 = Find(constraints, "vertex1");  // (0.2, 0)
  EXPECT_EQ(v1.subject, "fixture:Drill");
  EXPECT_FALSE(v1.usable_along);
  EXPECT_EQ(v1.description, "tool at point 1, into the surface (the goal of along=segment0)");
  EXPECT_EQ(Find(constraints, "vertex0").description,
            "tool at point 0, into the surface (the goal of along=segment2)");
  EXPECT_TRUE(v1.tsr.Contains(pose * ToolAt(0.2, 0, 2.5)));  // any spin
  EXPECT_FALSE(v1.tsr.Contains(pose * ToolAt(0.19, 0, 0)));
  EXPECT_FALSE(v1.tsr.Contains(pose * Pose::FromXyzRpy(0.2, 0, 0, 0, 0, 0)));  // not into it
  EXPECT_TRUE(Find(constraints, "vertex2").tsr.Contains(pose * ToolAt(0.1, 0.2, 0)));
  // The end of segment k lies on vertex k+1.
  EXPECT_TRUE(Find(constraints, "segment1").tsr.Contains(pose * ToolAt(0.1, 0.2, 0)));
}

// ---------------------------------------------------------------------------
// Vector

TEST(VectorTest, DefaultsAndRefusals) {
  const Fixture f = MakeFixture("Vector", "V1");
  EXPECT_EQ(FormatParam(f.params.at("direction")), "0 0 1");
  EXPECT_EQ(std::get<double>(f.params.at("distance")), 0.1);
  EXPECT_EQ(Registry().Get("Vector").ConstraintNames(f),
            (std::vector<std::string>{"start", "along", "end"}));
  ExpectRefused("Vector", {}, {{"direction", "0 0 0"}},
                "Vector 'F1': direction must not be zero (got 0 0 0)");
  ExpectRefused("Vector", {}, {{"distance", "-0.2"}},
                "Vector 'F1': distance must be > 0 (got -0.2)");
}

TEST(VectorTest, AlongIsAStraightMotionKeepingTheOrientation) {
  const Pose pose = Pose::FromXyzRpy(0.5, 0.2, 0.9, 0.3, 0.2, 1.0);  // the grasping gripper
  const Fixture f =
      MakeFixture("Vector", "V1", {{"direction", "0 0 2"}, {"distance", "0.3"}}, pose);
  const auto constraints = ConstraintsOf(f, ContextAt(pose));
  auto lifted = [&](double d) {
    Pose p = pose;
    p.position += pose.orientation * Eigen::Vector3d(0, 0, d);
    return p;
  };
  const Constraint& along = Find(constraints, "along");
  EXPECT_TRUE(along.usable_along);
  EXPECT_TRUE(along.tsr.Contains(lifted(0)));
  EXPECT_TRUE(along.tsr.Contains(lifted(0.15)));
  EXPECT_TRUE(along.tsr.Contains(lifted(0.3)));
  EXPECT_FALSE(along.tsr.Contains(lifted(0.31)));
  EXPECT_FALSE(along.tsr.Contains(lifted(-0.01)));
  EXPECT_FALSE(along.tsr.Contains(lifted(0.1) * Pose::FromXyzRpy(0, 0, 0, 0, 0, 0.1)));
  EXPECT_TRUE(Find(constraints, "start").tsr.Contains(lifted(0)));
  EXPECT_FALSE(Find(constraints, "start").tsr.Contains(lifted(0.1)));
  EXPECT_TRUE(Find(constraints, "end").tsr.Contains(lifted(0.3)));
  // Any direction, including straight down the fixture x.
  const Fixture x = MakeFixture("Vector", "V2", {{"direction", "-1 0 0"}});
  EXPECT_TRUE(Find(ConstraintsOf(x, ContextAt(Pose::Identity())), "end")
                  .tsr.Contains(Pose::FromXyzRpy(-0.1, 0, 0, 0, 0, 0)));
}

// ---------------------------------------------------------------------------
// Box

TEST(BoxTest, InsideIsTheVolumeInAnyOrientation) {
  const Fixture f = MakeFixture("Box", "B1", {{"size", "0.2 0.4 0.6"}});
  EXPECT_EQ(Registry().Get("Box").ConstraintNames(f), (std::vector<std::string>{"inside"}));
  const Tsr& inside = Find(ConstraintsOf(f, ContextAt(Pose::Identity())), "inside").tsr;
  EXPECT_TRUE(inside.Contains(Pose::FromXyzRpy(0.09, -0.19, 0.29, 1, 1.2, -3)));
  EXPECT_FALSE(inside.Contains(Pose::FromXyzRpy(0.11, 0, 0, 0, 0, 0)));
  EXPECT_FALSE(inside.Contains(Pose::FromXyzRpy(0, 0, -0.31, 0, 0, 0)));
  ExpectRefused("Box", {}, {{"size", "0.1 0 0.1"}},
                "Box 'F1': size must be > 0 in every coordinate (got 0.1 0 0.1)");
}

// ---------------------------------------------------------------------------
// RotaryCutTool

TEST(RotaryCutToolTest, TipIsAtTheEndOfTheBitAnySpin) {
  const Fixture f = MakeFixture("RotaryCutTool", "Drill", {{"length", "0.1"}, {"axis", "1 0 0"}});
  EXPECT_EQ(std::get<double>(f.params.at("depth")), 0.01);
  EXPECT_EQ(Registry().Get("RotaryCutTool").CutDepth(f), 0.01);
  EXPECT_EQ(Registry().Get("GraspCylinder").CutDepth(MakeFixture("GraspCylinder", "G", {})),
            std::nullopt);
  const Constraint tip = Find(ConstraintsOf(f, ContextAt(Pose::Identity())), "tip");
  EXPECT_EQ(tip.subject, "fixture:Drill");
  // Tip frame: z along the bit (fixture x).
  const Pose tip_frame = Pose::FromXyzRpy(0.1, 0, 0, 0, M_PI / 2, 0);
  EXPECT_TRUE(tip.tsr.Contains(tip_frame));
  EXPECT_TRUE(tip.tsr.Contains(tip_frame * Pose::FromXyzRpy(0, 0, 0, 0, 0, 2)));
  EXPECT_FALSE(tip.tsr.Contains(tip_frame * Pose::FromXyzRpy(0, 0, 0.01, 0, 0, 0)));
  EXPECT_FALSE(tip.tsr.Contains(tip_frame * Pose::FromXyzRpy(0, 0, 0, 0.1, 0, 0)));
  // No radius: nothing would read it.
  ExpectRefused("RotaryCutTool", {}, {{"radius", "0.004"}},
                "RotaryCutTool 'F1': unknown parameter 'radius' (known: axis, depth, length)");
  ExpectRefused("RotaryCutTool", {}, {{"length", "-1"}},
                "RotaryCutTool 'F1': length must be > 0 (got -1)");
  ExpectRefused("RotaryCutTool", {}, {{"depth", "-0.001"}},
                "RotaryCutTool 'F1': depth must be >= 0 (got -0.001)");
  ExpectRefused("RotaryCutTool", {}, {{"axis", "0 0 1e-12"}},
                "RotaryCutTool 'F1': axis must not be zero (got 0 0 1e-12)");
}

}  // namespace
}  // namespace jig::core
