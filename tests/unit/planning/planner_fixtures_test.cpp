// The planner's reading of GraspCylinder, Vector, PlanarPath, RotaryCutTool and Box fixtures,
// and full turns of wheel valves.
#include <gtest/gtest.h>
#include <jig/core/fixture_store.h>
#include <jig/plan/wizards.h>
#include <jig/planning/planner.h>
#include <jig/world/scene.h>
#include <support/chimp.h>

#include <cmath>

namespace jig::planning {
namespace {

using test::Chimp;
using test::Home;
using Store = test::FixtureBuilder;

using test::TcpPose;

const auto Columns = core::Pose::RotationFromAxes;

plan::PlanRequest Request(const std::string& steps, double budget = 5) {
  plan::PlanRequest r;
  r.id = "t";
  r.time_budget_s = budget;
  r.steps = plan::ParsePlanSteps(steps);
  return r;
}

// A horizontal bar 1 m ahead, grasped from the robot's side, and a liftoff.
void AddBarAndLiftoff(Store& s, const std::string& direction = "0 0 1") {
  s.Add("GraspCylinder", "G", core::FrameRef::World(),
        core::Pose{
            Eigen::Vector3d(1.0, -0.2, 1.0),
            Columns(-Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY())},
        {{"radius", "0.02"}, {"length", "0.2"}, {"pregrasp_offset", "0.12"}});
  // Placed far from the bar: a Vector moves the gripper from where it is.
  s.Add("Vector", "V", core::FrameRef::World(), core::Pose::FromXyzRpy(5, 5, 0, 0.3, 0, 0),
        {{"direction", direction}, {"distance", "0.15"}});
}

core::FixtureMap BarAndLiftoff(const std::string& direction = "0 0 1") {
  Store s;
  AddBarAndLiftoff(s, direction);
  return s.all();
}

TEST(PlannerFixturesTest, VectorLiftsTheGripperFromWhereItIs) {
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(world::Scene{}));  // known to be free
  plan::PlanResult r = planner.Plan(
      Request(
          "Plan(to=G.pregrasp); Plan(along=G.approach, to=G.grasp); Plan(along=V.along, to=V.end)"),
      BarAndLiftoff(), Home());
  ASSERT_TRUE(r.ok()) << plan::StatusName(r.status) << ": " << r.reason;
  ASSERT_EQ(r.segments.size(), 3u);
  const core::Pose grasp = TcpPose(r.segments[2].waypoints.front());
  const core::Pose lifted = TcpPose(r.segments[2].waypoints.back());
  // The fixture's frame is rolled, but the direction (0 0 1) is in it: rolled 0.3 rad about x.
  const Eigen::Vector3d up =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  EXPECT_LT((lifted.position - (grasp.position + 0.15 * up)).norm(), 1e-3);
  EXPECT_LT(lifted.orientation.angularDistance(grasp.orientation), 1e-3);
  for (const auto& q : r.segments[2].waypoints) {
    const Eigen::Vector3d d = TcpPose(q).position - grasp.position;
    EXPECT_LT((d - d.dot(up) * up).norm(), 2e-3);  // on the line
  }
  EXPECT_EQ(r.segments[2].tags[0].name, "V");
}

TEST(PlannerFixturesTest, ApproachesAGraspAtTheRollItsPregraspWasReachedAt) {
  // A bar 1 m ahead whose angle 0 is on its far side, out of reach: any roll
  // about it is allowed, so the gripper comes from the robot's side, and the
  // approach is the radial line at that roll.
  Store s;
  const core::Pose bar{
      Eigen::Vector3d(1.0, -0.2, 1.0),
      Columns(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY())};
  s.Add("GraspCylinder", "G", core::FrameRef::World(), bar,
        {{"radius", "0.02"},
         {"length", "0.2"},
         {"pregrasp_offset", "0.12"},
         {"roll_range", "360deg"}});
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(world::Scene{}));  // known to be free
  plan::PlanResult r =
      planner.Plan(Request("Plan(to=G.pregrasp); Plan(along=G.approach, to=G.grasp); "
                           "Plan(along=G.approach, to=G.pregrasp)"),
                   s.all(), Home());
  ASSERT_TRUE(r.ok()) << plan::StatusName(r.status) << ": " << r.reason;
  ASSERT_EQ(r.segments.size(), 3u);
  auto in_bar = [&](const Eigen::VectorXd& q) { return bar.Inverse() * TcpPose(q); };
  const core::Pose pregrasp = in_bar(r.segments[1].waypoints.front());
  const double roll = std::atan2(pregrasp.position.y(), pregrasp.position.x());
  EXPECT_GT(std::abs(roll), 1.0);  // not the nominal angle 0
  const Eigen::Vector3d radial(std::cos(roll), std::sin(roll), 0);
  for (int k : {1, 2}) {
    for (const auto& q : r.segments[k].waypoints) {
      const core::Pose p = in_bar(q);
      // On the radial line at the pregrasp's roll, pointing at the axis, same orientation.
      EXPECT_LT((p.position - p.position.dot(radial) * radial).norm(), 2e-3);
      EXPECT_LT((p.orientation * Eigen::Vector3d::UnitZ() + radial).norm(), 2e-3);
      EXPECT_LT(p.orientation.angularDistance(pregrasp.orientation), 2e-3);
    }
  }
  // In to the axis (grasp_offset 0) and back out to the pregrasp standoff.
  EXPECT_LT(in_bar(r.segments[1].waypoints.back()).position.norm(), 1e-3);
  EXPECT_NEAR(in_bar(r.segments[2].waypoints.back()).position.norm(), 0.12, 1e-3);
}

// The pick wizard with its place step: the bar lifted off, then carried into a
// drop box to the robot's right that the liftoff's end is outside of.
TEST(PlannerFixturesTest, APickWithAPlaceStepPlansThePlaceIntoTheDropBox) {
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(world::Scene{}));
  Store s;
  AddBarAndLiftoff(s);
  const Eigen::Vector3d centre(0.8, -0.7, 0.9), size(0.2, 0.2, 0.2);
  s.Add("Box", "Drop", core::FrameRef::World(), core::Pose{centre, Eigen::Quaterniond::Identity()},
        {{"size", "0.2 0.2 0.2"}});
  plan::PlanRequest request;
  request.id = "t";
  request.time_budget_s = 5;
  request.steps = plan::PickSteps("G", "V", "Drop", s.all());
  ASSERT_EQ(request.steps.size(), 4u);
  const plan::PlanResult r = planner.Plan(request, s.all(), Home());
  ASSERT_TRUE(r.ok()) << plan::StatusName(r.status) << ": " << r.reason;
  ASSERT_EQ(r.segments.size(), 4u);
  const plan::Segment& place = r.segments[3];
  EXPECT_EQ(place.step, 3);
  ASSERT_EQ(place.tags.size(), 1u);
  EXPECT_EQ(place.tags[0].name, "Drop");
  EXPECT_TRUE(place.waypoints.front().isApprox(r.segments[2].waypoints.back(), 1e-9));
  auto inside = [&](const Eigen::VectorXd& q) {
    const Eigen::Vector3d d = TcpPose(q).position - centre;
    return (d.cwiseAbs() - 0.5 * size).maxCoeff() <= 1e-3;
  };
  EXPECT_FALSE(inside(place.waypoints.front()));
  EXPECT_TRUE(inside(place.waypoints.back()))
      << TcpPose(place.waypoints.back()).position.transpose();
}

TEST(PlannerFixturesTest, VectorStartIsWhereItWasFirstUsed) {
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(world::Scene{}));  // known to be free
  plan::PlanResult r =
      planner.Plan(Request("Plan(to=G.pregrasp); Plan(along=G.approach, to=G.grasp); "
                           "Plan(along=V.along, to=V.end); Plan(along=V.along, to=V.start)"),
                   BarAndLiftoff(), Home());
  ASSERT_TRUE(r.ok()) << plan::StatusName(r.status) << ": " << r.reason;
  const core::Pose grasp = TcpPose(r.segments[2].waypoints.front());
  const core::Pose back = TcpPose(r.segments[3].waypoints.back());
  EXPECT_LT((back.position - grasp.position).norm(), 1e-3);
}

// The wall task: a drill held by the gripper (Box = body, RotaryCutTool = bit,
// both parented to the tool frame), a triangle on a wall 1.05 m ahead.
struct Drill {
  core::FixtureMap fixtures;
  core::Pose path;  // the PlanarPath frame (z out of the wall)
};

Drill DrillAndTriangle(const Eigen::Vector3d& body_size = Eigen::Vector3d(0.07, 0.08, 0.22)) {
  Store s;
  s.Add("Box", "DrillBody", core::FrameRef::Link("gripper_tcp"),
        core::Pose::FromXyzRpy(0, 0.1, 0.055, 0, 0, 0),
        {{"size", std::to_string(body_size.x()) + " " + std::to_string(body_size.y()) + " " +
                      std::to_string(body_size.z())}});
  s.Add("RotaryCutTool", "Bit", core::FrameRef::Link("gripper_tcp"),
        core::Pose::FromXyzRpy(0, 0.1, 0.165, 0, 0, 0), {{"length", "0.05"}, {"depth", "0.015"}});
  const core::Pose path{
      Eigen::Vector3d(1.05, 0, 1.1),
      Columns(-Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX())};
  s.Add("PlanarPath", "Tri", core::FrameRef::World(), path,
        {{"points", "-0.15 -0.1 0; 0.15 -0.1 0; 0 0.16 0"}, {"subject", "fixture:Bit"}});
  s.Add("Vector", "In", core::FrameRef::OfFixture("Tri"), core::Pose::Identity(),
        {{"direction", "0 0 -1"}, {"distance", "0.015"}, {"subject", "fixture:Bit"}});
  return {s.all(), path};
}

const char* kCut =
    "Plan(to=Tri.start); Plan(along=In.along, to=In.end); Plan(along=Tri.segment0, "
    "to=Tri.vertex1); "
    "Plan(along=Tri.segment1, to=Tri.vertex2); Plan(along=Tri.segment2, to=Tri.vertex0); "
    "Plan(along=In.along, to=In.start)";

TEST(PlannerFixturesTest, CutsATriangleWithTheBitOfAHeldDrill) {
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(world::Scene{}));  // known to be free
  planner.SetBase(core::Pose::FromXyzRpy(-0.3, 0, 0, 0, 0, 0));
  const Drill d = DrillAndTriangle();
  plan::PlanResult r = planner.Plan(Request(kCut), d.fixtures, Home());
  ASSERT_TRUE(r.ok()) << plan::StatusName(r.status) << ": " << r.reason;
  ASSERT_EQ(r.segments.size(), 6u);
  const core::Pose base = core::Pose::FromXyzRpy(-0.3, 0, 0, 0, 0, 0);
  // The bit's tip in the path frame.
  auto tip = [&](const Eigen::VectorXd& q) {
    return d.path.Inverse() * (TcpPose(q, base) * Eigen::Vector3d(0, 0.1, 0.215));
  };
  const Eigen::Vector3d v0(-0.15, -0.1, 0), v1(0.15, -0.1, 0), v2(0, 0.16, 0);
  EXPECT_LT((tip(r.segments[0].waypoints.back()) - v0).norm(), 1e-3);
  const Eigen::Vector3d in(0, 0, -0.015);
  EXPECT_LT((tip(r.segments[1].waypoints.back()) - (v0 + in)).norm(), 1e-3);
  EXPECT_LT((tip(r.segments[2].waypoints.back()) - (v1 + in)).norm(), 1e-3);
  EXPECT_LT((tip(r.segments[3].waypoints.back()) - (v2 + in)).norm(), 1e-3);
  EXPECT_LT((tip(r.segments[4].waypoints.back()) - (v0 + in)).norm(), 1e-3);
  EXPECT_LT((tip(r.segments[5].waypoints.back()) - v0).norm(), 1e-3);
  for (int k = 2; k <= 4; ++k) {
    for (const auto& q : r.segments[k].waypoints)
      EXPECT_NEAR(tip(q).z(), -0.015, 1e-3);  // at depth
    EXPECT_EQ(r.segments[k].tags[0].name, "Tri");
    EXPECT_EQ(r.segments[k].tags[1].name, "Bit");
  }
  // The bit points into the wall all along.
  for (const auto& q : r.segments[3].waypoints) {
    const Eigen::Vector3d axis =
        d.path.orientation.inverse() * (TcpPose(q, base).orientation * Eigen::Vector3d::UnitZ());
    EXPECT_LT((axis - Eigen::Vector3d(0, 0, -1)).norm(), 1e-3);
  }
}

TEST(PlannerFixturesTest, ABitFollowsAPathNoDeeperThanItCuts) {
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(world::Scene{}));  // known to be free
  planner.SetBase(core::Pose::FromXyzRpy(-0.3, 0, 0, 0, 0, 0));
  Drill d = DrillAndTriangle();
  // The approach pushes the bit 15 mm in; this bit cuts 10 mm deep.
  d.fixtures.at("Bit").params.at("depth") = 0.01;
  const plan::PlanResult r = planner.Plan(Request(kCut), d.fixtures, Home());
  EXPECT_EQ(r.status, plan::PlanResult::Status::kUnreachable);
  EXPECT_EQ(r.failed_step, 2);
  EXPECT_EQ(r.reason,
            "step 3: Bit is 15.0 mm past Tri's surface; it cuts at most 10.0 mm (its depth)");
}

TEST(PlannerFixturesTest, ABoxAttachedToTheGripperIsPartOfTheRobot) {
  Planner planner(Chimp());
  // A slab the gripper clears at home but a 1 m long box in the hand does not.
  world::Scene scene = world::Scene::FromString(
      "box slab pose=\"0.25 0 2.7 0 0 0\" size=\"0.6 0.6 0.1\"\n", "test.scene");
  planner.SetWorld(world::BuildOctree(scene));
  Drill d = DrillAndTriangle();
  ASSERT_TRUE(planner.Valid(Home()));
  plan::PlanResult r = planner.Plan(Request("Plan(to=Tri.start)"), d.fixtures, Home());
  EXPECT_NE(r.status, plan::PlanResult::Status::kStartInCollision) << r.reason;
  d = DrillAndTriangle(Eigen::Vector3d(0.07, 0.08, 1.2));
  r = planner.Plan(Request("Plan(to=Tri.start)"), d.fixtures, Home());
  EXPECT_EQ(r.status, plan::PlanResult::Status::kStartInCollision);
  EXPECT_EQ(r.reason, "the start configuration is in collision (DrillBody with world)");
  // Attached boxes last for the request only.
  EXPECT_TRUE(planner.Valid(Home()));
}

TEST(PlannerFixturesTest, TurnsTheLargeWheelAFullTurn) {
  const world::Scene scene =
      world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene");
  const world::SceneObject& wheel = *scene.Find("large_wheel");
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(scene));
  const core::Pose base =
      core::Pose::FromXyzRpy(wheel.pose.position.x() - 1.2, wheel.pose.position.y(), 0, 0, 0, 0);
  planner.SetBase(base);
  Store s;
  // A rim segment at the top of the wheel (wheel frame -y is up), the gripper in front.
  const Eigen::Vector3d radial(0, -1, 0), tangent(1, 0, 0);
  s.Add("GraspCylinder", "G", core::FrameRef::World(),
        wheel.pose * core::Pose{0.2 * radial, Columns(-Eigen::Vector3d::UnitZ(), -radial, tangent)},
        {{"radius", "0.02"}, {"length", "0.08"}, {"pregrasp_offset", "0.12"}});
  s.Add("Axis", "A", core::FrameRef::World(), wheel.pose,
        {{"points", "0.1 0 0; 0 0.1 0; -0.1 0 0"},
         {"labels", "min:0 max:360deg goal:360deg"},
         {"target", "G"}});
  plan::PlanResult r =
      planner.Plan(Request("Plan(to=G.pregrasp); Plan(along=G.approach, to=G.grasp); "
                           "Plan(along=A.initial_to_goal, to=A.goal); "
                           "Plan(along=G.approach, to=G.pregrasp)"),
                   s.all(), Home());
  ASSERT_TRUE(r.ok()) << plan::StatusName(r.status) << ": " << r.reason;
  // The turn winds once around the hub: the summed angle of the tip about the axis.
  const Eigen::Vector3d hub = wheel.pose.position;
  const Eigen::Vector3d axis = wheel.pose.orientation * Eigen::Vector3d::UnitZ();
  double turned = 0;
  const auto& turn = r.segments[2].waypoints;
  for (std::size_t i = 1; i < turn.size(); ++i) {
    Eigen::Vector3d a = TcpPose(turn[i - 1], base).position - hub,
                    b = TcpPose(turn[i], base).position - hub;
    a -= a.dot(axis) * axis;
    b -= b.dot(axis) * axis;
    turned += std::atan2(a.cross(b).dot(axis), a.dot(b));
  }
  EXPECT_NEAR(turned, 2 * M_PI, 0.02);
  EXPECT_LT((TcpPose(turn.back(), base).position - TcpPose(turn.front(), base).position).norm(),
            1e-3);
  EXPECT_EQ(r.segments[2].controller, "workspace_force");
}

}  // namespace
}  // namespace jig::planning
