#include <gtest/gtest.h>
#include <jig/plan/plan_request.h>
#include <support/expect_throw_message.h>

#include <functional>

namespace jig::plan {
namespace {

using ::jig::test::ErrorOf;

TEST(PlanRequestTest, ParsesThePapersValveRequest) {
  const auto steps = ParsePlanSteps(
      "Plan(to=GraspCylinder1.pregrasp)\n"
      "Plan(along=GraspCylinder1.approach, to=GraspCylinder1.grasp)\n"
      "# the turn\n"
      "Plan(along=Axis1.initial_to_goal, to=Axis1.goal)\n"
      "Plan(along=GraspCylinder1.approach, to=GraspCylinder1.pregrasp)\n");
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_TRUE(steps[0].along.empty());
  EXPECT_EQ(steps[0].to.ToString(), "GraspCylinder1.pregrasp");
  EXPECT_EQ(steps[2].along.ToString(), "Axis1.initial_to_goal");
  EXPECT_EQ(steps[2].to.ToString(), "Axis1.goal");
  EXPECT_EQ(steps[1].ToString(), "Plan(along=GraspCylinder1.approach, to=GraspCylinder1.grasp)");
}

TEST(PlanRequestTest, AcceptsSemicolonsAndAnyKeyOrder) {
  const auto steps = ParsePlanSteps("Plan(to=G.pregrasp); Plan(to=G.grasp ,along=G.approach)");
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[1].along.ToString(), "G.approach");
}

TEST(PlanRequestTest, RefusesMalformedSteps) {
  EXPECT_EQ(ErrorOf([] { ParsePlanSteps(""); }),
            "a plan request needs at least one Plan(...) step");
  EXPECT_EQ(ErrorOf([] { ParsePlanSteps("Move(to=G.grasp)"); }),
            "bad plan step 'Move(to=G.grasp)': expected Plan(to=Fixture.constraint) or "
            "Plan(along=Fixture.constraint, to=Fixture.constraint)");
  EXPECT_EQ(ErrorOf([] { ParsePlanSteps("Plan(along=G.approach)"); }),
            "bad plan step 'Plan(along=G.approach)': a step needs to=Fixture.constraint");
  EXPECT_EQ(ErrorOf([] { ParsePlanSteps("Plan(to=G)"); }),
            "bad plan step 'Plan(to=G)': 'G' is not Fixture.constraint");
  EXPECT_EQ(ErrorOf([] { ParsePlanSteps("Plan(via=G.a, to=G.b)"); }),
            "bad plan step 'Plan(via=G.a, to=G.b)': unknown key 'via' (use to= and along=)");
  EXPECT_EQ(ErrorOf([] { ParsePlanSteps("Plan(to=G.a, to=G.b)"); }),
            "bad plan step 'Plan(to=G.a, to=G.b)': to= is given twice");
}

}  // namespace
}  // namespace jig::plan
