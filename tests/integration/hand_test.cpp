// The guided hand over real processes: jig-executor (the simulated robot) and a
// client whose simulated operator hand aims 3 mm beside a point fixture.
#include <gtest/gtest.h>
#include <jig/core/pose.h>
#include <jig/core/text.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <string>

#include "harness.h"
#include "robot_side.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

TEST(IntegrationTest, ASimulatedHandSnapsTheToolOntoAPointFixture) {
  RobotSide side = StartRobot("hand");
  ASSERT_FALSE(::testing::Test::HasFailure());
  const std::string& dir = side.dir;
  Process& executor = side.executor;
  const core::Pose start = side.tcp;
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

std::string PoseText(const Eigen::Vector3d& p) {
  return "pose=\"" + core::FormatVector(p) + " 0 0 0\"";
}

TEST(IntegrationTest, AFactOneOperatorSetsActivatesAnotherOperatorsFixture) {
  RobotSide robot = StartRobot("hand_fact");
  ASSERT_FALSE(::testing::Test::HasFailure());
  const std::string& dir = robot.dir;
  const Eigen::Vector3d aim = robot.tcp.position + Eigen::Vector3d(0.05, 0, 0);
  const Eigen::Vector3d feature = aim + Eigen::Vector3d(0, 0.003, 0);
  // Bea's hand rests 3 mm beside a point that guides only while the hole holds a bolt.
  Process bea = StartClient(
      dir, "bea",
      "fixture create Point Bolt1 " + PoseText(feature) +
          " context=hole1.has_bolt\nsleep 0.5\nhand start device=sim\nhand move 0.05 0 0\n"
          "sleep 1\nhand status\nsay at rest\nwait fact hole1.has_bolt true timeout=60\n"
          "sleep 1\nhand status\nhand stop\n");
  ASSERT_TRUE(WaitForResult(dir + "/bea.log", "say", 90s)) << ReadFile(dir + "/bea.log");
  // Ana: a refused name and a refused value change nothing; then the fact.
  Process ana = StartClient(dir, "ana",
                            "fact hole/1 true\nfact hole1.has_bolt=maybe\nfact\nwait said at rest "
                            "timeout=60\nfact hole1.has_bolt=true\nfact\nsleep 6\n");
  const std::string ana_log = dir + "/ana.log";
  ASSERT_TRUE(WaitForText(ana_log, "\"facts\":[{", 90s)) << ReadFile(ana_log);
  // Cleo joins after it was set and gets it at once (transient local).
  Process cleo = StartClient(dir, "cleo", "wait fact hole1.has_bolt true timeout=5\nfact\n");
  EXPECT_EQ(cleo.Wait(30s), 0) << ReadFile(dir + "/cleo.log");
  EXPECT_EQ(bea.Wait(90s), 0) << ReadFile(dir + "/bea.log");
  EXPECT_EQ(ana.Wait(30s), 1) << "two refusals: " << ReadFile(ana_log);

  const auto facts = Results(ana_log, "fact");
  ASSERT_EQ(facts.size(), 5u) << ReadFile(ana_log);
  EXPECT_EQ(facts[0]["ok"], false);
  EXPECT_EQ(Field(facts[0], "error"),
            "a fact name has letters, digits, _ . - only (got \"hole/1\")");
  EXPECT_EQ(facts[1]["ok"], false);
  EXPECT_EQ(Field(facts[1], "error"),
            "a fact is true or false (got 'maybe' for hole1.has_bolt; usage: fact [NAME "
            "true|false | NAME=true|false])");
  EXPECT_EQ(facts[2]["facts"], Json::array()) << "nothing was set by the refusals";
  EXPECT_EQ(facts[3]["ok"], true);
  EXPECT_EQ(facts[4]["facts"],
            Json::parse(R"([{"fact":"hole1.has_bolt","holds":true,"operator":"ana"}])"));

  const std::string bea_log = dir + "/bea.log";
  const auto status = Results(bea_log, "hand status");
  ASSERT_EQ(status.size(), 2u) << ReadFile(bea_log);
  EXPECT_EQ(status[0]["active"], Json::array()) << "no bolt yet: " << status[0];
  EXPECT_EQ(status[0]["snapped"], nullptr);
  EXPECT_EQ(status[1]["active"], Json::array({"Bolt1"})) << status[1];
  EXPECT_EQ(Field(status[1], "snapped"), "Bolt1") << status[1];
  EXPECT_LT((PoseOf(status[1], "commanded").position - feature).norm(), 1e-9) << status[1];
  EXPECT_EQ(status[1]["facts"], Json::array({"hole1.has_bolt"}));
  const auto heard = Events(bea_log, "fact");
  ASSERT_EQ(heard.size(), 1u) << ReadFile(bea_log);
  EXPECT_EQ(Field(heard[0], "operator"), "ana");
  const auto late = Results(dir + "/cleo.log", "wait fact");
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(Field(late[0], "operator"), "ana");
  robot.executor.Signal(SIGTERM);
  EXPECT_EQ(robot.executor.Wait(10s), 0);
}

TEST(IntegrationTest, PressingThroughACommandSurfaceFiresItOnce) {
  RobotSide robot = StartRobot("hand_button");
  ASSERT_FALSE(::testing::Test::HasFailure());
  const std::string& dir = robot.dir;
  // A button face up 1 cm below the tool; the hand means to press 2 cm down.
  const Eigen::Vector3d face = robot.tcp.position - Eigen::Vector3d(0, 0, 0.01);
  Process ana = StartClient(
      dir, "ana",
      "fixture create Surface Button " + PoseText(face) +
          " mode=command action=bolt_done size_x=0.05 size_y=0.05 snap_distance=0\n"
          "sleep 0.5\nhand start device=sim\nhand move 0 0 -0.02\nsleep 1\nhand status\n"
          "hand stop\n");
  const std::string log = dir + "/ana.log";
  EXPECT_EQ(ana.Wait(90s), 0) << ReadFile(log);
  const auto fired = Events(log, "fired");
  ASSERT_EQ(fired.size(), 1u) << ReadFile(log);
  EXPECT_EQ(Field(fired[0], "fixture"), "Button");
  EXPECT_EQ(Field(fired[0], "action"), "bolt_done");
  const auto status = Results(log, "hand status");
  ASSERT_EQ(status.size(), 1u) << ReadFile(log);
  ASSERT_EQ(status[0]["fired"].size(), 1u) << status[0];
  EXPECT_EQ(Field(status[0]["fired"][0], "fixture"), "Button");
  EXPECT_EQ(Field(status[0]["fired"][0], "action"), "bolt_done");
  EXPECT_GT(status[0]["fired"][0]["time_s"].get<double>(), 0);
  // Pressed, and held above the detent: below the face, not past its travel (1 cm).
  const double depth = face.z() - PoseOf(status[0], "commanded").position.z();
  EXPECT_GT(depth, 0) << status[0];
  EXPECT_LT(depth, 0.011) << status[0];
  robot.executor.Signal(SIGTERM);
  EXPECT_EQ(robot.executor.Wait(10s), 0);
}

TEST(IntegrationTest, AFixtureOnTheGripperMovesWithTheRobot) {
  RobotSide robot = StartRobot("hand_link");
  ASSERT_FALSE(::testing::Test::HasFailure());
  const std::string& dir = robot.dir;
  // A point 5 cm beside the tcp riding on the gripper, and one left in the world at the
  // same place; weak clues, so that the hand goes where it means to.
  const std::string weak = " k=1 activation_distance=0.1 snap_distance=0";
  Process ana = StartClient(
      dir, "ana",
      "hand start device=spacenav\n"
      "fixture create Point Riding parent=link:gripper_tcp pose=\"0 0.05 0 0 0 0\"" +
          weak + "\nfixture create Point Fixed " +
          PoseText(robot.tcp.ToIsometry() * Eigen::Vector3d(0, 0.05, 0)) + weak +
          "\nsleep 0.5\nhand start device=sim\nsleep 0.5\nhand status\nhand move 0.03 0 0\n"
          "sleep 1.5\nhand status\nhand stop\n");
  const std::string log = dir + "/ana.log";
  // No 3D mouse here: said, with what to use instead.
  EXPECT_EQ(ana.Wait(90s), 1) << ReadFile(log);
  const auto spacenav = Results(log, "hand");
  ASSERT_EQ(spacenav.size(), 1u) << ReadFile(log);
  EXPECT_EQ(Field(spacenav[0], "error").rfind("device=spacenav: ", 0), 0u) << spacenav[0];
  EXPECT_NE(Field(spacenav[0], "error").find("use device=keys or device=sim"), std::string::npos)
      << spacenav[0];
  const auto status = Results(log, "hand status");
  ASSERT_EQ(status.size(), 2u) << ReadFile(log);
  const Eigen::Vector3d fixed = robot.tcp.ToIsometry() * Eigen::Vector3d(0, 0.05, 0);
  const double expected_fixed = (fixed - PoseOf(status[1], "hand").position).norm();
  EXPECT_GT(std::abs(expected_fixed - 0.05), 0.005) << "the fixed point is as far as before";
  EXPECT_NEAR(status[0]["distances"]["Riding"].get<double>(), 0.05, 0.001) << status[0];
  EXPECT_NEAR(status[0]["distances"]["Fixed"].get<double>(), 0.05, 0.001) << status[0];
  // The hand moved 3 cm: the riding point came along, the fixed one did not.
  EXPECT_NEAR(status[1]["distances"]["Riding"].get<double>(), 0.05, 0.002) << status[1];
  EXPECT_NEAR(status[1]["distances"]["Fixed"].get<double>(), expected_fixed, 0.002) << status[1];
  robot.executor.Signal(SIGTERM);
  EXPECT_EQ(robot.executor.Wait(10s), 0);
}

}  // namespace
}  // namespace jig::testing
