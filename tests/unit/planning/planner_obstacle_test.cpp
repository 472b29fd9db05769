// along= steps whose continuation runs into an obstacle: planned around it on
// the constraint manifold (PlannerOptions::manifold_detours), with the real
// OMPL, FCL and OctoMap.
#include <gtest/gtest.h>
#include <jig/core/fixture_store.h>
#include <jig/planning/planner.h>
#include <jig/world/scene.h>
#include <support/chimp.h>

#include <cmath>
#include <random>
#include <string>

namespace jig::planning {
namespace {

using test::Chimp;
using test::TcpPose;
const auto Columns = core::Pose::RotationFromAxes;

plan::PlanRequest Request(const std::string& steps, const Eigen::VectorXd& start,
                          double budget = 5) {
  plan::PlanRequest r;
  r.id = "t";
  r.time_budget_s = budget;
  r.steps = plan::ParsePlanSteps(steps);
  r.start = start;
  return r;
}

world::Scene With(world::Scene scene, const std::string& extra) {
  const world::Scene more = world::Scene::FromString(extra, "obstacle.scene");
  scene.objects.insert(scene.objects.end(), more.objects.begin(), more.objects.end());
  return scene;
}

// The arm folded in front of the chest, each joint moved by up to 0.3 rad.
Eigen::VectorXd Ready(std::uint32_t seed) {
  Eigen::VectorXd q = test::Home();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-0.3, 0.3);
  const double ready[7] = {0, -0.2, 0, 2.0, 0, 0.6, 0};
  for (int i = 0; i < 7; ++i) {
    q[Chimp().VariableIndex("arm_joint_" + std::to_string(i + 1))] = ready[i] + d(rng);
  }
  return Chimp().Clamp(q);
}

// The lever valve of the valves scene as the planning benchmark places it: a
// grasp near the lever's end, the Axis turning it 90 deg down.
struct Lever {
  core::FixtureMap fixtures;
  core::Pose valve;  // z: the rotation axis
  core::Pose base;
};

Lever LeverOfTheValvesScene(const world::Scene& scene) {
  const world::SceneObject& v = *scene.Find("lever_valve");
  test::FixtureBuilder f;
  f.Add("GraspCylinder", "G", core::FrameRef::World(),
        v.pose * core::Pose{Eigen::Vector3d(0.68 * v.Number("handle_length"), 0, 0),
                            Columns(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                    Eigen::Vector3d::UnitX())},
        {{"radius", "0.015"}, {"length", "0.12"}, {"pregrasp_offset", "0.12"}});
  f.Add("Axis", "A", core::FrameRef::World(), v.pose,
        {{"points", "0.1 0 0; 0 0.1 0; -0.1 0 0"},
         {"labels", "min:0 max:90deg goal:90deg"},
         {"target", "G"}});
  return {f.all(), v.pose,
          core::Pose::FromXyzRpy(v.pose.position.x() - 1.2, v.pose.position.y(), 0, 0, 0, 0)};
}

// A pipe along x beside the elbow: where the elbow passes in the natural way
// of the turn from the grasp below.
const char* kPipe = "cylinder pipe pose=\"0.30 -0.85 1.10 0 90deg 0\" radius=0.03 length=0.6\n";

TEST(PlannerObstacleTest, TurnsTheValveAroundAPipeOnTheManifold) {
  const world::Scene scene =
      world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene");
  const Lever lever = LeverOfTheValvesScene(scene);
  // The operator's grasp: the first one found (commit early), from which the
  // natural way of the turn takes the elbow into the pipe.
  const auto world = world::BuildOctree(With(scene, kPipe));
  const char* kTurn =
      "Plan(to=G.pregrasp); Plan(along=G.approach, to=G.grasp); "
      "Plan(along=A.initial_to_goal, to=A.goal)";
  PlannerOptions continuation_only;
  continuation_only.commit_early = true;
  continuation_only.manifold_detours = false;
  Planner straight(Chimp(), continuation_only);
  straight.SetWorld(world);
  straight.SetBase(lever.base);
  const plan::PlanResult blocked =
      straight.Plan(Request(kTurn, Ready(1)), lever.fixtures, Ready(1));
  EXPECT_EQ(blocked.status, plan::PlanResult::Status::kUnreachable);
  EXPECT_EQ(blocked.failed_step, 2);
  EXPECT_EQ(blocked.reason.rfind("step 3: moving along A.initial_to_goal collides at ", 0), 0u)
      << blocked.reason;
  EXPECT_NE(blocked.reason.find(" with world)"), std::string::npos) << blocked.reason;

  PlannerOptions options;
  options.commit_early = true;
  Planner planner(Chimp(), options);
  planner.SetWorld(world);
  planner.SetBase(lever.base);
  const plan::PlanResult r = planner.Plan(Request(kTurn, Ready(1)), lever.fixtures, Ready(1));
  ASSERT_TRUE(r.ok()) << plan::StatusName(r.status) << ": " << r.reason;
  ASSERT_EQ(r.segments.size(), 3u);
  const auto& turn = r.segments[2].waypoints;
  const Eigen::VectorXd held = turn.front();
  EXPECT_LT((held - r.segments[1].waypoints.back()).norm(), 1e-12);
  // Every waypoint holds the handle: the gripper on the circle about the axis,
  // turned with it, within the stated tolerance; every motion between two
  // waypoints passes the 1 cm sweep check.
  const Eigen::Vector3d axis = lever.valve.orientation * Eigen::Vector3d::UnitZ();
  const core::Pose first = TcpPose(held, lever.base);
  const Eigen::Vector3d r0 = first.position - lever.valve.position;
  const double along0 = r0.dot(axis);
  const Eigen::Vector3d radial0 = r0 - along0 * axis;
  double last_angle = 0;
  for (std::size_t i = 0; i < turn.size(); ++i) {
    const core::Pose tcp = TcpPose(turn[i], lever.base);
    const Eigen::Vector3d ri = tcp.position - lever.valve.position;
    const Eigen::Vector3d radial = ri - ri.dot(axis) * axis;
    const double angle = std::atan2(radial0.cross(radial).dot(axis), radial0.dot(radial));
    EXPECT_NEAR(ri.dot(axis), along0, 2 * kManifoldTolerance) << "waypoint " << i;
    EXPECT_NEAR(radial.norm(), radial0.norm(), 2 * kManifoldTolerance) << "waypoint " << i;
    const Eigen::Quaterniond turned(Eigen::AngleAxisd(angle, axis) * first.orientation);
    EXPECT_LT(tcp.orientation.angularDistance(turned), 3 * kManifoldTolerance) << "waypoint " << i;
    EXPECT_GT(angle, -1e-3) << "waypoint " << i;
    EXPECT_LT(angle, M_PI / 2 + 1e-3) << "waypoint " << i;
    EXPECT_TRUE(Chimp().WithinLimits(turn[i], 1e-6)) << "waypoint " << i;
    if (i > 0) EXPECT_TRUE(planner.ValidMotion(turn[i - 1], turn[i])) << "waypoint " << i;
    last_angle = angle;
  }
  EXPECT_NEAR(last_angle, M_PI / 2, 2e-3);
}

}  // namespace
}  // namespace jig::planning
