// The DRC tasks end to end, as `scripts/demo SCENARIO --fast` runs them: the
// world service, the planner, the executor with the simulated robot (and the
// scenario's model error) and three operator clients, all separate processes,
// judged against the simulator's truth.
#include <gtest/gtest.h>
#include <jig/recorder/recording.h>
#include <jig/recorder/timeline_analysis.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "harness.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

struct Mission {
  std::optional<int> status;
  std::string log;
  Json summary;  // the last JSON line
  std::string recording;
};

Mission RunMission(const std::string& name, const std::vector<std::string>& extra = {}) {
  // Two tests run the valve scenario, maybe at once: each has its own folder.
  const std::string dir = TestDir("mission_" + name + "_" + std::to_string(TestDomain()));
  std::vector<std::string> args = {
      Bin("jig-mission"),           name,     "--fast",      "--json",    "--domain",
      std::to_string(TestDomain()), "--keep", dir + "/logs", "--timeout", "300"};
  args.insert(args.end(), extra.begin(), extra.end());
  if (std::find(extra.begin(), extra.end(), "--no-record") == extra.end()) {
    args.insert(args.end(), {"--record", dir + "/run.db"});
  }
  Process p(args, dir + "/mission.log");
  Mission m;
  m.recording = dir + "/run.db";
  m.status = p.Wait(330s);
  m.log = ReadFile(dir + "/mission.log");
  const std::vector<Json> json = JsonLines(dir + "/mission.log");
  if (!json.empty()) m.summary = json.back();
  return m;
}

// The run is recorded by default: the summary names the file, which holds the
// run's fixtures, plans, commands and the robot's status from start to end.
void ExpectRecordedRun(const Mission& m) {
  ASSERT_EQ(m.summary["recording"], m.recording) << m.log;
  EXPECT_NE(m.log.find("the run's recording: " + m.recording), std::string::npos) << m.log;
  const recorder::RecordingReader recording(m.recording);
  const auto& topics = recording.summary().topics;
  for (const char* topic :
       {"jig/fixtures", "jig/plan_requests", "jig/plan_results", "jig/executor_commands",
        "jig/executor_status", "jig/robot_state", "jig/world_map"}) {
    EXPECT_GT(topics.count(topic) ? topics.at(topic) : 0, 0) << topic;
  }
  EXPECT_EQ(recording.summary().domain, TestDomain());
  // The timeline picture beside it shows what the run did.
  const std::string png = m.recording.substr(0, m.recording.size() - 3) + ".png";
  EXPECT_EQ(m.summary["timeline"], png) << m.log;
  EXPECT_NE(m.log.find("the run's timeline: " + png), std::string::npos) << m.log;
  EXPECT_TRUE(std::filesystem::exists(png));
  const recorder::RunAnalysis run = recorder::AnalyzeRecording(recording);
  EXPECT_FALSE(run.timeline.fixtures.empty());
  EXPECT_EQ(run.plans, m.summary["plans"].get<int>());
  EXPECT_GE(run.segments, m.summary["segments"].get<int>());
  EXPECT_EQ(run.undecoded, 0);
  EXPECT_GT(recording.summary().duration_ns,
            static_cast<std::int64_t>(m.summary["task_s"].get<double>() * 1e9));
}

void ExpectFullPoints(const std::string& scenario, const std::vector<std::string>& extra = {}) {
  const Mission m = RunMission(scenario, extra);
  ASSERT_TRUE(m.status.has_value()) << m.log;
  ASSERT_TRUE(m.summary.is_object()) << m.log;
  EXPECT_EQ(m.summary["scenario"], scenario);
  EXPECT_EQ(m.summary["stopped"], false) << m.log;
  EXPECT_GT(m.summary["max_points"].get<int>(), 0);
  EXPECT_EQ(m.summary["points"], m.summary["max_points"]) << m.log;
  EXPECT_GT(m.summary["task_s"].get<double>(), 0.0);
  EXPECT_GT(m.summary["planning_share"].get<double>(), 0.0);
  EXPECT_EQ(*m.status, 0) << m.log;
  ExpectRecordedRun(m);
}

// Four operators: dan annotates the small wheel while ana did the others.
TEST(MissionTest, ValveScenarioScoresFullPoints) {
  ExpectFullPoints("valve", {"--operators", "4"});
}
TEST(MissionTest, DoorScenarioScoresFullPoints) { ExpectFullPoints("door"); }
TEST(MissionTest, DebrisScenarioScoresFullPoints) { ExpectFullPoints("debris"); }
TEST(MissionTest, WallScenarioScoresFullPoints) { ExpectFullPoints("wall"); }

// The lever's true handle 5 cm from where its fixture says: beyond what the
// grasp and the force controller absorb. The executor refuses the turn, and
// the run stops with its reason instead of scoring.
TEST(MissionTest, TooLargeModelErrorStopsWithTheExecutorsReason) {
  const Mission m = RunMission(
      "valve", {"--model-error", "lever_valve=0 0.05 0 0 0 0", "--operators", "2", "--no-record"});
  ASSERT_TRUE(m.status.has_value()) << m.log;
  EXPECT_EQ(*m.status, 1) << m.log;
  ASSERT_TRUE(m.summary.is_object()) << m.log;
  EXPECT_EQ(m.summary["stopped"], true) << m.log;
  EXPECT_EQ(m.summary["stop_reason"],
            "the gripper holds nothing for this closed-chain segment (fixture 'LeverValve'): the "
            "grasp missed, the "
            "object is not where its fixture says")
      << m.log;
  EXPECT_NE(m.log.find("the executor's reason: the gripper holds nothing"), std::string::npos)
      << m.log;
  // Nothing turned: the stop came before the valve moved, and the operators
  // were stopped before going on to the next valve.
  EXPECT_NE(m.log.find("0/1  lever valve turned 90 deg: turned 0.0 deg"), std::string::npos)
      << m.log;
  EXPECT_EQ(m.log.find("ben-2"), std::string::npos) << m.log;
  // --no-record: no recording, and the summary says so.
  EXPECT_TRUE(m.summary["recording"].is_null()) << m.log;
  EXPECT_TRUE(m.summary["timeline"].is_null()) << m.log;
  EXPECT_FALSE(std::filesystem::exists(m.recording));
  EXPECT_EQ(m.log.find("recording the run"), std::string::npos) << m.log;
  EXPECT_EQ(m.log.find("the run's recording"), std::string::npos) << m.log;
}

}  // namespace
}  // namespace jig::testing
