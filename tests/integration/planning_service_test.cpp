// The planning service over real processes: jig-world publishes the valves
// scene, jig-planner answers, two operators' clients send and watch plans.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <string>

#include "harness.h"
#include "readiness.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

TEST(IntegrationTest, PlanningServiceAnswersEveryOperatorWithTaggedSegments) {
  const std::string dir = TestDir("planning_service");
  const std::string domain = std::to_string(TestDomain());
  Process world({Bin("jig-world"), "--domain", domain, "--scene",
                 std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene", "--no-watch"},
                dir + "/world.log");
  // The robot has driven up to the lever valve.
  Process planner({Bin("jig-planner"), "--domain", domain, "--base", "0 -0.55 0 0 0 0"},
                  dir + "/planner.log");
  {
    Readiness ready;
    ASSERT_TRUE(ready.WaitForWorld("valves", 20s)) << ready.missing() << ReadFile(world.log());
    ASSERT_TRUE(ready.WaitForPlanner(20s)) << ready.missing() << ReadFile(planner.log());
  }

  // ana fixtures the lever valve and asks for the valve turn; ben watches.
  Process ana = StartClient(
      dir, "ana",
      "fixture create GraspCylinder LeverHandle radius=0.015 length=0.2 pregrasp_offset=0.12 "
      "pose=\"1.10 -0.67 1.00 0 0 0.7071067811865475 0.7071067811865476\"\n"
      "fixture create Axis LeverValve target=LeverHandle points=\"0 0.1 0; 0 0 0.1; 0 -0.1 0\" "
      "labels=\"min:0 max:90deg goal:90deg\" pose=\"1.10 -0.55 1.00 0 0 0\"\n"
      "wizard valve LeverHandle LeverValve\n"
      "plan send budget=10\n"
      "wait plan timeout=60\n"
      "plan show ana-1\n"
      "plan Plan(to=Nope.grasp)\n"
      "wait plan timeout=60\n");
  Process ben =
      StartClient(dir, "ben", "wait plan ana-1 timeout=60\nwait plan ana-2 timeout=60\nplans\n");
  ASSERT_TRUE(ana.Wait(90s).has_value());
  ASSERT_TRUE(ben.Wait(90s).has_value());
  const std::string alog = dir + "/ana.log";
  const std::string blog = dir + "/ben.log";

  auto wizard = Results(alog, "wizard");
  ASSERT_EQ(wizard.size(), 1u) << ReadFile(alog);
  const auto steps = wizard[0]["steps"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(steps.begin(), steps.end(),
                      "Plan(along=LeverValve.initial_to_goal, to=LeverValve.goal)"),
            steps.end())
      << wizard[0];

  auto show = Results(alog, "plan show");
  ASSERT_EQ(show.size(), 1u) << ReadFile(alog) << ReadFile(dir + "/planner.log");
  const Json& plan = show[0]["plan"];
  EXPECT_EQ(plan["status"], "success") << plan;
  EXPECT_EQ(plan["segments"], 4) << plan;
  // The turn: along the valve's arc, force-controlled, tagged with both fixtures.
  const Json turn_tags = Json::array(
      {{{"name", "LeverValve"}, {"revision", 1}}, {{"name", "LeverHandle"}, {"revision", 1}}});
  bool turn = false, final_pose = false;
  for (const auto& seg : plan["segment_list"]) {
    turn = turn || (seg["constraint"] == "along=LeverValve.initial_to_goal to=LeverValve.goal" &&
                    seg["controller"] == "workspace_force" && seg["tags"] == turn_tags);
    final_pose = final_pose || seg.contains("final_pose");
  }
  EXPECT_TRUE(turn) << plan;
  EXPECT_TRUE(final_pose) << plan;

  // A request naming a missing fixture is answered with the reason.
  auto waits = Results(alog, "wait plan");
  ASSERT_EQ(waits.size(), 2u);
  EXPECT_EQ(Field(waits[1], "ok"), "false");
  EXPECT_EQ(Field(waits[1], "error"),
            "plan ana-2 unknown_fixture: step 1: no fixture named 'Nope'");
  EXPECT_EQ(*ana.Wait(0s), 1);  // the script had a failing command

  // Every operator sees every plan.
  auto plans = Results(blog, "plans");
  ASSERT_EQ(plans.size(), 1u) << ReadFile(blog);
  bool ana1 = false;
  for (const auto& p : plans[0]["plans"]) {
    ana1 = ana1 || (p["id"] == "ana-1" && p["operator"] == "ana" && p["status"] == "success" &&
                    p["segments"] == 4);
  }
  EXPECT_TRUE(ana1) << plans[0];
  const std::vector<std::string> ids = Names(plans[0], "plans", "id");
  EXPECT_NE(std::find(ids.begin(), ids.end(), "ana-2"), ids.end()) << plans[0];

  planner.Signal(SIGTERM);
  world.Signal(SIGTERM);
  EXPECT_EQ(planner.Wait(10s), 0);
  EXPECT_EQ(world.Wait(10s), 0);
}

}  // namespace
}  // namespace jig::testing
