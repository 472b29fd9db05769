#include <gtest/gtest.h>
#include <jig/mission/report.h>
#include <jig/mission/setup.h>
#include <jig/mission/task_record.h>
#include <support/expect_throw_message.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace jig::mission {
namespace {

constexpr std::int64_t kS = 1000000000;
const std::string kConfig = std::string(JIG_SOURCE_DIR) + "/config";

double Seconds(const TaskFigures& f, Activity a) {
  return f.breakdown.seconds[static_cast<int>(a)];
}

ClientLine Result(const std::string& command, bool ok, const std::string& extra = "") {
  return ClientLine::Parse("{\"type\":\"result\",\"command\":\"" + command +
                           "\",\"ok\":" + (ok ? "true" : "false") + extra + "}");
}

TEST(ClientLineTest, ReadsResultsEventsAndText) {
  const ClientLine r = ClientLine::Parse(
      R"({"type":"result","command":"plan send","ok":true,"id":"ana-1","message":"sent\nmore",)"
      R"("nested":{"id":"not this","ok":false}})");
  EXPECT_EQ(r.type, ClientLine::Type::kResult);
  EXPECT_EQ(r.command, "plan send");
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.id, "ana-1");  // a nested key of the same name is not the result's
  EXPECT_EQ(r.message, "sent\nmore");
  EXPECT_EQ(r.error, "");

  const ClientLine failed = ClientLine::Parse(
      R"({"type":"result","command":"wait said","ok":false,"error":"nobody said \"caf\u00e9\""})");
  EXPECT_FALSE(failed.ok);
  EXPECT_EQ(failed.error, "nobody said \"caf\xc3\xa9\"");  // \u escapes decoded
  EXPECT_EQ(ClientLine::Parse(R"({"type":"result","command":"x","ok":false})").error, "failed");

  EXPECT_EQ(ClientLine::Parse(R"({"type":"event","event":"plan"})").type, ClientLine::Type::kEvent);
  for (const std::string text : {"jig: ana on domain 5", "{not json", "{\"ok\":true}", ""}) {
    const ClientLine t = ClientLine::Parse(text);
    EXPECT_EQ(t.type, ClientLine::Type::kText) << text;
    EXPECT_EQ(t.text, text);
  }
}

TEST(TaskRecordTest, AccountsFixturingLinkPlanningAndMotion) {
  TaskRecord record;
  // ana's first command ends at 1 s; her fixture command ran from then until 3 s.
  record.OnClientResult("ana", Result("say", true), 1 * kS);
  record.OnClientResult("ana", Result("fixture create", true), 3 * kS);
  // ben sends plan ben-1 at 3 s; it is planned in 1 s and seen at 5 s: 1 s of link.
  record.OnClientResult("ben", Result("plan send", true, R"(,"id":"ben-1")"), 3 * kS);
  plan::PlanResult plan;
  plan.id = "ben-1";
  plan.planning_time_s = 1;
  plan.status = plan::PlanResult::Status::kSuccess;
  record.OnPlan(plan, 5 * kS);
  // The execute command took 0.5 s to reach the robot, which moved from 6 s to 8 s.
  record.OnRobotEvent(
      {static_cast<std::int64_t>(5.5 * kS), 0, "command", "", "execute ben-1", 500});
  record.OnRobotEvent({6 * kS, 0, "segment_started", "ben-1/0", "", 0});
  record.OnRobotEvent({8 * kS, 0, "segment_ended", "ben-1/0", "", 0});
  // cat drives from 8 s until a mode change at 9 s.
  record.OnRobotEvent({8 * kS, 0, "motion_started", "", "drive", 0});
  record.OnRobotEvent({9 * kS, 0, "mode_changed", "", "teleop", 0});
  EXPECT_EQ(record.last_ns(), 9 * kS);

  const TaskFigures f = record.Figures(10 * kS);
  EXPECT_DOUBLE_EQ(f.breakdown.task_s, 9);  // from ana's fixture command at 1 s
  EXPECT_DOUBLE_EQ(Seconds(f, Activity::kFixturing), 2);
  EXPECT_DOUBLE_EQ(Seconds(f, Activity::kComms), 1.5);
  EXPECT_DOUBLE_EQ(Seconds(f, Activity::kPlanning), 1);
  EXPECT_DOUBLE_EQ(Seconds(f, Activity::kTrajExec), 2);
  EXPECT_DOUBLE_EQ(Seconds(f, Activity::kDriving), 1);
  EXPECT_DOUBLE_EQ(Seconds(f, Activity::kOther), 1.5);
  EXPECT_EQ(f.plans, 1);
  EXPECT_EQ(f.plans_failed, 0);
  EXPECT_EQ(f.segments, 1);
  EXPECT_DOUBLE_EQ(f.planning_share(), 1.0 / 9);
  EXPECT_DOUBLE_EQ(f.waiting_share(), 2.5 / 9);
  EXPECT_EQ(f.stop_reason, "");
  EXPECT_EQ(f.first_failure, "");
}

// A recording's editing activity is fixturing; the task starts when people are told to join.
TEST(TaskRecordTest, CountsRecordedFixturingFromTheTasksStart) {
  TaskRecord record;
  const std::int64_t s = 1000000000;
  record.OnTaskStart(10 * s);
  record.OnFixturing(12 * s, 15 * s);
  record.OnFixturing(20 * s, 20 * s);  // a version written at 20 s: the task went on until then
  const TaskFigures f = record.Figures(record.last_ns());
  EXPECT_DOUBLE_EQ(f.breakdown.task_s, 10);
  EXPECT_DOUBLE_EQ(f.breakdown.seconds[static_cast<int>(Activity::kFixturing)], 3);
  EXPECT_DOUBLE_EQ(f.breakdown.seconds[static_cast<int>(Activity::kOther)], 7);
}

TEST(TaskRecordTest, KeepsTheFirstFailureAndTheExecutorsFirstStop) {
  TaskRecord record;
  record.OnRobotEvent({1 * kS, 0, "segment_started", "ana-1/1", "", 0});
  record.OnRobotEvent({2 * kS, 0, "aborted", "ana-1/1", "the grasp missed", 0});
  record.OnRobotEvent({3 * kS, 0, "stopped", "", "estop", 0});
  record.OnClientResult("ben", Result("wait executed", false, R"(,"error":"ana-1 aborted")"),
                        3 * kS);
  record.OnClientResult("cat", Result("gripper close", false, R"(,"error":"estopped")"), 4 * kS);
  EXPECT_EQ(record.FirstFailure(), "operator ben: wait executed failed: ana-1 aborted");
  EXPECT_EQ(record.LastError("cat"), "estopped");
  EXPECT_EQ(record.LastError("dan"), "");
  const TaskFigures f = record.Figures(record.last_ns());
  EXPECT_EQ(f.stop_reason, "the grasp missed");
  EXPECT_EQ(f.segments, 0);  // aborted, not executed
  EXPECT_DOUBLE_EQ(Seconds(f, Activity::kTrajExec), 1);
}

TEST(ReportTest, DescribesWhatPeopleFollow) {
  EXPECT_EQ(DescribeClientLine("ana", ClientLine::Parse("hello")), "[ana] hello");
  EXPECT_EQ(DescribeClientLine("ana", ClientLine::Parse("")), "");
  EXPECT_EQ(DescribeClientLine("ana", Result("sleep", true)), "");
  EXPECT_EQ(DescribeClientLine("ana", Result("gripper close", true)), "[ana] gripper close");
  EXPECT_EQ(DescribeClientLine("ana", Result("plan send", true, R"(,"message":"sent\nsteps")")),
            "[ana] sent ...");
  EXPECT_EQ(DescribeClientLine("ben", Result("wait plan", false, R"(,"error":"timed out")")),
            "[ben] wait plan failed: timed out");
  EXPECT_EQ(DescribeRobotEvent({0, 12.34, "segment_ended", "ana-1/0", "ok", 0}),
            "[robot t=12.3] segment_ended ana-1/0: ok");
  EXPECT_EQ(DescribeRobotEvent({0, 1, "command", "", "execute", 1}), "");
  plan::PlanResult r;
  r.id = "ana-2";
  r.status = plan::PlanResult::Status::kSuccess;
  r.planning_time_s = 0.1234;
  r.segments.resize(2);
  r.segments[0].times = {0, 1.5};
  r.segments[1].times = {0, 2.25};
  EXPECT_EQ(DescribePlan(r),
            "[planner] ana-2: success, 2 segments, 3.8 s of motion, planned in 123.4 ms");
}

TEST(ReportTest, SummaryKeepsItsFieldNamesAndReportShowsTheBreakdown) {
  MissionOutcome o;
  o.scenario = "valve";
  o.operators = 3;
  o.speed = 20;
  o.sheet.subtasks = {{"lever valve turned 90 deg", 1, 1, "turned 89.4 deg (needs 85.0)"}};
  o.sheet.points = o.sheet.max_points = 1;
  o.figures.breakdown.task_s = 10;
  o.figures.breakdown.seconds[static_cast<int>(Activity::kTrajExec)] = 6;
  o.figures.breakdown.seconds[static_cast<int>(Activity::kPlanning)] = 1;
  o.figures.breakdown.seconds[static_cast<int>(Activity::kOther)] = 3;
  o.figures.planning_s = 1;
  o.figures.plans = 1;
  o.figures.segments = 4;
  const nlohmann::ordered_json j = SummaryJson(o);
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{
                      "scenario",       "points",        "max_points",    "task_s",
                      "planning_share", "planning_s",    "waiting_share", "operators",
                      "speed",          "plans",         "segments",      "interventions",
                      "time_limit_s",   "time_limit_reached", "stopped",  "stop",
                      "stop_reason",    "seconds",       "subtasks",      "recording",
                      "timeline",       "rtt_ms",        "rx_bytes",      "tx_bytes"}));
  EXPECT_EQ(j["time_limit_s"], 1800);
  EXPECT_EQ(j["time_limit_reached"], false);
  EXPECT_EQ(j["interventions"], 0);
  EXPECT_TRUE(j["recording"].is_null());
  EXPECT_TRUE(j["rtt_ms"].is_null()) << "no link figures measured";
  EXPECT_TRUE(j["rx_bytes"].is_null());
  EXPECT_TRUE(j["timeline"].is_null());
  EXPECT_EQ(j["planning_share"], 0.1);
  EXPECT_EQ(j["seconds"]["traj_exec"], 6);
  EXPECT_EQ(j["subtasks"][0]["detail"], "turned 89.4 deg (needs 85.0)");
  EXPECT_EQ(j["stopped"], false);

  const std::vector<std::string> lines = ReportLines(o);
  ASSERT_GE(lines.size(), 5u);
  EXPECT_EQ(lines[1], "== result: valve ==");
  EXPECT_EQ(lines[2], "  1/1  lever valve turned 90 deg: turned 89.4 deg (needs 85.0)");
  EXPECT_EQ(lines[3],
            "score 1 of 1 points in 10.0 s of wall-clock time at 20x real time (1 plan, 4 "
            "segments executed)");
  EXPECT_EQ(lines[5], "  traj_exec      6.00 s   60.0%");
  EXPECT_EQ(lines[12],
            "planning took 1000 ms in all: 10.00% of the task (CHIMP at the DRC Trials: "
            "7.5% to 23.7%)");
  EXPECT_EQ(SpeedText(1), "1.0");
  for (const auto& line : lines) EXPECT_EQ(line.rfind("link:", 0), std::string::npos) << line;

  o.link = {true, 2012.4, 12345, 67890, "jig-executor"};
  const nlohmann::ordered_json measured = SummaryJson(o);
  EXPECT_EQ(measured["rtt_ms"], 2012.4);
  EXPECT_EQ(measured["rx_bytes"], 12345);
  EXPECT_EQ(measured["tx_bytes"], 67890);
  const std::vector<std::string> with_link = ReportLines(o);
  EXPECT_NE(std::find(with_link.begin(), with_link.end(),
                      "link: round trip 2012 ms; 12345 B received and 67890 B sent by "
                      "jig-executor"),
            with_link.end());
}

TEST(MissionSetupTest, LoadsAScenarioWithItsModelErrorsAndRefusesUnknownOnes) {
  const MissionSetup setup =
      MissionSetup::Load("valve", kConfig, {{"lever_valve", core::Pose::Parse("0 0.05 0 0 0 0")}});
  EXPECT_EQ(setup.scenario.name, "valve");
  int lever_errors = 0;
  for (const auto& [object, pose] : setup.scenario.model_errors) {
    if (object == "lever_valve") {
      ++lever_errors;
      EXPECT_DOUBLE_EQ(pose.position.y(), 0.05);
    }
  }
  EXPECT_EQ(lever_errors, 1);
  EXPECT_THROW_MESSAGE(MissionSetup::Load("nope", kConfig, {}),
                       "no scenario 'nope' (known: bolts, debris, door, door_pull, door_spring, hose, valve, wall)");
  try {
    MissionSetup::Load("valve", kConfig, {{"nope", core::Pose::Identity()}});
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has no object 'nope'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jig::mission
