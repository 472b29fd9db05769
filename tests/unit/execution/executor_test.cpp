#include <fmt/format.h>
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
using Kind = ExecutorEvent::Kind;

const core::Author kBob{"bob", 2};

const plan::Segment& Seg(int i) { return testing::ValvePlan().segments.at(i); }

struct Rig {
  SimulatedRobot* sim = nullptr;
  std::unique_ptr<Executor> ex;
};

Rig MakeRig(ExecutorOptions options = {}, const std::string& scene = "") {
  auto sim = std::make_unique<SimulatedRobot>(Chimp());
  if (!scene.empty()) sim->LoadScene(world::Scene::FromString(scene, "test.scene"));
  sim->SetConfiguration(Home());
  Rig rig;
  rig.sim = sim.get();
  rig.ex = std::make_unique<Executor>(Chimp(), std::move(sim), options);
  rig.ex->SetFixtures(testing::LeverStore().all());
  // The operators' world map: what the simulator holds (the plans were made in free space).
  rig.ex->SetWorld(world::BuildOctree(
      scene.empty() ? world::Scene{} : world::Scene::FromString(scene, "test.scene")));
  return rig;
}

void TickUntilIdle(Executor& ex, double max_s = 30) {
  for (int i = 0; i < max_s * 1000 && ex.busy(); ++i) ex.Tick();
}

std::vector<ExecutorEvent> OfKind(const Executor& ex, Kind kind) {
  std::vector<ExecutorEvent> out;
  for (const auto& e : ex.events()) {
    if (e.kind == kind) out.push_back(e);
  }
  return out;
}

double ArmDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a.head(7) - b.head(7)).norm();
}

class ExecutorTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(testing::ValvePlan().ok()) << testing::ValvePlan().reason; }
};

TEST_F(ExecutorTest, RunsASegmentToItsEnd) {
  Rig rig = MakeRig();
  EXPECT_TRUE(rig.ex->Enqueue("p1", Seg(0)));
  rig.ex->Run();
  TickUntilIdle(*rig.ex);
  EXPECT_LT(ArmDistance(rig.ex->robot().ReadState().q, Seg(0).waypoints.back()), 0.01);
  ASSERT_EQ(OfKind(*rig.ex, Kind::kSegmentStarted).size(), 1u);
  ASSERT_EQ(OfKind(*rig.ex, Kind::kSegmentEnded).size(), 1u);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kSegmentEnded)[0].segment_id, "p1/0");
  EXPECT_EQ(OfKind(*rig.ex, Kind::kSegmentStarted)[0].text, "joint");
}

TEST_F(ExecutorTest, DuplicateSegmentDeliveryMovesOnce) {
  Rig rig = MakeRig();
  // Two segments: to the pregrasp, then back to the start (the reverse).
  plan::Segment back = Seg(0);
  back.step = 1;
  std::reverse(back.waypoints.begin(), back.waypoints.end());
  EXPECT_TRUE(rig.ex->Enqueue("p1", Seg(0)));
  EXPECT_FALSE(rig.ex->Enqueue("p1", Seg(0)));  // delivered twice before it ran
  rig.ex->Run();
  TickUntilIdle(*rig.ex);
  const Eigen::VectorXd after = rig.ex->robot().ReadState().q;
  EXPECT_LT(ArmDistance(after, Seg(0).waypoints.back()), 0.01);
  EXPECT_FALSE(rig.ex->Enqueue("p1", Seg(0)));  // and again after it ran
  rig.ex->Run();
  TickUntilIdle(*rig.ex);
  for (int i = 0; i < 200; ++i) rig.ex->Tick();
  EXPECT_LT(ArmDistance(rig.ex->robot().ReadState().q, after), 1e-3);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kSegmentStarted).size(), 1u);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kDuplicate).size(), 2u);
}

TEST_F(ExecutorTest, RefusesASegmentWhoseFixtureWasDeletedAndDropsTheRestOfItsPlan) {
  Rig rig = MakeRig();
  core::FixtureStore store = testing::LeverStore();
  store.Apply(store.PrepareDelete(kBob, "Valve"));
  rig.ex->SetFixtures(store.all());
  for (int i = 0; i < 4; ++i) rig.ex->Enqueue("p1", Seg(i));
  rig.ex->Run();
  TickUntilIdle(*rig.ex);
  // Steps 1 and 2 do not use the Valve; step 3 (the turn) does.
  const auto refused = OfKind(*rig.ex, Kind::kSegmentRefused);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].segment_id, "p1/2");
  EXPECT_EQ(refused[0].text,
            "fixture 'Valve' was deleted after the plan (revision 1) (1 later segments of plan "
            "'p1' dropped)");
  EXPECT_EQ(rig.ex->queue_size(), 0u);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kSegmentEnded).size(), 2u);
}

TEST_F(ExecutorTest, RefusesAFixtureMovedBeyondTheTolerance) {
  Rig rig = MakeRig();
  core::FixtureStore store = testing::LeverStore();
  for (const char* name : {"Handle", "Valve"}) {
    core::Pose p = store.all().at(name).pose;
    p.position.y() += 0.042;
    store.Apply(store.PrepareSet(kBob, name, {}, p));
  }
  rig.ex->SetFixtures(store.all());
  rig.ex->Enqueue("p1", Seg(0));
  rig.ex->Run();
  TickUntilIdle(*rig.ex);
  const auto refused = OfKind(*rig.ex, Kind::kSegmentRefused);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].text,
            "fixture 'Handle' moved 4.2 cm / 0.0\u00b0 since revision 1 (now revision 2): beyond "
            "the 2 cm / 3\u00b0 tolerance");
  EXPECT_LT(ArmDistance(rig.ex->robot().ReadState().q, Home()), 1e-3);  // did not move
}

TEST_F(ExecutorTest, AdjustsForAFixtureMovedWithinTheToleranceAndEndsNearTheMovedGoal) {
  Rig rig = MakeRig();
  core::FixtureStore store = testing::LeverStore();
  const Eigen::Vector3d shift(0.01, 0.012, -0.008);
  for (const char* name : {"Handle", "Valve"}) {
    core::Pose p = store.all().at(name).pose;
    p.position += shift;
    store.Apply(store.PrepareSet(kBob, name, {}, p));
  }
  rig.ex->SetFixtures(store.all());
  rig.ex->Enqueue("p1", Seg(0));
  rig.ex->Enqueue("p1", Seg(1));
  rig.ex->Run();
  TickUntilIdle(*rig.ex);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kSegmentAdjusted).size(), 2u);
  ASSERT_EQ(OfKind(*rig.ex, Kind::kSegmentEnded).size(), 2u);
  const core::Pose planned = jig::test::TcpPose(Seg(1).waypoints.back());
  const core::Pose reached = rig.ex->robot().ReadState().tcp;
  EXPECT_LT((reached.position - (planned.position + shift)).norm(), 0.003)
      << "reached " << reached.ToShortString() << ", planned " << planned.ToShortString();
}

// The lever fixtures moved by `shift`, within the tolerance.
core::FixtureMap ShiftedLever(const Eigen::Vector3d& shift) {
  core::FixtureStore store = testing::LeverStore();
  for (const char* name : {"Handle", "Valve"}) {
    core::Pose p = store.all().at(name).pose;
    p.position += shift;
    store.Apply(store.PrepareSet(kBob, name, {}, p));
  }
  return store.all();
}

TEST_F(ExecutorTest, AnAdjustedSegmentWithoutAWorldMapIsRefused) {
  Rig rig = MakeRig();
  rig.ex->SetWorld(nullptr);
  rig.ex->SetFixtures(ShiftedLever(Eigen::Vector3d(0.01, 0, 0)));
  rig.ex->Enqueue("p1", Seg(0));
  rig.ex->Run();
  TickUntilIdle(*rig.ex);
  const auto refused = OfKind(*rig.ex, Kind::kSegmentRefused);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].text,
            "segment 1 was adjusted for moved fixtures and the executor has no world map to "
            "check it against");
  EXPECT_LT(ArmDistance(rig.ex->robot().ReadState().q, Home()), 1e-3);
}

TEST_F(ExecutorTest, AnAdjustedSegmentIsCheckedAgainstTheWorldMapAndRefusedWhereItCollides) {
  // A 5 cm block where the gripper passes half way to the pregrasp: the world map
  // has it (the plan was made without it), so the adjusted motion hits it.
  const plan::Segment& seg = Seg(0);
  const Eigen::VectorXd mid = 0.5 * (seg.waypoints.front() + seg.waypoints.back());
  const Eigen::VectorXd at =
      seg.waypoints.size() == 2 ? mid : seg.waypoints[seg.waypoints.size() / 2];
  const Eigen::Vector3d p = jig::test::TcpPose(at).position;
  Rig rig = MakeRig({}, fmt::format("box block pose=\"{} {} {} 0 0 0\" size=\"0.05 0.05 0.05\"\n",
                                    p.x(), p.y(), p.z()));
  rig.ex->SetFixtures(ShiftedLever(Eigen::Vector3d(0.01, 0, 0)));
  rig.ex->Enqueue("p1", seg);
  rig.ex->Run();
  TickUntilIdle(*rig.ex);
  const auto refused = OfKind(*rig.ex, Kind::kSegmentRefused);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].text.rfind("adjusted segment 1 collides between waypoints ", 0), 0u)
      << refused[0].text;
  EXPECT_NE(refused[0].text.find(" with world at "), std::string::npos) << refused[0].text;
  EXPECT_NE(refused[0].text.find("checked every 1.0 cm)"), std::string::npos) << refused[0].text;
  EXPECT_TRUE(OfKind(*rig.ex, Kind::kSegmentStarted).empty());
  EXPECT_LT(ArmDistance(rig.ex->robot().ReadState().q, Home()), 1e-3);
}

TEST_F(ExecutorTest, TeleoperationInterruptsARunningTrajectory) {
  Rig rig = MakeRig();
  rig.ex->Enqueue("p1", Seg(0));
  rig.ex->Enqueue("p1", Seg(1));
  rig.ex->Run();
  // Late in the first segment (away from the straight-up start, a singularity).
  for (int i = 0; i < 2000; ++i) rig.ex->Tick();
  ASSERT_EQ(rig.ex->state(), Executor::State::kExecuting);
  const core::Pose at = rig.ex->robot().ReadState().tcp;
  rig.ex->Teleop(Eigen::Vector3d(0, 0, 0.03));
  EXPECT_EQ(rig.ex->mode(), Mode::kTel);
  EXPECT_EQ(rig.ex->state(), Executor::State::kIdle);
  const auto stopped = OfKind(*rig.ex, Kind::kStopped);
  ASSERT_EQ(stopped.size(), 1u);
  EXPECT_EQ(stopped[0].segment_id, "p1/0");
  EXPECT_EQ(stopped[0].text, "interrupted by a change to Tel");
  ASSERT_EQ(OfKind(*rig.ex, Kind::kModeChanged).size(), 1u);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kModeChanged)[0].text, "Trj -> Tel");
  // 3 cm at 0.1 m/s: 0.3 s, then it settles there; the queue does not resume.
  for (int i = 0; i < 800; ++i) rig.ex->Tick();
  const core::Pose now = rig.ex->robot().ReadState().tcp;
  EXPECT_NEAR(now.position.z() - at.position.z(), 0.03, 0.005);
  EXPECT_LT((now.position - at.position).head<2>().norm(), 0.01);
  EXPECT_EQ(rig.ex->queue_size(), 1u);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kSegmentStarted).size(), 1u);
}

TEST_F(ExecutorTest, EmergencyStopStopsAtOnce) {
  Rig rig = MakeRig();
  rig.ex->Enqueue("p1", Seg(0));
  rig.ex->Run();
  for (int i = 0; i < 400; ++i) rig.ex->Tick();
  const Eigen::VectorXd moving = rig.ex->robot().ReadState().qd;
  ASSERT_GT(moving.norm(), 0.05);
  rig.ex->EStop();
  const Eigen::VectorXd q = rig.ex->robot().ReadState().q;
  for (int i = 0; i < 500; ++i) rig.ex->Tick();
  EXPECT_EQ(rig.ex->robot().ReadState().q, q);
  EXPECT_EQ(rig.ex->state(), Executor::State::kEStopped);
  const auto estop = OfKind(*rig.ex, Kind::kEStop);
  ASSERT_EQ(estop.size(), 1u);
  EXPECT_EQ(estop[0].text, "emergency stop: segment p1/0 aborted");
  rig.ex->Run();  // refused while stopped
  rig.ex->Teleop(Eigen::Vector3d(0.1, 0, 0));
  for (int i = 0; i < 200; ++i) rig.ex->Tick();
  EXPECT_EQ(rig.ex->robot().ReadState().q, q);
  rig.ex->ReleaseEStop();
  for (int i = 0; i < 200; ++i) rig.ex->Tick();
  EXPECT_LT(ArmDistance(rig.ex->robot().ReadState().q, q), 1e-3);  // holds, no jump
}

TEST_F(ExecutorTest, PauseHoldsAndResumeFinishes) {
  Rig rig = MakeRig();
  rig.ex->Enqueue("p1", Seg(0));
  rig.ex->Run();
  for (int i = 0; i < 300; ++i) rig.ex->Tick();
  rig.ex->Pause();
  for (int i = 0; i < 300; ++i) rig.ex->Tick();
  const Eigen::VectorXd q = rig.ex->robot().ReadState().q;
  for (int i = 0; i < 300; ++i) rig.ex->Tick();
  EXPECT_LT(ArmDistance(rig.ex->robot().ReadState().q, q), 1e-3);
  EXPECT_EQ(rig.ex->state(), Executor::State::kPaused);
  rig.ex->Resume();
  TickUntilIdle(*rig.ex);
  EXPECT_LT(ArmDistance(rig.ex->robot().ReadState().q, Seg(0).waypoints.back()), 0.01);
}

TEST_F(ExecutorTest, StepRunsOneSegmentThenWaits) {
  Rig rig = MakeRig();
  rig.ex->Enqueue("p1", Seg(0));
  rig.ex->Enqueue("p1", Seg(1));
  rig.ex->Step();
  TickUntilIdle(*rig.ex);
  for (int i = 0; i < 300; ++i) rig.ex->Tick();
  EXPECT_EQ(OfKind(*rig.ex, Kind::kSegmentEnded).size(), 1u);
  EXPECT_EQ(rig.ex->queue_size(), 1u);
  rig.ex->Step();
  TickUntilIdle(*rig.ex);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kSegmentEnded).size(), 2u);
}

TEST_F(ExecutorTest, PreviewRunsOnACopy) {
  Rig rig = MakeRig();
  PreviewResult p = rig.ex->Preview(Seg(0));
  EXPECT_TRUE(p.ok) << p.reason;
  const core::Pose planned = jig::test::TcpPose(Seg(0).waypoints.back());
  EXPECT_LT((p.tcp.position - planned.position).norm(), 0.005);
  EXPECT_GT(p.duration, Seg(0).duration() - 0.01);
  EXPECT_LT(ArmDistance(rig.ex->robot().ReadState().q, Home()), 1e-9);
  EXPECT_TRUE(rig.ex->events().empty());
  // A preview can be enqueued afterwards: it was not seen.
  EXPECT_TRUE(rig.ex->Enqueue("p1", Seg(0)));
}

// The true lever 1 cm off its fixture, reached by segments 0 and 1 and grasped.
void GraspTheLeverThatIsOffItsFixture(Rig& rig) {
  core::Pose error;
  error.position = Eigen::Vector3d(0, 0.01, 0);
  rig.sim->SetModelError("lever", error.ToIsometry());
  rig.ex->SetGripper(false);
  for (int i = 0; i < 600; ++i) rig.ex->Tick();
  rig.ex->Enqueue("p1", Seg(0));
  rig.ex->Enqueue("p1", Seg(1));
  rig.ex->Run();
  TickUntilIdle(*rig.ex);
  rig.ex->SetGripper(true);
  for (int i = 0; i < 700; ++i) rig.ex->Tick();
  ASSERT_EQ(rig.sim->grasped(), "lever");
}

TEST_F(ExecutorTest, WrenchLimitStopsTheRobotWithTheMeasuredWrench) {
  ExecutorOptions options;
  options.limits.max_force = 80;
  Rig rig = MakeRig(options, testing::LeverScene().objects.empty()
                                 ? ""
                                 : "valve lever pose=\"0.95 -0.3 1.0 -90deg 0 -90deg\" kind=lever "
                                   "handle_length=0.25 stops=\"-10deg 110deg\"\n");
  ASSERT_NO_FATAL_FAILURE(GraspTheLeverThatIsOffItsFixture(rig));
  plan::Segment turn = Seg(2);
  turn.controller = "joint";  // the wrong controller for a closed chain
  rig.ex->Enqueue("p1", turn);
  rig.ex->Run();
  TickUntilIdle(*rig.ex);
  const auto stopped = OfKind(*rig.ex, Kind::kStopped);
  ASSERT_EQ(stopped.size(), 1u);
  EXPECT_EQ(stopped[0].segment_id, "p1/2");
  EXPECT_EQ(stopped[0].text.rfind("wrench limit: ", 0), 0u) << stopped[0].text;
  EXPECT_GT(stopped[0].wrench.force.norm(), 80);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kSegmentEnded).size(), 2u);
}

// The preview has what operators have: the robot's own state, the fixtures and the world
// map. The true lever (1 cm off its fixture) would stop this turn by the wrench limit; the
// preview knows nothing of it, and says so by running the turn in free space.
TEST_F(ExecutorTest, PreviewRunsOnTheOperatorsModelNotOnTheTruth) {
  ExecutorOptions options;
  options.limits.max_force = 80;
  Rig rig = MakeRig(options,
                    "valve lever pose=\"0.95 -0.3 1.0 -90deg 0 -90deg\" kind=lever "
                    "handle_length=0.25 stops=\"-10deg 110deg\"\n");
  ASSERT_NO_FATAL_FAILURE(GraspTheLeverThatIsOffItsFixture(rig));
  plan::Segment turn = Seg(2);
  turn.controller = "joint";
  const std::size_t events = rig.ex->events().size();
  const PreviewResult p = rig.ex->Preview(turn);
  EXPECT_TRUE(p.ok) << p.reason;
  EXPECT_LT(p.peak.force.norm(), 80);
  // The real robot still holds the true lever, which the preview did not touch.
  EXPECT_EQ(rig.sim->grasped(), "lever");
  EXPECT_EQ(rig.ex->events().size(), events);
  // The robot-only model has no task objects to grasp.
  const auto robot_only = rig.sim->CloneRobotOnly();
  ASSERT_NE(robot_only, nullptr);
  EXPECT_FALSE(robot_only->ReadState().holding);
  EXPECT_TRUE(dynamic_cast<const SimulatedRobot&>(*robot_only).objects().empty());
  // On the robot itself the same turn meets the true lever.
  rig.ex->Enqueue("p1", turn);
  rig.ex->Run();
  TickUntilIdle(*rig.ex);
  ASSERT_EQ(OfKind(*rig.ex, Kind::kStopped).size(), 1u);
}

TEST_F(ExecutorTest, DrivesTheBaseAtABoundedSpeed) {
  Rig rig = MakeRig();
  rig.ex->Drive(Eigen::Vector3d(0.3, 0, 0));
  EXPECT_EQ(rig.ex->mode(), Mode::kDrv);
  for (int i = 0; i < 500; ++i) rig.ex->Tick();
  const double half = rig.ex->robot().ReadState().base.position.x();
  EXPECT_NEAR(half, 0.15, 0.01);  // 0.3 m/s for 0.5 s
  for (int i = 0; i < 3000; ++i) rig.ex->Tick();
  EXPECT_NEAR(rig.ex->robot().ReadState().base.position.x(), 0.3, 1e-3);
}

// Every teleop or drive command is acknowledged with motion_started, and the
// motion's end with motion_ended (what `wait motion` and the time breakdown use).
TEST_F(ExecutorTest, ReportsTheStartAndEndOfEachMotion) {
  Rig rig = MakeRig();
  rig.ex->Drive(Eigen::Vector3d(0.1, 0, 0));
  rig.ex->Drive(Eigen::Vector3d(0.1, 0, 0));  // extends the motion under way
  for (int i = 0; i < 3000; ++i) rig.ex->Tick();
  ASSERT_EQ(OfKind(*rig.ex, Kind::kMotionStarted).size(), 2u);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kMotionStarted)[0].text, "drive");
  ASSERT_EQ(OfKind(*rig.ex, Kind::kMotionEnded).size(), 1u);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kMotionEnded)[0].text, "drive");
  EXPECT_NEAR(rig.ex->robot().ReadState().base.position.x(), 0.2, 1e-3);
  rig.ex->Teleop(Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d::Zero());
  for (int i = 0; i < 2000; ++i) rig.ex->Tick();
  ASSERT_EQ(OfKind(*rig.ex, Kind::kMotionEnded).size(), 2u);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kMotionEnded)[1].text, "teleop");
  EXPECT_STREQ(EventKindName(Kind::kMotionStarted), "motion_started");
  EXPECT_STREQ(EventKindName(Kind::kCommand), "command");
}

TEST_F(ExecutorTest, RecordsACommandWithTypedFieldsAndAText) {
  Rig rig = MakeRig();
  std::vector<ExecutorEvent> seen;
  rig.ex->SetEventCallback([&](const ExecutorEvent& e) { seen.push_back(e); });
  rig.ex->NoteCommand("execute", "ana", "P1", 2, 1.234);
  rig.ex->NoteCommand("pause", "bob", "", -1, 0);
  const auto commands = OfKind(*rig.ex, Kind::kCommand);
  ASSERT_EQ(commands.size(), 2u);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].command, "execute");
  EXPECT_EQ(seen[0].operator_name, "ana");
  EXPECT_EQ(seen[0].plan_id, "P1");
  EXPECT_EQ(seen[0].step, 2);
  EXPECT_DOUBLE_EQ(seen[0].delay_ms, 1.234);
  EXPECT_EQ(seen[0].text, "execute P1 from ana, 1.23 ms after it was sent");
  EXPECT_EQ(commands[1].text, "pause from bob, 0.00 ms after it was sent");
  EXPECT_EQ(commands[1].step, -1);
  EXPECT_TRUE(commands[1].plan_id.empty());
}

// A closed-chain segment with nothing in the hand: the grasp missed (the object
// is not where its fixture says). It is refused before the arm moves.
TEST_F(ExecutorTest, RefusesAClosedChainSegmentWhenTheGraspMissed) {
  Rig rig = MakeRig();
  const plan::Segment& turn = Seg(2);
  ASSERT_EQ(turn.controller, "workspace_force");
  rig.sim->SetConfiguration(turn.waypoints.front());
  ASSERT_FALSE(rig.ex->robot().ReadState().holding);
  const Eigen::VectorXd before = rig.ex->robot().ReadState().q;
  EXPECT_TRUE(rig.ex->Enqueue("p1", turn));
  rig.ex->Run();
  TickUntilIdle(*rig.ex);
  ASSERT_EQ(OfKind(*rig.ex, Kind::kSegmentRefused).size(), 1u);
  EXPECT_EQ(OfKind(*rig.ex, Kind::kSegmentRefused)[0].text,
            "the gripper holds nothing for this closed-chain segment (fixture 'Valve'): the grasp "
            "missed, the object "
            "is not where its fixture says");
  EXPECT_TRUE(OfKind(*rig.ex, Kind::kSegmentStarted).empty());
  EXPECT_LT(ArmDistance(rig.ex->robot().ReadState().q, before), 5e-3);  // the hold's sag only
}

}  // namespace
}  // namespace jig::execution
