#include <gtest/gtest.h>
#include <jig/core/fixture_kind.h>
#include <support/expect_throw_message.h>
#include <support/kind_test_util.h>

#include <cmath>
#include <random>

namespace jig::core {
namespace {

using test::MakeFixture;

const KindRegistry& Registry() { return KindRegistry::Builtin(); }

TEST(KindRegistryTest, BuiltinHasEveryKindOfBothPapers) {
  EXPECT_EQ(
      Registry().Names(),
      (std::vector<std::string>{"Axis", "Box", "ClosestSurface", "GraspCylinder", "Line", "Path",
                                "PlanarPath", "Point", "RotaryCutTool", "Surface", "Vector"}));
  for (const std::string& name : Registry().Names()) {
    const FixtureKind& kind = Registry().Get(name);
    EXPECT_EQ(kind.name(), name);
    EXPECT_FALSE(kind.summary().empty());
    for (const ParamSpec& spec : kind.params()) {
      EXPECT_FALSE(spec.doc.empty()) << name << "." << spec.name;
      if (spec.default_value) {
        EXPECT_EQ(TypeOf(*spec.default_value), spec.type);
      }
    }
  }
  EXPECT_EQ(Registry().Find("Foo"), nullptr);
  EXPECT_THROW_MESSAGE(Registry().Get("Foo"),
                       "unknown fixture kind 'Foo' (known: Axis, Box, ClosestSurface, "
                       "GraspCylinder, Line, Path, PlanarPath, Point, RotaryCutTool, Surface, "
                       "Vector)");
}

// The traits planners and wizards ask of a kind, one kind each but for the default.
TEST(KindRegistryTest, KindsSayWhatTheyCanDo) {
  std::vector<std::string> graspable, solid, turning, anchored, surface_paths;
  for (const std::string& name : Registry().Names()) {
    const FixtureKind& kind = Registry().Get(name);
    if (kind.graspable()) graspable.push_back(name);
    if (kind.solid()) solid.push_back(name);
    if (kind.turns_subject()) turning.push_back(name);
    if (kind.anchored_at_subject()) anchored.push_back(name);
    if (kind.follows_at_tool_depth()) surface_paths.push_back(name);
  }
  EXPECT_EQ(graspable, std::vector<std::string>{"GraspCylinder"});
  EXPECT_EQ(solid, std::vector<std::string>{"Box"});
  EXPECT_EQ(turning, std::vector<std::string>{"Axis"});
  EXPECT_EQ(anchored, std::vector<std::string>{"Vector"});
  EXPECT_EQ(surface_paths, std::vector<std::string>{"PlanarPath"});

  const Fixture cylinder =
      MakeFixture("GraspCylinder", "G", {{"radius", "0.03"}, {"length", "0.4"}});
  EXPECT_TRUE(
      Registry().Get("GraspCylinder").Extent(cylinder).isApprox(Eigen::Vector3d(0.06, 0.06, 0.4)));
  const Fixture box = MakeFixture("Box", "B", {{"size", "0.1 0.2 0.3"}});
  EXPECT_TRUE(Registry().Get("Box").Extent(box).isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  const Fixture point = MakeFixture("Point", "P");
  EXPECT_EQ(Registry().Get("Point").Extent(point), Eigen::Vector3d::Zero());
  EXPECT_TRUE(Registry().Get("Point").SubjectFrame(point).IsApprox(Pose::Identity(), 0));
}

TEST(KindRegistryTest, ARotaryCutToolsSubjectFrameIsItsTip) {
  const Fixture bit = MakeFixture("RotaryCutTool", "Bit", {{"length", "0.1"}, {"axis", "0 2 0"}});
  const Pose tip = Registry().Get("RotaryCutTool").SubjectFrame(bit);
  EXPECT_TRUE(tip.position.isApprox(Eigen::Vector3d(0, 0.1, 0)));
  EXPECT_TRUE((tip.orientation * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY()));
}

TEST(KindRegistryTest, EveryKindButAxisValidatesWithItsDefaults) {
  for (const std::string& name : Registry().Names()) {
    if (name == "Axis") continue;  // its target has no default
    const Fixture f = MakeFixture(name, "F1");
    EXPECT_EQ(f.params.size(), Registry().Get(name).params().size()) << name;
    EXPECT_NO_THROW(Registry().Validate(f)) << name;
    const auto names = Registry().Get(name).ConstraintNames(f);
    const auto constraints = Registry().Get(name).Constraints(f, test::ContextAt(Pose::Identity()));
    ASSERT_EQ(names.size(), constraints.size()) << name;
    for (size_t i = 0; i < names.size(); ++i) EXPECT_EQ(names[i], constraints[i].name);
    for (const Constraint& c : constraints) {
      EXPECT_FALSE(c.subject.empty());
      // Every region contains its own sampled poses.
      EXPECT_TRUE(c.tsr.Contains(c.tsr.PoseAt(Eigen::Matrix<double, 6, 1>::Zero())))
          << name << "." << c.name;
    }
  }
}

TEST(KindRegistryTest, ApplyParamsRefusesAnUnknownKind) {
  Fixture f;
  f.name = "F";
  f.kind = "Foo";
  const Fixture before = f;
  EXPECT_THROW(Registry().ApplyParams(f, {}), std::invalid_argument);
  EXPECT_EQ(f, before);
}

TEST(KindRegistryTest, ApplyParamsLeavesTheFixtureUnchangedWhenRefused) {
  Fixture f = MakeFixture("GraspCylinder", "G1", {{"radius", "0.03"}});
  const Fixture before = f;
  EXPECT_THROW_MESSAGE(Registry().ApplyParams(f, {{"radus", "0.1"}, {"length", "0.5"}}),
                       "GraspCylinder 'G1': unknown parameter 'radus' (known: grasp_offset, "
                       "gripper, length, pregrasp_offset, radius, roll_range, slide_range)");
  EXPECT_EQ(f, before);
  EXPECT_THROW_MESSAGE(Registry().ApplyParams(f, {{"length", "0.5"}, {"radius", "abc"}}),
                       "GraspCylinder 'G1': parameter radius: \"abc\" is not a number");
  EXPECT_EQ(f, before);
  EXPECT_THROW_MESSAGE(Registry().ApplyParams(f, {{"length", "0.5"}, {"radius", "-0.1"}}),
                       "GraspCylinder 'G1': radius must be > 0 (got -0.1)");
  EXPECT_EQ(f, before);
  Registry().ApplyParams(f, {{"length", "0.5"}});
  EXPECT_EQ(std::get<double>(f.params.at("length")), 0.5);
  EXPECT_EQ(std::get<double>(f.params.at("radius")), 0.03);  // kept from before
}

Fixture ValidGrasp() { return MakeFixture("GraspCylinder", "G1"); }

TEST(KindRegistryTest, ValidateChecksNameParentAndPose) {
  Fixture f = ValidGrasp();
  f.name = "1G";
  EXPECT_THROW_MESSAGE(Registry().Validate(f),
                       "'1G' is not a valid name (letters, digits, '_' and '-', starting with a "
                       "letter, at most 64 characters)");
  f = ValidGrasp();
  f.parent = FrameRef::OfFixture("bad name");
  EXPECT_THROW_MESSAGE(Registry().Validate(f),
                       "GraspCylinder 'G1': parent fixture:bad name is not a valid frame ('bad "
                       "name' is not a valid name)");
  f.parent = FrameRef::OfFixture("G1");
  EXPECT_THROW_MESSAGE(Registry().Validate(f), "fixture 'G1' cannot be its own parent");
  f.parent = FrameRef{FrameRef::Kind::kWorld, "x"};
  EXPECT_THROW_MESSAGE(Registry().Validate(f),
                       "GraspCylinder 'G1': parent world must have no name (got 'x')");
  f = ValidGrasp();
  f.pose.position.y() = NAN;
  EXPECT_THROW_MESSAGE(Registry().Validate(f),
                       "GraspCylinder 'G1': pose is not finite (got 0 nan 0 1 0 0 0)");
  f = ValidGrasp();
  f.pose.orientation.coeffs() << 0, 0, 0, 2;
  EXPECT_THROW_MESSAGE(Registry().Validate(f),
                       "GraspCylinder 'G1': pose orientation must be a unit quaternion (got norm "
                       "2)");
  f = ValidGrasp();
  f.kind = "Nope";
  EXPECT_THROW(Registry().Validate(f), std::invalid_argument);
  // Tombstones only need a name.
  f.deleted = true;
  f.params.clear();
  EXPECT_NO_THROW(Registry().Validate(f));
}

TEST(KindRegistryTest, ValidateChecksEveryParameter) {
  Fixture f = ValidGrasp();
  f.params.erase("radius");
  EXPECT_THROW_MESSAGE(Registry().Validate(f), "GraspCylinder 'G1': missing parameter 'radius'");
  f = ValidGrasp();
  f.params["radius"] = std::string("big");
  EXPECT_THROW_MESSAGE(Registry().Validate(f),
                       "GraspCylinder 'G1': parameter 'radius' must be a number (got a text)");
  f = ValidGrasp();
  f.params["radius"] = NAN;
  EXPECT_THROW_MESSAGE(Registry().Validate(f),
                       "GraspCylinder 'G1': parameter 'radius' must be finite (got nan)");
  f = ValidGrasp();
  f.params["colour"] = std::string("red");
  EXPECT_THROW_MESSAGE(Registry().Validate(f),
                       "GraspCylinder 'G1': unknown parameter 'colour' (known: grasp_offset, "
                       "gripper, length, pregrasp_offset, radius, roll_range, slide_range)");
  Fixture axis;
  axis.name = "A1";
  axis.kind = "Axis";
  EXPECT_THROW_MESSAGE(Registry().ApplyParams(axis, {}), "Axis 'A1': missing parameter 'target'");
}

TEST(FitPlaneTest, FitsExactPlanesWithARightHandedNormal) {
  const Points ccw{{1, 0, 2}, {0, 1, 2}, {-1, 0, 2}, {0, -1, 2}};
  const PlaneFit fit = FitPlane(ccw);
  EXPECT_TRUE(fit.centroid.isApprox(Eigen::Vector3d(0, 0, 2)));
  EXPECT_TRUE(fit.normal.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_NEAR(fit.rms, 0, 1e-12);
  const Points cw(ccw.rbegin(), ccw.rend());
  EXPECT_TRUE(FitPlane(cw).normal.isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  // Three points: the right-hand rule of their order.
  EXPECT_TRUE(
      FitPlane({{0, 0, 0}, {0, 1, 0}, {0, 0, 1}}).normal.isApprox(Eigen::Vector3d::UnitX()));
}

TEST(FitPlaneTest, FitsNoisyPointsOnATiltedCircle) {
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0, 1e-3);
  const Eigen::Vector3d normal = Eigen::Vector3d(0.3, -0.5, 1).normalized();
  const Eigen::Vector3d u = normal.unitOrthogonal();
  const Eigen::Vector3d v = normal.cross(u);
  const Eigen::Vector3d center(1, 2, 0.5);
  Points points;
  for (int i = 0; i < 20; ++i) {
    const double a = 2 * M_PI * i / 20;
    points.push_back(center + 0.2 * (std::cos(a) * u + std::sin(a) * v) +
                     Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  const PlaneFit fit = FitPlane(points);
  EXPECT_LT(std::acos(std::min(1.0, fit.normal.dot(normal))), M_PI / 180);
  EXPECT_GT(fit.rms, 0.3e-3);
  EXPECT_LT(fit.rms, 2e-3);
  EXPECT_LT((fit.centroid - center).norm(), 2e-3);
}

TEST(FitPlaneTest, RefusesPointsThatDoNotDefineAPlane) {
  EXPECT_THROW_MESSAGE(FitPlane({{0, 0, 0}, {1, 0, 0}}),
                       "points do not define a plane (2 points, need at least 3)");
  EXPECT_THROW_MESSAGE(FitPlane({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}),
                       "points do not define a plane (3 points, collinear within 1e-06 m)");
  EXPECT_THROW_MESSAGE(FitPlane({{0, 0, 0}, {1, 1e-8, 0}, {2, 0, 1e-8}, {3, 0, 0}}),
                       "points do not define a plane (4 points, collinear within 1e-06 m)");
  EXPECT_THROW_MESSAGE(FitPlane({{1, 1, 1}, {1, 1, 1}, {1, 1, 1 + 1e-9}}),
                       "points do not define a plane (3 points, coincident within 1e-06 m)");
}

}  // namespace
}  // namespace jig::core
