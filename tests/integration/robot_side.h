// A simulated robot for the guided-hand tests: jig-executor on the valves scene with the
// tool moved out of its stretched start pose.
#pragma once

#include <jig/core/pose.h>

#include <chrono>
#include <string>

#include "harness.h"

namespace jig::testing {

inline core::Pose PoseOf(const Json& result, const std::string& key) {
  return core::Pose::Parse(Field(result, key));
}

// The executor and the robot's tool out of its stretched start pose (where the arm
// cannot move sideways), with the tcp where it rests.
struct RobotSide {
  std::string dir;
  Process executor;
  core::Pose tcp;
};

inline RobotSide StartRobot(const std::string& name) {
  const std::string dir = TestDir(name);
  RobotSide side{dir,
                 Process({Bin("jig-executor"), "--domain", std::to_string(TestDomain()), "--scene",
                          std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene"},
                         dir + "/executor.log"),
                 {}};
  EXPECT_TRUE(WaitForText(dir + "/executor.log", "ready", std::chrono::seconds(20)))
      << ReadFile(dir + "/executor.log");
  Process pre = StartClient(dir, "pre", "teleop 0.3 0 -0.5\nwait motion\nsleep 1.5\nrobot\n");
  EXPECT_EQ(pre.Wait(std::chrono::seconds(60)), 0) << ReadFile(dir + "/pre.log");
  const auto robot = Results(dir + "/pre.log", "robot");
  EXPECT_EQ(robot.size(), 1u) << ReadFile(dir + "/pre.log");
  if (!robot.empty()) side.tcp = PoseOf(robot[0], "tcp");
  return side;
}

}  // namespace jig::testing
