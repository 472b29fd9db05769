// Planning and execution over real processes: jig-world, jig-planner,
// jig-executor (the simulated robot, faster than real time) and a client.
#include <gtest/gtest.h>
#include <jig/dds/participant.h>
#include <jig/dds/truth_channel.h>
#include <signal.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "harness.h"
#include "readiness.h"
#include "valve_services.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

TEST(IntegrationTest, PlannedValveTurnRunsOnTheSimulatedRobot) {
  Services s("execution");
  // The test is the judge: it alone reads the simulator's truth.
  dds::Participant judge(dds::ParticipantOptions::FromEnv(TestDomain(), "jig-test-judge"));
  dds::TruthSubscriber truth(judge);
  Process ana = s.StartAna(
      "wizard valve LeverHandle LeverValve\nplan send budget=10\nwait plan timeout=60\n"
      "preview ana-1 step=1\nsleep 1\n"
      "execute ana-1 step=1\nexecute ana-1 step=2\nwait executed ana-1 timeout=5\n"
      "sleep 3\ngripper close\nsleep 0.2\nexecute ana-1 step=3\nsleep 6\ngripper open\nsleep "
      "0.2\n"
      "execute ana-1 step=4\nwait executed ana-1 timeout=60\nstatus\nrobot\n");
  ASSERT_TRUE(ana.Wait(120s).has_value());
  const std::string alog = s.dir + "/ana.log";
  const std::string elog = ReadFile(s.dir + "/executor.log");
  for (int step = 0; step < 4; ++step) {
    EXPECT_NE(elog.find("segment_ended ana-1/" + std::to_string(step)), std::string::npos)
        << "step " << step + 1 << "\n"
        << elog;
  }
  EXPECT_EQ(elog.find("segment_refused"), std::string::npos) << elog;
  auto status = Results(alog, "status");
  ASSERT_EQ(status.size(), 1u) << ReadFile(alog);
  EXPECT_EQ(Field(status[0], "state"), "idle");
  // The preview ran on a copy and said how it would end.
  EXPECT_NE(elog.find("preview ana-1/0: ok in"), std::string::npos) << elog;
  // The operator sees what the robot senses, never the simulator's objects.
  auto robot = Results(alog, "robot");
  ASSERT_EQ(robot.size(), 1u);
  EXPECT_FALSE(robot[0].contains("objects")) << robot[0];
  EXPECT_NE(robot[0]["joints"].get<std::string>(), "") << robot[0];
  // The simulator's true lever valve turned by the planned 90 degrees (its stops
  // are at 0 and 90), as the judge's channel says.
  double angle = -1;
  for (int i = 0; i < 100 && angle < 0; ++i) {
    for (const auto& o : truth.truth().objects) {
      if (o.name == "lever_valve" && !o.angles.empty()) angle = o.angles[0] * 180 / M_PI;
    }
    if (angle < 0) std::this_thread::sleep_for(50ms);
  }
  EXPECT_GT(angle, 80.0);
  s.executor.Signal(SIGTERM);
  s.planner.Signal(SIGTERM);
  s.world.Signal(SIGTERM);
  EXPECT_EQ(s.executor.Wait(10s), 0);
}

TEST(IntegrationTest, ExecutorRefusesASegmentWhoseFixtureMovedTooFar) {
  Services s("execution_moved");
  Process ana = s.StartAna(
      "plan Plan(to=LeverHandle.pregrasp) budget=10\nwait plan timeout=60\n"
      // Another look at the valve: the handle is 6 cm higher than planned for.
      "fixture set LeverHandle pose=\"1.10 -0.67 1.06 0 0 0.7071067811865475 "
      "0.7071067811865476\"\n"
      "sleep 1.5\nexecute ana-1\nwait executed ana-1 timeout=30\nstatus\n");
  Process ben = StartClient(s.dir, "ben", "wait plan ana-1 timeout=60\nsleep 4\nstatus\n");
  ASSERT_TRUE(ana.Wait(90s).has_value());
  ASSERT_TRUE(ben.Wait(90s).has_value());
  const std::string alog = s.dir + "/ana.log";
  auto waited = Results(alog, "wait executed");
  ASSERT_EQ(waited.size(), 1u) << ReadFile(alog);
  EXPECT_EQ(Field(waited[0], "ok"), "false")
      << ReadFile(alog) << ReadFile(s.dir + "/executor.log") << ReadFile(s.dir + "/planner.log");
  const std::string error = Field(waited[0], "error");
  EXPECT_NE(error.find("fixture 'LeverHandle' moved 6.0 cm"), std::string::npos) << error;
  EXPECT_NE(error.find("revision 1"), std::string::npos) << error;
  EXPECT_NE(error.find("revision 2"), std::string::npos) << error;
  // The stop reason reaches every operator.
  auto ben_status = Results(s.dir + "/ben.log", "status");
  ASSERT_EQ(ben_status.size(), 1u) << ReadFile(s.dir + "/ben.log");
  EXPECT_NE(Field(ben_status[0], "last_stop_reason").find("LeverHandle"), std::string::npos)
      << ben_status[0];
  EXPECT_FALSE(Events(s.dir + "/ben.log", "executor").empty());
  // The robot did not move.
  EXPECT_EQ(ReadFile(s.dir + "/executor.log").find("segment_started ana-1"), std::string::npos);
}

}  // namespace
}  // namespace jig::testing
