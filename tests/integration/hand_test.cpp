// The guided hand over real processes: jig-executor (the simulated robot) and a
// client whose simulated operator hand aims 3 mm beside a point fixture.
#include <gtest/gtest.h>
#include <jig/core/pose.h>
#include <jig/core/text.h>
#include <signal.h>

#include <chrono>
#include <string>

#include "harness.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

core::Pose PoseOf(const Json& result, const std::string& key) {
  return core::Pose::Parse(Field(result, key));
}

TEST(IntegrationTest, ASimulatedHandSnapsTheToolOntoAPointFixture) {
  const std::string dir = TestDir("hand");
  const std::string domain = std::to_string(TestDomain());
  Process executor({Bin("jig-executor"), "--domain", domain, "--scene",
                    std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene"},
                   dir + "/executor.log");
  ASSERT_TRUE(WaitForText(dir + "/executor.log", "ready", 20s)) << ReadFile(dir + "/executor.log");
  // Out of the stretched start pose, where the arm cannot move sideways.
  Process pre = StartClient(dir, "pre", "teleop 0.3 0 -0.5\nwait motion\nsleep 1.5\nrobot\n");
  ASSERT_EQ(pre.Wait(60s), 0) << ReadFile(dir + "/pre.log");
  const auto robot0 = Results(dir + "/pre.log", "robot");
  ASSERT_EQ(robot0.size(), 1u) << ReadFile(dir + "/pre.log");
  const core::Pose start = PoseOf(robot0[0], "tcp");
  // The hand aims 5 cm along x (the default view looks down on the world); the
  // feature is 3 mm beside that aim.
  const Eigen::Vector3d aim = start.position + Eigen::Vector3d(0.05, 0, 0);
  const Eigen::Vector3d feature = aim + Eigen::Vector3d(0, 0.003, 0);
  Process ana =
      StartClient(dir, "ana",
                  "fixture create Point Target pose=\"" + core::FormatVector(feature) +
                      " 0 0 0\"\nsleep 0.5\nhand start device=sim\nhand move 0.05 0 0\nsleep 2\n"
                      "hand status\nrobot\nhand stop\n");
  ASSERT_EQ(ana.Wait(90s), 0) << ReadFile(dir + "/ana.log");
  const std::string log = dir + "/ana.log";
  const auto status = Results(log, "hand status");
  ASSERT_EQ(status.size(), 1u) << ReadFile(log);
  EXPECT_EQ(Field(status[0], "snapped"), "Target") << status[0];
  EXPECT_EQ(status[0]["active"], Json::array({"Target"})) << status[0];
  EXPECT_EQ(status[0]["force"].size(), 3u);
  EXPECT_TRUE(status[0]["fired"].is_array());
  // The command is exactly the feature, whatever the hand's aim and tremor.
  EXPECT_LT((PoseOf(status[0], "commanded").position - feature).norm(), 1e-9) << status[0];
  const auto robot = Results(log, "robot");
  ASSERT_EQ(robot.size(), 1u);
  const double error = (PoseOf(robot[0], "tcp").position - feature).norm();
  EXPECT_LT(error, 0.0005) << "the robot's tcp is " << error * 1000
                           << " mm from the feature: " << robot[0];
  executor.Signal(SIGTERM);
  EXPECT_EQ(executor.Wait(10s), 0);
}

}  // namespace
}  // namespace jig::testing
