// The valve turn of a real plan on the simulated robot, with a model error between
// the Axis fixture and the true valve, under both controllers.

#include <gtest/gtest.h>
#include <jig/execution/executor.h>
#include <jig/execution/simulator.h>

#include <cmath>
#include <cstdio>

#include "execution_test_util.h"

namespace jig::execution {
namespace {

using testing::Chimp;
using testing::Home;

struct TurnOutcome {
  double peak_force = 0;   // N, during the turn
  double valve_angle = 0;  // rad reached
  bool grasped = false;
  std::vector<ExecutorEvent> events;
};

void TickUntilIdle(Executor& ex, double max_s) {
  for (int i = 0; i < max_s * 1000 && ex.busy(); ++i) ex.Tick();
}

// 1 cm off the axis in the handle plane and 3 degrees of tilt, in the valve frame.
core::Pose ModelError() {
  core::Pose e;
  e.position = Eigen::Vector3d(0, 0.01, 0);
  e.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(3 * M_PI / 180, Eigen::Vector3d::UnitY()));
  return e;
}

TurnOutcome RunTurn(const std::string& controller, const core::Pose& error) {
  const plan::PlanResult& plan = testing::ValvePlan();
  EXPECT_TRUE(plan.ok()) << plan.reason;
  TurnOutcome out;
  if (!plan.ok()) return out;
  auto sim = std::make_unique<SimulatedRobot>(Chimp());
  sim->LoadScene(testing::LeverScene());
  sim->SetModelError("lever", error.ToIsometry());
  sim->SetConfiguration(Home());
  SimulatedRobot* robot = sim.get();
  ExecutorOptions options;
  options.limits.max_force = 1e9;  // measure, do not stop
  options.limits.max_torque = 1e9;
  Executor ex(Chimp(), std::move(sim), options);
  ex.SetFixtures(testing::LeverStore().all());
  ex.SetGripper(false);
  for (int i = 0; i < 600; ++i) ex.Tick();
  ex.Enqueue("valve", plan.segments[0]);
  ex.Enqueue("valve", plan.segments[1]);
  ex.Run();
  TickUntilIdle(ex, 30);
  ex.SetGripper(true);
  for (int i = 0; i < 700; ++i) ex.Tick();
  out.grasped = robot->grasped() == "lever";
  plan::Segment turn = plan.segments[2];
  turn.controller = controller;
  ex.Enqueue("valve", turn);
  ex.Run();
  TickUntilIdle(ex, 30);
  out.peak_force = ex.peak_wrench().force.norm();
  out.valve_angle = robot->ObjectAngle("lever");
  out.events = ex.events();
  return out;
}

TEST(ValveTurnTest, ForceControllerFightsTheModelErrorFarLessThanJointTracking) {
  const TurnOutcome joint = RunTurn("joint", ModelError());
  const TurnOutcome force = RunTurn("workspace_force", ModelError());
  std::printf(
      "valve turn, 1 cm / 3 deg model error: joint tracking peak %.1f N, valve %.1f deg; "
      "workspace force peak %.1f N, valve %.1f deg\n",
      joint.peak_force, joint.valve_angle * 180 / M_PI, force.peak_force,
      force.valve_angle * 180 / M_PI);
  for (const auto& e : force.events) {
    if (e.kind == ExecutorEvent::Kind::kSegmentRefused) ADD_FAILURE() << e.text;
  }
  ASSERT_TRUE(joint.grasped);
  ASSERT_TRUE(force.grasped);
  EXPECT_LT(force.peak_force, joint.peak_force / 3);
  EXPECT_GT(joint.peak_force, 50);
  // Both turn the valve most of the way (the true axis is off, so not exactly 90).
  EXPECT_NEAR(force.valve_angle, M_PI / 2, 10 * M_PI / 180);
  EXPECT_NEAR(joint.valve_angle, M_PI / 2, 10 * M_PI / 180);
}

TEST(ValveTurnTest, WithoutModelErrorJointTrackingTurnsTheValveGently) {
  const TurnOutcome joint = RunTurn("joint", core::Pose::Identity());
  std::printf("valve turn, no model error: joint tracking peak %.1f N, valve %.1f deg\n",
              joint.peak_force, joint.valve_angle * 180 / M_PI);
  ASSERT_TRUE(joint.grasped);
  EXPECT_NEAR(joint.valve_angle, M_PI / 2, 3 * M_PI / 180);
}

}  // namespace
}  // namespace jig::execution
