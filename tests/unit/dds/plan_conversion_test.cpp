#include <gtest/gtest.h>
#include <jig/dds/plan_request_conversion.h>
#include <jig/dds/plan_result_conversion.h>

namespace jig::dds {
namespace {

TEST(PlanConversionTest, RequestRoundTrip) {
  plan::PlanRequest r;
  r.id = "ana-3";
  r.operator_name = "ana";
  r.time_budget_s = 2.5;
  r.steps = plan::ParsePlanSteps("Plan(to=G.pregrasp); Plan(along=G.approach, to=G.grasp)");
  plan::PlanRequest back = FromMsg(ToMsg(r));
  EXPECT_EQ(back.id, "ana-3");
  EXPECT_FALSE(back.start.has_value());
  ASSERT_EQ(back.steps.size(), 2u);
  EXPECT_EQ(back.steps[1].ToString(), r.steps[1].ToString());
  r.start = Eigen::VectorXd::LinSpaced(9, 0, 1);
  back = FromMsg(ToMsg(r));
  ASSERT_TRUE(back.start.has_value());
  EXPECT_EQ(*back.start, *r.start);
}

TEST(PlanConversionTest, ResultRoundTrip) {
  plan::PlanResult r;
  r.id = "ana-3";
  r.status = plan::PlanResult::Status::kSuccess;
  r.variable_names = {"a", "b"};
  plan::Segment s;
  s.step = 0;
  s.controller = "workspace_force";
  s.tags = {{"Axis1", 1, 4, core::Pose::FromXyzRpy(1, 2, 3, 0.1, 0.2, 0.3)}};
  s.times = {0, 0.5};
  s.waypoints = {Eigen::Vector2d(0, 1), Eigen::Vector2d(2, 3)};
  r.segments = {s};
  plan::PlanResult back = FromMsg(ToMsg(r));
  ASSERT_EQ(back.segments.size(), 1u);
  EXPECT_EQ(back.segments[0].controller, "workspace_force");
  EXPECT_EQ(back.segments[0].tags[0].revision, 4u);
  EXPECT_TRUE(back.segments[0].tags[0].world_pose.IsApprox(s.tags[0].world_pose, 1e-12));
  EXPECT_EQ(back.segments[0].waypoints[1], Eigen::VectorXd(Eigen::Vector2d(2, 3)));
  idl::PlanResultMsg bad = ToMsg(r);
  bad.segments()[0].positions().pop_back();
  EXPECT_THROW(FromMsg(bad), std::invalid_argument);
  bad = ToMsg(r);
  bad.status("fine");
  EXPECT_THROW(FromMsg(bad), std::invalid_argument);
}

}  // namespace
}  // namespace jig::dds
