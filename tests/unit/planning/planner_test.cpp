#include <gtest/gtest.h>
#include <jig/core/fixture_store.h>
#include <jig/plan/lever_valve.h>
#include <jig/planning/planner.h>
#include <jig/world/scene.h>
#include <support/chimp.h>

namespace jig::planning {
namespace {

using test::Chimp;
using test::Home;

// A horizontal lever handle along world y, 1 m in front of the robot, grasped
// from the robot's side, and the valve axis (world +x) it turns about.
core::FixtureMap LeverFixtures(double x = 0.95, double y = -0.3, double z = 1.0) {
  return plan::LeverValveStore(Eigen::Vector3d(x, y, z)).all();
}

plan::PlanRequest ValveRequest(double budget = 5) {
  plan::PlanRequest r;
  r.id = "t1";
  r.time_budget_s = budget;
  r.steps = plan::LeverValveSteps();
  return r;
}

TEST(PlannerTest, PlansTheValveTurnWithTaggedSegments) {
  Planner planner(Chimp());
  const core::FixtureMap fixtures = LeverFixtures();
  plan::PlanResult r = planner.Plan(ValveRequest(), fixtures, Home());
  ASSERT_TRUE(r.ok()) << plan::StatusName(r.status) << ": " << r.reason;
  ASSERT_EQ(r.segments.size(), 4u);
  EXPECT_EQ(r.segments[0].controller, "joint");
  EXPECT_EQ(r.segments[2].controller, "workspace_force");
  ASSERT_EQ(r.segments[2].tags.size(), 2u);
  EXPECT_EQ(r.segments[2].tags[0].name, "Valve");
  EXPECT_EQ(r.segments[2].tags[1].name, "Handle");
  // Continuity: each segment starts where the previous one ended.
  for (std::size_t i = 1; i < r.segments.size(); ++i) {
    EXPECT_LT((r.segments[i].waypoints.front() - r.segments[i - 1].waypoints.back()).norm(), 1e-9);
  }
  // The turn ends with the handle turned by the goal angle about the axis.
  const core::Pose before = test::TcpPose(r.segments[2].waypoints.front());
  const core::Pose after = test::TcpPose(r.segments[2].waypoints.back());
  const Eigen::Vector3d hub(0.95, -0.3, 1.0);
  const Eigen::Vector3d a = (before.position - hub), b = (after.position - hub);
  EXPECT_NEAR(std::acos(a.normalized().dot(b.normalized())), M_PI / 2, 0.02);
  EXPECT_NEAR(a.x(), b.x(), 0.005);  // stayed in the rotation plane
  for (const auto& seg : r.segments) {
    for (std::size_t i = 1; i < seg.times.size(); ++i) EXPECT_GT(seg.times[i], seg.times[i - 1]);
    for (const auto& q : seg.waypoints) EXPECT_TRUE(Chimp().WithinLimits(q, 1e-6));
  }
}

TEST(PlannerTest, PlansEachValveOfTheValvesScene) {
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(
      world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene")));
  // The lever: hub at (1.10, -0.55, 1.00), handle along world -y, turning down.
  // The robot has driven up to it, as the operators would.
  planner.SetBase(core::Pose::FromXyzRpy(0.0, -0.55, 0, 0, 0, 0));
  plan::PlanResult lever = planner.Plan(ValveRequest(), LeverFixtures(1.10, -0.55, 1.00), Home());
  EXPECT_TRUE(lever.ok()) << plan::StatusName(lever.status) << ": " << lever.reason;
  EXPECT_LT(lever.planning_time_s, 5.0);
}

TEST(PlannerTest, FailuresNameTheStepAndTheFixture) {
  Planner planner(Chimp());
  const core::FixtureMap fixtures = LeverFixtures();
  plan::PlanRequest r = ValveRequest();
  r.steps = plan::ParsePlanSteps("Plan(to=Handle.pregrasp); Plan(to=Nope.grasp)");
  plan::PlanResult res = planner.Plan(r, fixtures, Home());
  EXPECT_EQ(res.status, plan::PlanResult::Status::kUnknownFixture);
  EXPECT_EQ(res.failed_step, 1);
  EXPECT_EQ(res.reason, "step 2: no fixture named 'Nope'");

  r.steps = plan::ParsePlanSteps("Plan(to=Handle.grip)");
  res = planner.Plan(r, fixtures, Home());
  EXPECT_EQ(res.status, plan::PlanResult::Status::kUnknownConstraint);
  EXPECT_EQ(res.reason,
            "step 1: GraspCylinder 'Handle' has no constraint 'grip' (it has: pregrasp, approach, "
            "grasp)");

  r.steps = plan::ParsePlanSteps("Plan(along=Handle.grasp, to=Handle.grasp)");
  res = planner.Plan(r, fixtures, Home());
  EXPECT_EQ(res.status, plan::PlanResult::Status::kNotAlong);
  EXPECT_EQ(res.reason, "step 1: Handle.grasp cannot be used with along= (it is a goal region)");

  // Far out of reach.
  const core::FixtureMap far = LeverFixtures(4.0, 0, 1.0);
  r.steps = plan::ParsePlanSteps("Plan(to=Handle.pregrasp)");
  r.time_budget_s = 1;
  res = planner.Plan(r, far, Home());
  EXPECT_EQ(res.status, plan::PlanResult::Status::kUnreachable);
  EXPECT_EQ(res.failed_step, 0);
  EXPECT_NE(res.reason.find("step 1: Handle.pregrasp"), std::string::npos) << res.reason;

  r.time_budget_s = 0;
  res = planner.Plan(r, fixtures, Home());
  EXPECT_EQ(res.status, plan::PlanResult::Status::kInvalidRequest);
}

TEST(PlannerTest, StartInCollisionIsRefused) {
  Planner planner(Chimp());
  world::Scene scene = world::Scene::FromString(
      "box slab pose=\"0.25 0 1.5 0 0 0\" size=\"0.6 0.6 0.1\"\n", "test.scene");
  planner.SetWorld(world::BuildOctree(scene));
  plan::PlanResult res = planner.Plan(ValveRequest(), LeverFixtures(), Home());
  EXPECT_EQ(res.status, plan::PlanResult::Status::kStartInCollision);
  EXPECT_NE(res.reason.find("the start configuration is in collision"), std::string::npos)
      << res.reason;
}

}  // namespace
}  // namespace jig::planning
