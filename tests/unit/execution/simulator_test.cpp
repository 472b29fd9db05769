#include <gtest/gtest.h>
#include <jig/execution/executor.h>
#include <jig/execution/simulator.h>

#include <chrono>
#include <cstdio>

#include "execution_test_util.h"

namespace jig::execution {
namespace {

using testing::Chimp;
using testing::Home;

Eigen::VectorXd Reach() { return testing::ValvePlan().segments.at(0).waypoints.back(); }

TEST(SimulatorTest, JointLimitsAreHardStops) {
  SimulatedRobot sim(Chimp());
  sim.SetConfiguration(Home());
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(Chimp().num_variables());
  tau[3] = 100;  // push arm_joint_4 into its upper stop
  sim.SendTorques(tau);
  for (int i = 0; i < 5000; ++i) sim.Step();
  EXPECT_DOUBLE_EQ(sim.ReadState().q[3], Chimp().UpperLimits()[3]);
  EXPECT_LE(sim.ReadState().qd[3], 0);
  EXPECT_NEAR(sim.ReadState().time, 5.0, 1e-9);
}

TEST(SimulatorTest, VelocityIsLimitedByTheUrdf) {
  SimulatedRobot sim(Chimp());
  sim.SetConfiguration(Home());
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(Chimp().num_variables());
  tau[0] = 300;
  sim.SendTorques(tau);
  double fastest = 0;
  for (int i = 0; i < 1000; ++i) {
    sim.Step();
    fastest = std::max(fastest, std::abs(sim.ReadState().qd[0]));
  }
  EXPECT_NEAR(fastest, Chimp().VelocityLimits()[0], 1e-9);
}

TEST(SimulatorTest, DebrisFollowsTheGripperAndFallsWhenReleased) {
  ASSERT_TRUE(testing::ValvePlan().ok());
  SimulatedRobot probe(Chimp());
  probe.SetConfiguration(Reach());
  // The board across the fingers (tcp x), its length along tcp y, as a piece of
  // debris is grasped across its width.
  const std::string line =
      "debris board pose=\"" + probe.tcp().ToExactString() + "\" size=\"0.09 0.9 0.04\" mass=1.8\n";
  auto sim = std::make_unique<SimulatedRobot>(Chimp());
  sim->LoadScene(world::Scene::FromString(line, "debris.scene"));
  sim->SetConfiguration(Reach());
  SimulatedRobot* robot = sim.get();
  Executor ex(Chimp(), std::move(sim));
  ex.SetGripper(true);
  for (int i = 0; i < 800; ++i) ex.Tick();
  ASSERT_EQ(robot->grasped(), "board");
  EXPECT_NEAR(ex.robot().ReadState().wrist.force.z(), -1.8 * 9.81, 1e-6);
  const double z0 = robot->FindObject("board")->body_pose.translation().z();
  ex.Teleop(Eigen::Vector3d(0, 0, 0.05));
  for (int i = 0; i < 1500; ++i) ex.Tick();
  EXPECT_NEAR(robot->FindObject("board")->body_pose.translation().z() - z0, 0.05, 0.005);
  ex.SetGripper(false);
  for (int i = 0; i < 4000; ++i) ex.Tick();
  EXPECT_EQ(robot->grasped(), "");
  // Fallen from the open fingers and at rest on the ground, on whichever side it landed.
  const TaskObject& board = *robot->FindObject("board");
  double lowest = 1e9;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c((i & 1 ? 1 : -1) * board.half_size.x(),
                            (i & 2 ? 1 : -1) * board.half_size.y(),
                            (i & 4 ? 1 : -1) * board.half_size.z());
    lowest = std::min(lowest, (board.body_pose * c).z());
  }
  EXPECT_NEAR(lowest, 0, 0.001);
  EXPECT_LT(board.body_pose.translation().z(), 0.5);
  EXPECT_LT(board.velocity.norm(), 0.01);
  EXPECT_TRUE(ex.robot().ReadState().wrist.force.isZero());
}

TEST(SimulatorTest, NothingToGraspClosesTheFingers) {
  SimulatedRobot sim(Chimp());
  sim.SetConfiguration(Home());
  sim.SetGripper(false);
  for (int i = 0; i < 600; ++i) sim.Step();
  EXPECT_NEAR(sim.ReadState().q[7], 0.05, 1e-9);
  sim.SetGripper(true);
  for (int i = 0; i < 600; ++i) sim.Step();
  EXPECT_NEAR(sim.ReadState().q[7], 0.0, 1e-9);
  EXPECT_FALSE(sim.ReadState().holding);
}

TEST(SimulatorTest, ModelErrorMovesTheTrueValve) {
  SimulatedRobot sim(Chimp());
  sim.LoadScene(
      world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene"));
  sim.LoadScene(world::Scene::FromFile(std::string(JIG_SOURCE_DIR) + "/config/scenes/door.scene"));
  ASSERT_NE(sim.FindObject("lever_valve"), nullptr);
  ASSERT_NE(sim.FindObject("door"), nullptr);
  EXPECT_TRUE(sim.FindObject("door")->latched);
  EXPECT_NEAR(sim.FindObject("door")->latch_turn, M_PI / 4, 1e-12);
  EXPECT_NEAR(sim.FindObject("lever_valve")->joints[0].upper, M_PI / 2, 1e-12);
  const Eigen::Isometry3d e(Eigen::Translation3d(0, 0.01, 0));
  sim.SetModelError("lever_valve", e);
  const TaskObject* v = sim.FindObject("lever_valve");
  EXPECT_LT((v->TruePose().translation() - v->nominal.translation()).norm() - 0.01, 1e-12);
  EXPECT_THROW(sim.SetModelError("nope", e), std::invalid_argument);
}

TEST(SimulatorTest, StepsFasterThanRealTime) {
  SimulatedRobot sim(Chimp());
  sim.LoadScene(testing::LeverScene());
  sim.SetConfiguration(Home());
  const int n = 20000;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) sim.Step();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("simulator: %.0f steps/s (%.0fx real time)\n", n / s, n * 1e-3 / s);
  EXPECT_GT(n / s, 1000.0);
}

}  // namespace
}  // namespace jig::execution
