#include <gtest/gtest.h>
#include <jig/core/fixture_store.h>
#include <jig/planning/planner.h>
#include <jig/world/scene.h>
#include <support/chimp.h>

namespace jig::planning {
namespace {

using core::Pose;
using test::Chimp;
using test::Ready;

const world::Scene& Valves() {
  static const world::Scene scene =
      world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene");
  return scene;
}

// The scene's lever valve as the benchmark models it: a GraspCylinder near the
// lever's end, the gripper coming from the robot's side, and the Axis that
// turns it 90 degrees down.
core::FixtureMap LeverFixtures() {
  const world::SceneObject& v = *Valves().Find("lever_valve");
  test::FixtureBuilder f;
  f.Add("GraspCylinder", "G", core::FrameRef::World(),
        v.pose * Pose{Eigen::Vector3d(0.68 * v.Number("handle_length"), 0, 0),
                      Pose::RotationFromAxes(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                             Eigen::Vector3d::UnitX())},
        {{"radius", "0.015"}, {"length", "0.12"}, {"pregrasp_offset", "0.12"}});
  f.Add("Axis", "A", core::FrameRef::World(), v.pose,
        {{"points", "0.1 0 0; 0 0.1 0; -0.1 0 0"},
         {"labels", "min:0 max:90deg goal:90deg"},
         {"target", "G"}});
  return f.all();
}

Pose Base() {
  const Pose& v = Valves().Find("lever_valve")->pose;
  return Pose::FromXyzRpy(v.position.x() - 1.20, v.position.y(), 0, 0, 0, 0);
}

plan::PlanRequest Request(const std::string& steps, const Eigen::VectorXd& start) {
  plan::PlanRequest r;
  r.id = "pipe";
  r.time_budget_s = 5;
  r.steps = plan::ParsePlanSteps(steps);
  r.start = start;
  return r;
}

constexpr const char* kTurn =
    "Plan(along=A.initial_to_goal, to=A.goal); Plan(along=G.approach, to=G.pregrasp)";

struct Grasped {
  Eigen::VectorXd q;                  // the gripper at G.grasp
  std::vector<Eigen::VectorXd> turn;  // the turn that plan went on with
};

// The whole valve plan, executed up to the grasp.
Grasped Grasp() {
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(Valves()));
  planner.SetBase(Base());
  const plan::PlanResult r = planner.Plan(
      Request("Plan(to=G.pregrasp); Plan(along=G.approach, to=G.grasp); " + std::string(kTurn),
              Ready()),
      LeverFixtures(), Ready());
  EXPECT_TRUE(r.ok()) << r.reason;
  if (!r.ok()) return {};
  return {r.segments[1].waypoints.back(), r.segments[2].waypoints};
}

TEST(PlannerHeldTest, AGripperAtAGraspHoldsItFromTheStart) {
  // Without the grasp known as held, the start would collide with the handle's voxels.
  const Grasped grasped = Grasp();
  ASSERT_FALSE(grasped.turn.empty());
  Planner planner(Chimp());
  planner.SetWorld(world::BuildOctree(Valves()));
  planner.SetBase(Base());
  EXPECT_FALSE(planner.Valid(grasped.q));
  const plan::PlanResult r = planner.Plan(Request(kTurn, grasped.q), LeverFixtures(), grasped.q);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT((r.segments.front().waypoints.front() - grasped.q).norm(), 1e-9);
  // Elsewhere the same posture is still refused: nothing is held there.
  core::FixtureMap moved = LeverFixtures();
  moved.at("G").pose.position.z() += 0.3;
  const plan::PlanResult far = planner.Plan(Request(kTurn, grasped.q), moved, grasped.q);
  EXPECT_EQ(far.status, plan::PlanResult::Status::kStartInCollision);
  EXPECT_EQ(far.reason, "the start configuration is in collision (gripper_finger_left with world)");
}

}  // namespace
}  // namespace jig::planning
