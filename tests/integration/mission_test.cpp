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

Mission ExpectFullPoints(const std::string& scenario, const std::vector<std::string>& extra = {}) {
  const Mission m = RunMission(scenario, extra);
  if (!m.status.has_value() || !m.summary.is_object()) {
    ADD_FAILURE() << "no summary: " << m.log;
    return m;
  }
  EXPECT_EQ(m.summary["scenario"], scenario);
  EXPECT_EQ(m.summary["stopped"], false) << m.log;
  EXPECT_GT(m.summary["max_points"].get<int>(), 0);
  EXPECT_EQ(m.summary["points"], m.summary["max_points"]) << m.log;
  EXPECT_GT(m.summary["task_s"].get<double>(), 0.0);
  EXPECT_GT(m.summary["planning_share"].get<double>(), 0.0);
  EXPECT_EQ(*m.status, 0) << m.log;
  ExpectRecordedRun(m);
  return m;
}

// The next valve's fixtures (the names the valve playbook gives them), the
// first of which must exist before the current valve's execution ends.
struct NextFixtures {
  const char* name;
  int last_segment;  // index of the current valve's last segment (4 per valve)
};

// Each next valve's fixtures exist before the start of the current valve's
// last segment (the retreat after its turn), as the paper's pipelining has it.
void ExpectValvePipelined(const Mission& m) {
  if (!std::filesystem::exists(m.recording)) return;
  const recorder::RunAnalysis run =
      recorder::AnalyzeRecording(recorder::RecordingReader(m.recording));
  const auto& starts = run.timeline.segment_starts_s;
  ASSERT_GE(starts.size(), 12u) << "three valves, four segments each";
  for (const NextFixtures next : {NextFixtures{"LargeRim", 3}, NextFixtures{"SmallRim", 7}}) {
    const auto f =
        std::find_if(run.timeline.fixtures.begin(), run.timeline.fixtures.end(),
                     [&](const pictures::FixtureLifetime& l) { return l.name == next.name; });
    ASSERT_NE(f, run.timeline.fixtures.end()) << next.name;
    const double end = starts[next.last_segment];
    EXPECT_LT(f->life.begin_s, end) << next.name << " made at " << f->life.begin_s
                                    << " s, the previous valve's last segment at " << end << " s";
  }
}

// The pid of the process whose command line starts with `program` and holds `arg`, or -1.
int FindProcess(const std::string& program, const std::string& arg) {
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string pid = entry.path().filename();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = ReadFile(entry.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    const auto slash = cmdline.rfind('/', cmdline.find(' '));
    const std::string tail = slash == std::string::npos ? cmdline : cmdline.substr(slash + 1);
    if (tail.rfind(program + " ", 0) == 0 &&
        (" " + tail).find(" " + arg + " ") != std::string::npos) {
      return std::stoi(pid);
    }
  }
  return -1;
}

// Debian's Fast DDS 2.9 aborts now and then on an assertion in its participant discovery:
// a planner that dies that way is started again and the task still ends with full points.
TEST(MissionTest, APlannerThatAbortsIsStartedAgainAndTheTaskEndsWithFullPoints) {
  const std::string dir = TestDir("mission_abort_" + std::to_string(TestDomain()));
  const std::string d = std::to_string(TestDomain());
  Process mission({Bin("jig-mission"), "hose", "--fast", "--json", "--domain", d, "--keep",
                   dir + "/logs", "--no-record", "--timeout", "300"},
                  dir + "/mission.log");
  ASSERT_TRUE(WaitForText(dir + "/mission.log", " plays ", 90s)) << ReadFile(dir + "/mission.log");
  const int planner = FindProcess("jig-planner", d);
  ASSERT_GT(planner, 0) << "no jig-planner on domain " << d;
  ASSERT_EQ(kill(planner, SIGABRT), 0);
  ASSERT_TRUE(mission.Wait(330s).has_value()) << ReadFile(dir + "/mission.log");
  const std::string log = ReadFile(dir + "/mission.log");
  EXPECT_NE(log.find("[mission] jig-planner died (status 134); starting it again"),
            std::string::npos)
      << log;
  const std::vector<Json> json = JsonLines(dir + "/mission.log");
  ASSERT_FALSE(json.empty()) << log;
  EXPECT_EQ(json.back()["stopped"], false) << log;
  EXPECT_EQ(json.back()["points"], json.back()["max_points"]) << log;
  EXPECT_EQ(mission.Wait(0s), 0) << log;
}

// Four operators: dan annotates the small wheel while ana did the others.
TEST(MissionTest, ValveScenarioScoresFullPoints) {
  ExpectValvePipelined(ExpectFullPoints("valve", {"--operators", "4"}));
}

// The playbook was tuned on the scenario's model error; the same playbook with
// each true valve displaced the other way (and more) still earns every point:
// the fixtures and the force controller absorb it, not the script.
TEST(MissionTest, ValveScenarioScoresFullPointsWithAnotherModelError) {
  const Mission m =
      ExpectFullPoints("valve", {"--model-error", "lever_valve=-0.007 0.005 -0.004 0 0 -2deg",
                                 "--model-error", "large_wheel=-0.006 -0.004 0.005 0 0 1deg",
                                 "--model-error", "small_wheel=0.005 -0.005 -0.004 -1deg 0 0"});
  // The scenario's own lever error is 0.8 cm: this run had the replacement.
  EXPECT_NE(m.log.find("model error: the true lever_valve is off by 0.9 cm / 2.0 deg"),
            std::string::npos)
      << m.log;
}
TEST(MissionTest, DoorScenarioScoresFullPoints) { ExpectFullPoints("door"); }

// The push door's playbook (the hinge wizard, then the base driving through)
// with the true door displaced the other way from the scenario's error.
TEST(MissionTest, DoorScenarioScoresFullPointsWithAnotherModelError) {
  const Mission m = ExpectFullPoints("door", {"--model-error", "door=-0.006 0.005 0 0 0 -1deg"});
  EXPECT_NE(m.log.find("model error: the true door is off by 0.8 cm / 1.0 deg"), std::string::npos)
      << m.log;
}
// The pull door: the hinge wizard pulls it 40 deg open, the hand goes round the
// leaf's free edge and a planned push on its far face swings it open, and the
// base drives through past the edge (with the scenario's model error).
TEST(MissionTest, DoorPullScenarioScoresFullPoints) {
  const Mission m = ExpectFullPoints("door_pull");
  EXPECT_EQ(m.summary["max_points"], 1) << m.log;
  EXPECT_NE(m.log.find("model error: the true door is off by 0.6 cm / 1.5 deg"), std::string::npos)
      << m.log;
  EXPECT_NE(m.log.find("1/1  pull door opened and driven through: drove through 'door' with it open"),
            std::string::npos)
      << m.log;
}
// The spring door: the hinge wizard pulls it 40 deg open against its closer, the
// base drives into the gap as the hand lets go and holds the leaf open with its
// side while it lines up and drives through; the closer shuts it behind it.
TEST(MissionTest, DoorSpringScenarioScoresFullPoints) {
  const Mission m = ExpectFullPoints("door_spring");
  EXPECT_EQ(m.summary["max_points"], 1) << m.log;
  EXPECT_NE(m.log.find("1/1  spring door held open and driven through: drove through 'door' with "
                       "it open"),
            std::string::npos)
      << m.log;
}
// Ten pieces (1 point for five, 1 for ten) and the doorway, as the Trials scored
// it; pipelined as the paper's four-operator cycle: each next piece's fixtures
// exist before the robot has finished moving the current one (before its
// liftoff, the third of its four segments, starts; the fourth, planned where it
// stands beside the zone, places it).
TEST(MissionTest, DebrisScenarioScoresFullPoints) {
  const Mission m = ExpectFullPoints("debris");
  EXPECT_EQ(m.summary["max_points"], 3) << m.log;
  if (!std::filesystem::exists(m.recording)) return;
  const recorder::RunAnalysis run =
      recorder::AnalyzeRecording(recorder::RecordingReader(m.recording));
  const auto& starts = run.timeline.segment_starts_s;
  ASSERT_GE(starts.size(), 40u) << "ten pieces, four segments each";
  for (int piece = 1; piece < 10; ++piece) {
    const std::string next = "Grasp" + std::to_string(piece + 1);
    const auto f = std::find_if(run.timeline.fixtures.begin(), run.timeline.fixtures.end(),
                                [&](const pictures::FixtureLifetime& l) { return l.name == next; });
    ASSERT_NE(f, run.timeline.fixtures.end()) << next;
    const double liftoff = starts[4 * piece - 2];
    EXPECT_LT(f->life.begin_s, liftoff) << next << " made at " << f->life.begin_s << " s, piece "
                                        << piece << "'s liftoff at " << liftoff << " s";
  }
}
TEST(MissionTest, WallScenarioScoresFullPoints) { ExpectFullPoints("wall"); }
// The hose off the reel past the marker, its nozzle to the wye, its coupling
// threaded on a full turn, as the Trials scored it (3 points).
TEST(MissionTest, HoseScenarioScoresFullPoints) {
  const Mission m = ExpectFullPoints("hose");
  EXPECT_EQ(m.summary["max_points"], 3) << m.log;
}
// The same playbook against another model error than the one it was written
// with: the wye and the hose end off the other way by a few millimetres and a
// degree or two.
TEST(MissionTest, HoseScenarioScoresFullPointsWithAnotherModelError) {
  ExpectFullPoints("hose", {"--model-error", "wye=0.004 -0.003 0.002 -1deg 1deg 0", "--model-error",
                            "hose=-0.002 0.003 -0.002 0 -1deg 2deg"});
}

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

// People as the operators: the robot side only (with jig-store and the
// recorder), the exact command to join with, and the score on Ctrl-C.
TEST(MissionTest, PeopleJoinWithThePrintedCommandAndCtrlCPrintsTheScore) {
  const std::string dir = TestDir("mission_people_" + std::to_string(TestDomain()));
  const std::string d = std::to_string(TestDomain());
  Process mission({Bin("jig-mission"), "valve", "--operators", "0", "--fast", "--json", "--domain",
                   d, "--keep", dir + "/logs", "--record", dir + "/run.db"},
                  dir + "/mission.log");
  const std::string join = Bin("jig") + " --operator ana --domain " + d;
  ASSERT_TRUE(WaitForText(dir + "/mission.log", "    " + join + "\n", 90s))
      << ReadFile(dir + "/mission.log");
  EXPECT_NE(ReadFile(dir + "/mission.log").find(Bin("jig") + " --operator ben --domain " + d),
            std::string::npos);
  // A person joins with exactly that command and places a fixture.
  WriteFile(dir + "/ana.jig",
            "fixture create GraspCylinder LeverHandle radius=0.015 length=0.2 "
            "pregrasp_offset=0.12 pose=\"1.10 -0.67 1.00 0 0 0.7071067811865475 "
            "0.7071067811865476\"\n");
  Process ana(
      {Bin("jig"), "--operator", "ana", "--domain", d, "--json", "--script", dir + "/ana.jig"},
      dir + "/ana.log");
  ASSERT_EQ(ana.Wait(60s), 0) << ReadFile(dir + "/ana.log");
  mission.Signal(SIGINT);
  EXPECT_EQ(mission.Wait(60s), 130) << ReadFile(dir + "/mission.log");
  const std::string log = ReadFile(dir + "/mission.log");
  EXPECT_NE(log.find("== result: valve (stopped) =="), std::string::npos) << log;
  EXPECT_NE(log.find("the task stopped: interrupted (SIGINT)"), std::string::npos) << log;
  EXPECT_NE(log.find("0/1  lever valve turned 90 deg: turned 0.0 deg"), std::string::npos) << log;
  const std::vector<Json> json = JsonLines(dir + "/mission.log");
  ASSERT_FALSE(json.empty()) << log;
  EXPECT_EQ(json.back()["points"], 0);
  EXPECT_EQ(json.back()["operators"], 0);
  // The task's time runs from when the people were told to join to the Ctrl-C.
  EXPECT_GT(json.back()["task_s"].get<double>(), 0.0);
  EXPECT_EQ(json.back()["recording"], dir + "/run.db");
  // The recorder heard the person's fixture; jig-store kept it.
  const recorder::RunAnalysis run =
      recorder::AnalyzeRecording(recorder::RecordingReader(dir + "/run.db"));
  ASSERT_EQ(run.timeline.fixtures.size(), 1u);
  EXPECT_EQ(run.timeline.fixtures[0].name, "LeverHandle");
  EXPECT_TRUE(std::filesystem::exists(dir + "/logs/fixtures.db"));
}

}  // namespace
}  // namespace jig::testing
