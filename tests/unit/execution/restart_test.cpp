// An executor restarted from its saved state: the simulated robot and the valve stand where
// they were, at rest, and no segment that started before runs again.

#include <gtest/gtest.h>
#include <jig/execution/executor.h>
#include <jig/execution/simulator.h>
#include <support/expect_throw_message.h>

#include <memory>
#include <string>
#include <vector>

#include "execution_test_util.h"

namespace jig::execution {
namespace {

using testing::Chimp;
using testing::Home;

std::unique_ptr<SimulatedRobot> LeverRobot() {
  auto sim = std::make_unique<SimulatedRobot>(Chimp());
  sim->LoadScene(testing::LeverScene());
  sim->SetConfiguration(Home());
  return sim;
}

std::vector<std::string> IdsOf(const std::vector<ExecutorEvent>& events, ExecutorEvent::Kind k) {
  std::vector<std::string> ids;
  for (const auto& e : events) {
    if (e.kind == k) ids.push_back(e.segment_id);
  }
  return ids;
}

TEST(RestartTest, ARestoredExecutorStandsWhereItStoppedAndRunsNoSegmentAgain) {
  const plan::PlanResult& plan = testing::ValvePlan();
  ASSERT_TRUE(plan.ok()) << plan.reason;
  auto first_sim = LeverRobot();
  SimulatedRobot* first = first_sim.get();
  Executor ex(Chimp(), std::move(first_sim));
  ex.SetFixtures(testing::LeverStore().all());
  ex.Enqueue("valve", plan.segments[0]);
  ex.Enqueue("valve", plan.segments[1]);
  ex.Run();
  for (int i = 0; i < 30000 && ex.busy(); ++i) ex.Tick();
  ex.SetGripper(true);
  for (int i = 0; i < 700; ++i) ex.Tick();
  ASSERT_EQ(first->grasped(), "lever");
  // Killed half a second into the turn.
  ex.Enqueue("valve", plan.segments[2]);
  ex.Run();
  for (int i = 0; i < 500; ++i) ex.Tick();
  ASSERT_EQ(ex.active_id(), "valve/2");
  const std::string saved = first->SaveState();
  const std::vector<std::string> started = ex.started();
  EXPECT_EQ(started, (std::vector<std::string>{"valve/0", "valve/1", "valve/2"}));
  const double angle = first->ObjectAngle("lever");
  ASSERT_GT(std::abs(angle), 0.01) << "the valve has not turned yet";

  auto second_sim = LeverRobot();
  second_sim->RestoreState(saved);
  SimulatedRobot* second = second_sim.get();
  EXPECT_EQ(second->ReadState().q, first->ReadState().q);
  EXPECT_EQ(second->ReadState().time, first->ReadState().time);
  EXPECT_EQ(second->ObjectAngle("lever"), angle);
  EXPECT_EQ(second->grasped(), "lever");
  EXPECT_TRUE(second->ReadState().gripper_closed);
  EXPECT_EQ(second->ReadState().qd.norm(), 0.0);
  EXPECT_EQ(second->SaveState(), saved);

  Executor again(Chimp(), std::move(second_sim));
  again.SetFixtures(testing::LeverStore().all());
  again.RestoreStarted(started, "valve/2");
  // Whoever waits for the turn hears that it was cut short.
  const auto stopped = IdsOf(again.events(), ExecutorEvent::Kind::kStopped);
  ASSERT_EQ(stopped, std::vector<std::string>{"valve/2"});
  EXPECT_EQ(again.events().back().text,
            "cut short: the executor restarted while it ran (the robot stopped where it was, "
            "the segment does not run again; plan from here)");
  // The same plan sent again runs nothing that ran; its last step is new.
  for (const auto& segment : plan.segments) again.Enqueue("valve", segment);
  EXPECT_EQ(IdsOf(again.events(), ExecutorEvent::Kind::kDuplicate),
            (std::vector<std::string>{"valve/0", "valve/1", "valve/2"}));
  for (const auto& e : again.events()) {
    if (e.kind == ExecutorEvent::Kind::kDuplicate) {
      EXPECT_EQ(e.text, "segment ran before the executor restarted: ignored");
    }
  }
  EXPECT_EQ(again.queue_size(), 1u);
  // Holding, the robot stays where it stopped and the valve where it was.
  for (int i = 0; i < 1000; ++i) again.Tick();
  EXPECT_LT((second->ReadState().q - first->ReadState().q).norm(), 2e-3);
  EXPECT_NEAR(second->ObjectAngle("lever"), angle, 2e-3);
  EXPECT_TRUE(IdsOf(again.events(), ExecutorEvent::Kind::kSegmentStarted).empty());
}

TEST(RestartTest, AStateThatDoesNotFitIsRefusedAndChangesNothing) {
  auto sim = LeverRobot();
  const std::string before = sim->SaveState();
  const std::string error = jig::test::ErrorOf([&] { sim->RestoreState("{\"time\": 1}"); });
  EXPECT_EQ(error.rfind("simulator state: ", 0), 0u) << error;
  EXPECT_NE(error.find("'q'"), std::string::npos) << error;
  // The same robot in another scene: no lever there.
  SimulatedRobot empty(Chimp());
  EXPECT_THROW_MESSAGE(empty.RestoreState(before),
                       "simulator state: 1 task objects for a scene of 0");
  EXPECT_EQ(sim->SaveState(), before);
}

}  // namespace
}  // namespace jig::execution
