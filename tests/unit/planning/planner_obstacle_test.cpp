#include <gtest/gtest.h>
#include <jig/collision/collision_checker.h>
#include <jig/core/fixture_store.h>
#include <jig/planning/planner.h>
#include <jig/world/scene.h>
#include <support/chimp.h>

#include <cmath>

namespace jig::planning {
namespace {

using core::Pose;
using test::Chimp;
using test::Home;
using test::Ready;

// A thin upright rod (1.5 cm radius, 10 cm long) beside the elbow's path in the
// large wheel's turn, where the continuation of the turn from the grasp runs
// into it and a swing of the elbow on the turn's manifold passes it.
constexpr const char* kRod =
    "cylinder rod pose=\"0.53 -0.03 1.21 0 0 0\" radius=0.015 length=0.1\n";

const world::Scene& Valves() {
  static const world::Scene scene =
      world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene");
  return scene;
}

world::Scene WithRod() {
  world::Scene scene = Valves();
  const world::Scene rod = world::Scene::FromString(kRod, "rod.scene");
  scene.objects.insert(scene.objects.end(), rod.objects.begin(), rod.objects.end());
  return scene;
}

const world::SceneObject& Wheel() { return *Valves().Find("large_wheel"); }

// The large wheel as the planning benchmark models it: a GraspCylinder on the
// rim's lowest segment, the gripper coming from the robot's side, and the Axis
// that turns it a full turn.
core::FixtureMap WheelFixtures() {
  const Eigen::Vector3d radial(0, -1, 0), tangent(1, 0, 0);  // rim angle -90 deg
  test::FixtureBuilder f;
  f.Add("GraspCylinder", "G", core::FrameRef::World(),
        Wheel().pose * Pose{Wheel().Number("radius") * radial,
                            Pose::RotationFromAxes(-Eigen::Vector3d::UnitZ(), -radial, tangent)},
        {{"radius", "0.02"}, {"length", "0.08"}, {"pregrasp_offset", "0.12"}});
  f.Add("Axis", "A", core::FrameRef::World(), Wheel().pose,
        {{"points", "0.1 0 0; 0 0.1 0; -0.1 0 0"},
         {"labels", "min:0 max:360deg goal:360deg"},
         {"target", "G"}});
  return f.all();
}

Pose Base() {
  const Pose& v = Wheel().pose;
  return Pose::FromXyzRpy(v.position.x() - 1.20, v.position.y(), 0, 0, 0, 0);
}

plan::PlanRequest Request(const std::string& steps, const Eigen::VectorXd& start) {
  plan::PlanRequest r;
  r.id = "rod";
  r.time_budget_s = 10;
  r.steps = plan::ParsePlanSteps(steps);
  r.start = start;
  return r;
}

constexpr const char* kGrasp = "Plan(to=G.pregrasp); Plan(along=G.approach, to=G.grasp)";
constexpr const char* kTurn =
    "Plan(along=A.initial_to_goal, to=A.goal); Plan(along=G.approach, to=G.pregrasp)";
constexpr std::uint32_t kSeed = 1;

// The first motion of `path` that collides with the rod alone, checked at the
// planner's 1 cm step bound; -1 if none does.
int FirstHit(const collision::CollisionChecker& rod, const std::vector<Eigen::VectorXd>& path) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (rod.MotionInCollision(path[i - 1], path[i], Base(), 0.01)) return static_cast<int>(i);
  }
  return -1;
}

TEST(PlannerObstacleTest, GoesAroundARodOnTheTurnsManifoldWhereContinuationCollides) {
  // The whole wheel plan without the rod, executed up to the grasp; then the
  // rod is in the world map and the turn is planned again from the grasp.
  Planner before(Chimp());
  before.SetWorld(world::BuildOctree(Valves()));
  before.SetBase(Base());
  before.SetSeed(kSeed);
  const plan::PlanResult whole = before.Plan(
      Request(std::string(kGrasp) + "; " + kTurn, Ready()), WheelFixtures(), Ready());
  ASSERT_TRUE(whole.ok()) << whole.reason;
  const Eigen::VectorXd grasp = whole.segments[1].waypoints.back();

  collision::CollisionChecker rod(Chimp());
  rod.SetWorld(world::BuildOctree(world::Scene::FromString(kRod, "rod.scene")));
  // The rod is clear of the way to the grasp, and in the way of the turn planned
  // without it.
  for (int k = 0; k < 2; ++k) EXPECT_EQ(FirstHit(rod, whole.segments[k].waypoints), -1) << k;
  EXPECT_GT(FirstHit(rod, whole.segments[2].waypoints), 0);

  const auto with_rod = world::BuildOctree(WithRod());
  PlannerOptions continuation_only;
  continuation_only.manifold_detours = false;
  Planner ablation(Chimp(), continuation_only);
  ablation.SetWorld(with_rod);
  ablation.SetBase(Base());
  ablation.SetSeed(kSeed);
  const plan::PlanResult blocked = ablation.Plan(Request(kTurn, grasp), WheelFixtures(), grasp);
  EXPECT_EQ(blocked.status, plan::PlanResult::Status::kUnreachable);
  EXPECT_EQ(blocked.reason,
            "step 1: moving along A.initial_to_goal collides at 24% of the way (arm_link_3 with "
            "world)");

  Planner planner(Chimp());
  planner.SetWorld(with_rod);
  planner.SetBase(Base());
  planner.SetSeed(kSeed);
  const plan::PlanResult around = planner.Plan(Request(kTurn, grasp), WheelFixtures(), grasp);
  ASSERT_TRUE(around.ok()) << around.reason;
  ASSERT_EQ(around.segments.size(), 2u);
  const std::vector<Eigen::VectorXd>& turn = around.segments[0].waypoints;
  EXPECT_LT((turn.front() - grasp).norm(), 1e-9);
  // Every motion of the plan clears the rod at the 1 cm step bound.
  for (const auto& seg : around.segments) EXPECT_EQ(FirstHit(rod, seg.waypoints), -1);
  // Every waypoint of the turn holds the rim where it was grasped: at the same
  // distance from the wheel's axis and the same depth along it, within the
  // manifold tolerance; a full turn ends where it started.
  const Pose& hub = Wheel().pose;
  const Eigen::Vector3d at_grasp = hub.Inverse() * test::TcpPose(grasp, Base()).position;
  for (const auto& q : turn) {
    const Eigen::Vector3d local = hub.Inverse() * test::TcpPose(q, Base()).position;
    EXPECT_NEAR(local.head<2>().norm(), at_grasp.head<2>().norm(), kManifoldTolerance);
    EXPECT_NEAR(local.z(), at_grasp.z(), kManifoldTolerance);
  }
  EXPECT_LT((test::TcpPose(turn.back(), Base()).position -
             test::TcpPose(turn.front(), Base()).position)
                .norm(),
            kManifoldTolerance);
  for (const auto& q : turn) EXPECT_TRUE(Chimp().WithinLimits(q, 1e-6));
}

// The benchmark's rod (wheel_rod), where the straight free motion from the ready
// posture to some of the wheel's pregrasps, planned before the rod was seen,
// sweeps the arm through it.
constexpr const char* kBenchRod =
    "cylinder rod pose=\"0.57 -0.05 1.17 0 0 0\" radius=0.015 length=0.1\n";

TEST(PlannerObstacleTest, AFreeMotionThatCrossesARodSeenLaterIsPlannedAgainToTheSameConfiguration) {
  const world::Scene rod_only = world::Scene::FromString(kBenchRod, "rod.scene");
  collision::CollisionChecker rod(Chimp());
  rod.SetWorld(world::BuildOctree(rod_only));
  // A wheel plan made without the rod whose way to the pregrasp crosses it.
  Planner before(Chimp());
  before.SetWorld(world::BuildOctree(Valves()));
  before.SetBase(Base());
  std::vector<Eigen::VectorXd> crossing;
  for (std::uint32_t seed = 1; seed <= 20 && crossing.empty(); ++seed) {
    before.SetSeed(seed);
    const plan::PlanResult whole = before.Plan(
        Request(std::string(kGrasp) + "; " + kTurn, Ready()), WheelFixtures(), Ready());
    ASSERT_TRUE(whole.ok()) << seed << ": " << whole.reason;
    if (FirstHit(rod, whole.segments[0].waypoints) > 0) crossing = whole.segments[0].waypoints;
  }
  ASSERT_FALSE(crossing.empty()) << "no way to the pregrasp crosses the rod in seeds 1-20";

  world::Scene with_rod = Valves();
  with_rod.objects.insert(with_rod.objects.end(), rod_only.objects.begin(), rod_only.objects.end());
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(with_rod));
  planner.SetBase(Base());
  planner.SetSeed(kSeed);
  const plan::PlanResult again = planner.PlanMotion(crossing.front(), crossing.back(), 5);
  ASSERT_TRUE(again.ok()) << again.reason;
  ASSERT_EQ(again.segments.size(), 1u);
  const plan::Segment& seg = again.segments[0];
  EXPECT_EQ(seg.controller, "joint");
  EXPECT_EQ(seg.constraint, "to=joints");
  ASSERT_GT(seg.waypoints.size(), 2u);  // not the straight line: it crosses the rod
  EXPECT_LT((seg.waypoints.front() - crossing.front()).norm(), 1e-12);
  EXPECT_LT((seg.waypoints.back() - crossing.back()).norm(), 1e-12);
  EXPECT_EQ(FirstHit(rod, seg.waypoints), -1);
  for (std::size_t i = 1; i < seg.waypoints.size(); ++i) {
    EXPECT_TRUE(planner.ValidMotion(seg.waypoints[i - 1], seg.waypoints[i])) << i;
    EXPECT_GT(seg.times[i], seg.times[i - 1]);
  }
}

TEST(PlannerObstacleTest, AFreeMotionToAConfigurationIsRefusedWithItsReason) {
  Planner planner(Chimp());
  planner.SetBase(Base());
  const plan::PlanResult no_world = planner.PlanMotion(Ready(), Home(), 1);
  EXPECT_EQ(no_world.status, plan::PlanResult::Status::kNoWorld);
  EXPECT_EQ(no_world.reason, "the planner has no world map: nothing to check collisions against");

  planner.SetWorld(world::BuildOctree(Valves()));
  const plan::PlanResult no_budget = planner.PlanMotion(Ready(), Home(), 0);
  EXPECT_EQ(no_budget.status, plan::PlanResult::Status::kInvalidRequest);
  EXPECT_EQ(no_budget.reason, "the time budget must be > 0 s (got 0.000)");

  const plan::PlanResult short_goal = planner.PlanMotion(Ready(), Eigen::VectorXd::Zero(3), 1);
  EXPECT_EQ(short_goal.status, plan::PlanResult::Status::kInvalidRequest);
  EXPECT_EQ(short_goal.reason, "the goal has 3 values; the robot has " +
                                   std::to_string(Chimp().num_variables()) + " joints");

  // A block where the gripper is at the goal.
  const Eigen::Vector3d at = test::TcpPose(Home(), Base()).position;
  world::Scene block = Valves();
  const world::Scene box = world::Scene::FromString(
      "box block pose=\"" + std::to_string(at.x()) + " " + std::to_string(at.y()) + " " +
          std::to_string(at.z()) + " 0 0 0\" size=\"0.1 0.1 0.1\"\n",
      "block.scene");
  block.objects.insert(block.objects.end(), box.objects.begin(), box.objects.end());
  planner.SetWorld(world::BuildOctree(block));
  const plan::PlanResult goal_hit = planner.PlanMotion(Ready(), Home(), 1);
  EXPECT_EQ(goal_hit.status, plan::PlanResult::Status::kUnreachable);
  EXPECT_EQ(goal_hit.reason.rfind("the goal configuration is in collision (", 0), 0u)
      << goal_hit.reason;
}

}  // namespace
}  // namespace jig::planning
