// Crashes mid-task: each real process killed (SIGKILL) at a bad moment and started again,
// while the others go on. No fixture is lost, no segment runs twice, and every operator
// either gets what was asked or a reason to act on.
#include <gtest/gtest.h>
#include <jig/core/text.h>
#include <jig/dds/participant.h>
#include <jig/dds/truth_channel.h>
#include <signal.h>

#include <chrono>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "harness.h"
#include "lever_fixtures.h"
#include "readiness.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

std::string Scene() { return std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene"; }
std::string Domain() { return std::to_string(TestDomain()); }

std::vector<std::string> WorldArgs() {
  return {Bin("jig-world"), "--domain", Domain(), "--scene", Scene(), "--no-watch"};
}

// The ids of the segments a log says started, in order.
std::vector<std::string> Started(const std::string& log) {
  std::vector<std::string> ids;
  const std::string text = ReadFile(log);
  static const std::regex kStarted("segment_started ([^\\s:]+)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kStarted);
       it != std::sregex_iterator(); ++it) {
    ids.push_back((*it)[1]);
  }
  return ids;
}

std::vector<double> Joints(const Json& robot_result) {
  std::vector<double> q;
  std::istringstream in(Field(robot_result, "joints"));
  for (double v; in >> v;) q.push_back(v);
  return q;
}

double Distance(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return 1e9;
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

double LeverAngleDeg(const dds::TruthSubscriber& truth) {
  for (int i = 0; i < 100; ++i) {
    for (const auto& o : truth.truth().objects) {
      if (o.name == "lever_valve" && !o.angles.empty()) return o.angles[0] * 180 / M_PI;
    }
    std::this_thread::sleep_for(50ms);
  }
  return -1;
}

// The executor killed while the robot moves: it stops where it was, the restarted
// executor knows what ran (no segment runs again, the operator who waited hears why)
// and the task is finished from where the robot stands.
TEST(FaultTest, ExecutorKilledMidSegmentRunsNoSegmentTwiceAndTheTaskEnds) {
  const std::string dir = TestDir("fault_executor");
  const std::string state = dir + "/executor.state";
  const auto executor_args = [&](const std::string& speed) {
    return std::vector<std::string>{
        Bin("jig-executor"), "--domain", Domain(), "--scene", Scene(), "--speed", speed, "--base",
        "0 -0.55 0 0 0 0",   "--state",  state};
  };
  Process world(WorldArgs(), dir + "/world.log");
  Process store({Bin("jig-store"), "--domain", Domain(), "--db", dir + "/fixtures.db"},
                dir + "/store.log");
  Process planner({Bin("jig-planner"), "--domain", Domain()}, dir + "/planner.log");
  // Real time at first, so that the kill lands in the middle of a segment.
  auto executor = std::make_unique<Process>(executor_args("1"), dir + "/executor.log");
  {
    Readiness ready;
    ASSERT_TRUE(ready.WaitForWorld("valves", 20s)) << ready.missing() << ReadFile(world.log());
    ASSERT_TRUE(ready.WaitForExecutor(20s)) << ready.missing() << ReadFile(executor->log());
    ASSERT_TRUE(ready.WaitForPlanner(20s)) << ready.missing() << ReadFile(planner.log());
    ASSERT_TRUE(ready.WaitForFixtureReaders(3, 20s)) << ready.missing() << ReadFile(store.log());
  }
  dds::Participant judge(dds::ParticipantOptions::FromEnv(TestDomain(), "jig-test-judge"));
  dds::TruthSubscriber truth(judge);

  Process ana = StartClient(dir, "ana",
                            std::string(kLeverFixtures) +
                                "sleep 1\nrobot\nwizard valve LeverHandle LeverValve\n"
                                "plan send budget=10\nwait plan timeout=60\n"
                                "execute ana-1 step=1\nwait executed ana-1 step=1 timeout=90\n");
  ASSERT_TRUE(WaitForText(executor->log(), "segment_started ana-1/0", 90s))
      << ReadFile(executor->log()) << ReadFile(dir + "/ana.log");
  std::this_thread::sleep_for(400ms);
  executor->Kill();
  const std::string first_log = executor->log();
  // The state on file says the segment was running: the kill landed mid-segment.
  const Json saved = Json::parse(ReadFile(state));
  ASSERT_EQ(saved.at("active"), "ana-1/0") << ReadFile(first_log);
  const auto saved_q = saved.at("simulator").at("q").get<std::vector<double>>();

  // Started again on its state, at 20x real time for the rest of the task.
  executor = std::make_unique<Process>(executor_args("20"), dir + "/executor2.log");
  {
    Readiness ready;
    ASSERT_TRUE(ready.WaitForExecutor(20s)) << ready.missing() << ReadFile(executor->log());
  }
  EXPECT_NE(ReadFile(executor->log()).find("jig-executor: restored from " + state),
            std::string::npos)
      << ReadFile(executor->log());
  // The operator who waited for the segment hears that it was cut short, and why.
  ASSERT_TRUE(ana.Wait(60s).has_value()) << ReadFile(dir + "/ana.log");
  const auto waited = Results(dir + "/ana.log", "wait executed");
  ASSERT_EQ(waited.size(), 1u) << ReadFile(dir + "/ana.log");
  EXPECT_EQ(Field(waited[0], "ok"), "false");
  EXPECT_EQ(Field(waited[0], "error"),
            "plan ana-1 stopped: cut short: the executor restarted while it ran (the robot "
            "stopped where it was, the segment does not run again; plan from here)");
  const auto before = Results(dir + "/ana.log", "robot");
  ASSERT_EQ(before.size(), 1u) << ReadFile(dir + "/ana.log");

  // ben asks for the segment again (it does not run), sees the robot at rest where it
  // stopped, then plans the valve turn from there and finishes the task.
  Process ben = StartClient(
      dir, "ben",
      "robot\nsleep 1\nrobot\nwait plan ana-1 timeout=20\nexecute ana-1 step=1\nsleep 0.5\n"
      "wizard valve LeverHandle LeverValve\nplan send budget=10\nwait plan timeout=60\n"
      "execute ben-1 step=1\nwait executed ben-1 step=1 timeout=60\n"
      "execute ben-1 step=2\nwait executed ben-1 step=2 timeout=60\n"
      "gripper close\nsleep 0.5\nexecute ben-1 step=3\nwait executed ben-1 step=3 timeout=60\n"
      "gripper open\nsleep 0.3\nexecute ben-1 step=4\nwait executed ben-1 timeout=60\n");
  ASSERT_TRUE(ben.Wait(180s).has_value()) << ReadFile(dir + "/ben.log");
  EXPECT_EQ(ben.Wait(0s), 0) << ReadFile(dir + "/ben.log") << ReadFile(executor->log());
  const auto robot = Results(dir + "/ben.log", "robot");
  ASSERT_EQ(robot.size(), 2u) << ReadFile(dir + "/ben.log");
  // Where the saved state had it (mid-way: away from where it started), and still there
  // a second (20 simulated seconds) later: the segment did not go on.
  EXPECT_LT(Distance(Joints(robot[0]), saved_q), 0.005) << robot[0];
  EXPECT_LT(Distance(Joints(robot[1]), Joints(robot[0])), 0.005) << robot[1];
  EXPECT_GT(Distance(Joints(robot[0]), Joints(before[0])), 0.01) << robot[0] << before[0];

  const std::string second_log = ReadFile(executor->log());
  EXPECT_NE(second_log.find("duplicate ana-1/0: segment ran before the executor restarted: "
                            "ignored"),
            std::string::npos)
      << second_log;
  // No segment started twice, across both executors.
  std::map<std::string, int> starts;
  for (const auto& log : {first_log, executor->log()}) {
    for (const auto& id : Started(log)) ++starts[id];
  }
  for (const auto& [id, n] : starts) EXPECT_EQ(n, 1) << id;
  EXPECT_EQ(starts.count("ana-1/0"), 1u);
  for (int step = 0; step < 4; ++step) {
    EXPECT_NE(second_log.find("segment_ended ben-1/" + std::to_string(step)), std::string::npos)
        << step << "\n"
        << second_log;
  }
  // The true valve turned (its stops are at 0 and 90 degrees).
  EXPECT_GT(LeverAngleDeg(truth), 80.0);
  executor->Signal(SIGTERM);
  EXPECT_EQ(executor->Wait(10s), 0);
}

// The planner killed while it works on a request: the restarted planner answers it, once.
// With no planner at all the operator is told so, and the request is answered when one
// starts again.
TEST(FaultTest, PlannerKilledWhilePlanningAnswersOnceAfterItsRestart) {
  const std::string dir = TestDir("fault_planner");
  // Its answers kept on file: they outlive each planner.
  const std::vector<std::string> planner_args = {
      Bin("jig-planner"),    "--domain", Domain(), "--base", "0 -0.55 0 0 0 0", "--state",
      dir + "/planner.state"};
  Process world(WorldArgs(), dir + "/world.log");
  // The store keeps ana's fixtures for ben's request after she has gone.
  Process store({Bin("jig-store"), "--domain", Domain(), "--db", dir + "/fixtures.db"},
                dir + "/store.log");
  // No executor: a request waits two seconds for the robot's first state before it is
  // planned from the home pose, so the kill lands while the planner works on it.
  auto planner = std::make_unique<Process>(planner_args, dir + "/planner.log");
  {
    Readiness ready;
    ASSERT_TRUE(ready.WaitForWorld("valves", 20s)) << ready.missing() << ReadFile(world.log());
    ASSERT_TRUE(ready.WaitForPlanner(20s)) << ready.missing() << ReadFile(planner->log());
    ASSERT_TRUE(ready.WaitForFixtureReaders(2, 20s)) << ready.missing() << ReadFile(store.log());
  }
  Process ana = StartClient(dir, "ana",
                            std::string(kLeverFixtures) +
                                "sleep 1\nwizard valve LeverHandle LeverValve\n"
                                "plan send budget=10\nwait plan timeout=90\nplans\n");
  ASSERT_TRUE(WaitForText(planner->log(), "queued ana-1", 60s))
      << ReadFile(planner->log()) << ReadFile(dir + "/ana.log");
  std::this_thread::sleep_for(500ms);
  planner->Kill();
  const std::string first_log = ReadFile(planner->log());
  ASSERT_EQ(first_log.find("jig-planner: ana-1:"), std::string::npos)
      << "the planner answered before it was killed:\n"
      << first_log;

  planner = std::make_unique<Process>(planner_args, dir + "/planner2.log");
  ASSERT_TRUE(ana.Wait(120s).has_value()) << ReadFile(dir + "/ana.log");
  EXPECT_EQ(ana.Wait(0s), 0) << ReadFile(dir + "/ana.log") << ReadFile(planner->log());
  const auto waited = Results(dir + "/ana.log", "wait plan");
  ASSERT_EQ(waited.size(), 1u) << ReadFile(dir + "/ana.log");
  EXPECT_EQ(Field(waited[0], "status"), "success") << waited[0];
  // Answered once, by the restarted planner.
  const std::string second_log = ReadFile(planner->log());
  EXPECT_EQ(Count(second_log, "queued ana-1 "), 1) << second_log;
  EXPECT_EQ(Count(second_log, "jig-planner: ana-1: success"), 1) << second_log;
  EXPECT_EQ(Count(second_log, "ana-1: already answered"), 0) << second_log;

  // No planner at all: the operator is told, and what to do; the request is answered
  // once a planner runs again.
  planner->Kill();
  Process ben =
      StartClient(dir, "ben",
                  "wait fixtures 2 timeout=20\nplan Plan(to=LeverHandle.pregrasp) budget=5\n"
                  "wait plan timeout=8\nwait plan ben-1 timeout=90\n");
  ASSERT_TRUE(WaitForText(dir + "/ben.log", "waiting for plan ben-1: no planner is running", 60s))
      << ReadFile(dir + "/ben.log");
  planner = std::make_unique<Process>(planner_args, dir + "/planner3.log");
  ASSERT_TRUE(ben.Wait(120s).has_value()) << ReadFile(dir + "/ben.log");
  const auto ben_waits = Results(dir + "/ben.log", "wait plan");
  ASSERT_EQ(ben_waits.size(), 2u) << ReadFile(dir + "/ben.log");
  EXPECT_EQ(Field(ben_waits[0], "ok"), "false");
  EXPECT_EQ(Field(ben_waits[0], "error"),
            "timed out after 8 s waiting for plan ben-1: no planner is running; the request "
            "goes out again when one starts (wait plan ben-1 again, or send the plan again)");
  EXPECT_EQ(Field(ben_waits[1], "status"), "success") << ben_waits[1];
  const std::string third_log = ReadFile(planner->log());
  EXPECT_EQ(Count(third_log, "jig-planner: ben-1: success"), 1) << third_log;
  // ana-1, answered by a planner that is gone, is published again from the kept answers,
  // and not planned again: a late joiner (an executor that comes back) still gets it.
  EXPECT_NE(third_log.find("jig-planner: 1 answers restored from " + dir + "/planner.state"),
            std::string::npos)
      << third_log;
  EXPECT_EQ(Count(third_log, "ana-1: success"), 0) << third_log;
  Process cat = StartClient(dir, "cat", "wait plan ana-1 timeout=20\n");
  EXPECT_EQ(cat.Wait(60s), 0) << ReadFile(dir + "/cat.log");
  planner->Signal(SIGTERM);
  EXPECT_EQ(planner->Wait(10s), 0);
}

std::string DigestOf(const std::string& log) {
  auto r = Results(log, "fixture digest");
  return r.empty() ? "(no digest)" : Field(r.back(), "digest") + "/" + Field(r.back(), "count");
}

// The store killed while it writes an operator's edits, the world service killed, and a
// client killed in the middle of its edits: the other operators keep planning and editing,
// and a late joiner who has only the restarted store gets every fixture as the others have it.
TEST(FaultTest, StoreWorldAndClientKilledLoseNoFixture) {
  const std::string dir = TestDir("fault_services");
  const std::string db = dir + "/fixtures.db";
  const std::vector<std::string> store_args = {Bin("jig-store"), "--domain", Domain(), "--db", db};
  auto store = std::make_unique<Process>(store_args, dir + "/store.log");
  auto world = std::make_unique<Process>(WorldArgs(), dir + "/world.log");
  auto planner = std::make_unique<Process>(
      std::vector<std::string>{Bin("jig-planner"), "--domain", Domain()}, dir + "/planner.log");
  {
    Readiness ready;
    ASSERT_TRUE(ready.WaitForWorld("valves", 20s)) << ready.missing() << ReadFile(world->log());
    ASSERT_TRUE(ready.WaitForPlanner(20s)) << ready.missing() << ReadFile(planner->log());
    ASSERT_TRUE(ready.WaitForFixtureReaders(2, 20s)) << ready.missing() << ReadFile(store->log());
  }
  // zed watches throughout and is never killed.
  Process zed = StartClient(dir, "zed", "wait fixture Done timeout=150\nsleep 2\nfixture digest\n");
  // ana edits one fixture without pause until she is killed.
  std::ostringstream edits;
  edits << kLeverFixtures
        << "fixture create GraspCylinder Busy radius=0.05 length=0.3\n"
           "fixture create GraspCylinder Kept radius=0.04 length=0.2\n";
  for (int k = 1; k <= 20000; ++k) {
    edits << "fixture set Busy radius=0.0" << (k % 9 + 1) << "\nsleep 0.005\n";
  }
  Process ana = StartClient(dir, "ana", edits.str());
  Process seen = StartClient(dir, "seen", "wait fixture Busy revision>=30 timeout=60\n");
  ASSERT_EQ(seen.Wait(90s), 0) << ReadFile(dir + "/seen.log") << ReadFile(dir + "/ana.log");

  // The store, killed while it writes ana's edits, started again on its file.
  store->Kill();
  store = std::make_unique<Process>(store_args, dir + "/store2.log");
  // The world service, killed; ben goes on editing and planning on the map the planner has.
  world->Kill();
  Process ben = StartClient(
      dir, "ben",
      "wait fixtures 4 timeout=30\nfixture create GraspCylinder Ben1 radius=0.03 length=0.2\n"
      "fixture set Kept radius=0.045\nplan Plan(to=LeverHandle.pregrasp) budget=5\n"
      "wait plan timeout=60\n");
  ASSERT_TRUE(ben.Wait(90s).has_value()) << ReadFile(dir + "/ben.log");
  EXPECT_EQ(ben.Wait(0s), 0) << ReadFile(dir + "/ben.log") << ReadFile(planner->log());
  world = std::make_unique<Process>(WorldArgs(), dir + "/world2.log");
  {
    Readiness ready;
    ASSERT_TRUE(ready.WaitForWorld("valves", 20s)) << ready.missing() << ReadFile(world->log());
  }
  // ana, killed in the middle of her edits.
  ASSERT_TRUE(ana.running()) << "ana finished her edits before she could be killed";
  ana.Kill();
  // cat goes on after the world's restart: a plan, an edit, and the end of the run.
  Process cat = StartClient(dir, "cat",
                            "wait fixture Ben1 timeout=30\nplan Plan(to=LeverHandle.pregrasp) "
                            "budget=5\nwait plan timeout=60\nfixture set Ben1 radius=0.035\n"
                            "fixture create GraspCylinder Done radius=0.02 length=0.1\n"
                            "sleep 1\n");
  ASSERT_TRUE(cat.Wait(90s).has_value()) << ReadFile(dir + "/cat.log");
  EXPECT_EQ(cat.Wait(0s), 0) << ReadFile(dir + "/cat.log") << ReadFile(planner->log());
  ASSERT_EQ(zed.Wait(60s), 0) << ReadFile(dir + "/zed.log");
  const std::string witnessed = DigestOf(dir + "/zed.log");
  EXPECT_EQ(witnessed.substr(witnessed.find('/') + 1), "6") << witnessed;

  // Everyone but the store has gone: the late joiner's fixtures come from it alone.
  planner->Signal(SIGTERM);
  EXPECT_EQ(planner->Wait(10s), 0);
  world->Signal(SIGTERM);
  EXPECT_EQ(world->Wait(10s), 0);
  Process dan = StartClient(dir, "dan",
                            "wait fixtures 6 timeout=30\nsleep 1\nfixture digest\n"
                            "fixture show Busy\n");
  ASSERT_EQ(dan.Wait(60s), 0) << ReadFile(dir + "/dan.log") << ReadFile(store->log());
  EXPECT_EQ(DigestOf(dir + "/dan.log"), witnessed);
  store->Signal(SIGTERM);
  EXPECT_EQ(store->Wait(10s), 0);
}

}  // namespace
}  // namespace jig::testing
