#include <gtest/gtest.h>
#include <jig/core/fixture_store.h>
#include <jig/plan/lever_valve.h>
#include <jig/plan/wizards.h>
#include <support/expect_throw_message.h>

namespace jig::plan {
namespace {

std::string Text(const std::vector<PlanStep>& steps) {
  std::string text;
  for (const PlanStep& s : steps) text += (text.empty() ? "" : "; ") + s.ToString();
  return text;
}

// The fixtures of the wall task: a triangle to cut and the approach into it, a drop box.
core::FixtureMap WallFixtures(const std::string& closed = "1") {
  core::FixtureStore store;
  const core::Author ana{"ana", 1};
  const auto create = [&](const std::string& kind, const std::string& name,
                          const std::map<std::string, std::string>& params) {
    store.Apply(
        store.PrepareCreate(ana, kind, name, core::FrameRef::World(), core::Pose{}, params));
  };
  create("PlanarPath", "Tri", {{"points", "0 0 0; 0.2 0 0; 0.1 0.2 0"}, {"closed", closed}});
  create("Vector", "Approach", {});
  create("GraspCylinder", "Drill", {});
  create("Box", "Bin", {});
  return store.all();
}

TEST(WizardsTest, TurnsAValveAsThePaperDoes) {
  EXPECT_EQ(Text(TurnSteps("Handle", "Valve", LeverValveStore().all())),
            "Plan(to=Handle.pregrasp); Plan(along=Handle.approach, to=Handle.grasp); "
            "Plan(along=Valve.initial_to_goal, to=Valve.goal); "
            "Plan(along=Handle.approach, to=Handle.pregrasp)");
  EXPECT_EQ(Text(LeverValveSteps()), Text(TurnSteps("Handle", "Valve", {})));
}

TEST(WizardsTest, OpensADoorByItsHandleThenItsHinge) {
  core::FixtureMap door = LeverValveStore().all();
  EXPECT_EQ(Text(HingeSteps("Handle", "Valve", "Hinge", door)),
            "Plan(to=Handle.pregrasp); Plan(along=Handle.approach, to=Handle.grasp); "
            "Plan(along=Valve.initial_to_goal, to=Valve.goal); "
            "Plan(along=Hinge.initial_to_goal, to=Hinge.goal); "
            "Plan(along=Handle.approach, to=Handle.pregrasp)");
  EXPECT_THROW_MESSAGE(HingeSteps("Handle", "Valve", "Valve", door),
                       "LATCH and HINGE are both 'Valve' (the handle's axis and the door's are "
                       "two fixtures)");
  EXPECT_THROW_MESSAGE(HingeSteps("Handle", "Valve", "Handle", door),
                       "HINGE 'Handle' is a GraspCylinder, which turns nothing (kinds that turn: "
                       "Axis)");
  EXPECT_THROW_MESSAGE(HingeSteps("Handle", "Handle", "Valve", door),
                       "LATCH 'Handle' is a GraspCylinder, which turns nothing (kinds that turn: "
                       "Axis)");
}

TEST(WizardsTest, LeavesFixturesItHasNotSeenToThePlanner) {
  EXPECT_EQ(TurnSteps("G", "A", {}).size(), 4u);
  EXPECT_EQ(
      Text(PickSteps("G", "V", "", {})),
      "Plan(to=G.pregrasp); Plan(along=G.approach, to=G.grasp); Plan(along=V.along, to=V.end)");
}

TEST(WizardsTest, PicksAndPlaces) {
  EXPECT_EQ(Text(PickSteps("Drill", "Approach", "Bin", WallFixtures())),
            "Plan(to=Drill.pregrasp); Plan(along=Drill.approach, to=Drill.grasp); "
            "Plan(along=Approach.along, to=Approach.end); Plan(to=Bin.inside)");
}

TEST(WizardsTest, PlacesAloneWithThePicksPlaceStep) {
  EXPECT_EQ(Text(PlaceSteps("Bin", WallFixtures())), "Plan(to=Bin.inside)");
  EXPECT_THROW_MESSAGE(PlaceSteps("Tri", WallFixtures()),
                       "DROP 'Tri' (a PlanarPath) has no constraint 'inside' (it has: start, "
                       "segment0, segment1, segment2, vertex0, vertex1, vertex2, end)");
}

TEST(WizardsTest, CutsEveryEdgeOfAClosedPathAndBackOut) {
  EXPECT_EQ(Text(CutSteps("Tri", "Approach", WallFixtures())),
            "Plan(to=Tri.start); Plan(along=Approach.along, to=Approach.end); "
            "Plan(along=Tri.segment0, to=Tri.vertex1); Plan(along=Tri.segment1, to=Tri.vertex2); "
            "Plan(along=Tri.segment2, to=Tri.vertex0); "
            "Plan(along=Approach.along, to=Approach.start)");
}

TEST(WizardsTest, CutsAnOpenPathToItsLastVertex) {
  EXPECT_EQ(Text(CutSteps("Tri", "Approach", WallFixtures("0"))),
            "Plan(to=Tri.start); Plan(along=Approach.along, to=Approach.end); "
            "Plan(along=Tri.segment0, to=Tri.vertex1); Plan(along=Tri.segment1, to=Tri.vertex2); "
            "Plan(along=Approach.along, to=Approach.start)");
}

TEST(WizardsTest, RefusesFixturesOfTheWrongKind) {
  const core::FixtureMap wall = WallFixtures();
  EXPECT_THROW_MESSAGE(TurnSteps("Bin", "Approach", wall),
                       "GRASP 'Bin' is a Box, which a gripper cannot hold (graspable: "
                       "GraspCylinder)");
  EXPECT_THROW_MESSAGE(TurnSteps("Drill", "Approach", wall),
                       "AXIS 'Approach' is a Vector, which turns nothing (kinds that turn: Axis)");
  EXPECT_THROW_MESSAGE(PickSteps("Drill", "Bin", "", wall),
                       "LIFT 'Bin' (a Box) has no constraint 'along' (it has: inside)");
  EXPECT_THROW_MESSAGE(PickSteps("Drill", "Approach", "Tri", wall),
                       "DROP 'Tri' (a PlanarPath) has no constraint 'inside' (it has: start, "
                       "segment0, segment1, segment2, vertex0, vertex1, vertex2, end)");
  EXPECT_THROW_MESSAGE(CutSteps("Approach", "Approach", wall),
                       "PATH 'Approach' (a Vector) has no constraint 'segment0' (it has: start, "
                       "along, end)");
  EXPECT_THROW_MESSAGE(CutSteps("Tri", "Bin", wall),
                       "APPROACH 'Bin' (a Box) has no constraint 'start' (it has: inside)");
}

TEST(WizardsTest, ACutNeedsThePathsVertices) {
  EXPECT_THROW_MESSAGE(CutSteps("Tri", "Approach", {}),
                       "no fixture named 'Tri' (a cut needs the PATH's vertices)");
  core::FixtureMap deleted = WallFixtures();
  deleted.at("Tri").deleted = true;
  EXPECT_THROW_MESSAGE(CutSteps("Tri", "Approach", deleted),
                       "no fixture named 'Tri' (a cut needs the PATH's vertices)");
}

}  // namespace
}  // namespace jig::plan
