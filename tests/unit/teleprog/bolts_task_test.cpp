#include <gtest/gtest.h>
#include <jig/teleprog/bolts_task.h>

namespace jig::teleprog {
namespace {

TEST(BoltsTaskTest, TeleprogrammingDetectsTheMisplacedHoleRecoversAndScoresFull) {
  const BoltsRunResult r = RunBolts({});
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(r.points, 3);
  EXPECT_EQ(r.max_points, 3);
  EXPECT_EQ(r.errors_injected, 1);
  ASSERT_EQ(r.errors_detected, 1);
  EXPECT_EQ(r.errors[0].cause, "missed the hole: the bolt is pushing on the surface");
  EXPECT_EQ(r.errors[0].state, "inserting");
  EXPECT_EQ(r.errors[0].commands_after_faulty, 0);
  EXPECT_GT(r.withdrawn, 0);  // what the operator did after the failing insertion
  EXPECT_LE(r.max_command_bytes, 128);
  EXPECT_LT(r.link_use, 0.5);
  EXPECT_EQ(r.score, (std::vector<std::string>{"Hole1: bolt removed", "Hole2: bolt removed",
                                               "Hole3: bolt inserted"}));
}

TEST(BoltsTaskTest, MoveAndWaitDoesTheSameTaskSlower) {
  const BoltsRunResult fast = RunBolts({});
  BoltsRunOptions o;
  o.move_and_wait = true;
  const BoltsRunResult slow = RunBolts(o);
  ASSERT_TRUE(slow.completed);
  EXPECT_EQ(slow.points, 3);
  EXPECT_EQ(slow.errors_detected, 1);
  EXPECT_EQ(slow.withdrawn, 0);  // nothing was in flight when the error came
  // Every step waits a round trip of 10 s.
  EXPECT_GT(slow.task_s, fast.task_s + 10 * 10);
}

TEST(BoltsTaskTest, ConservativenessCatchesASeizedBoltRightAfterTheUnscrew) {
  BoltsRunOptions o;
  o.layout.stuck_hole = "Hole2";
  const BoltsRunResult level0 = RunBolts(o);
  ASSERT_TRUE(level0.completed);
  EXPECT_EQ(level0.errors_injected, 2);
  EXPECT_EQ(level0.errors_detected, 1);  // the seized bolt goes unnoticed
  EXPECT_EQ(level0.points, 2);
  o.conservativeness = 1;
  const BoltsRunResult level1 = RunBolts(o);
  ASSERT_TRUE(level1.completed);
  ASSERT_EQ(level1.errors_detected, 2);
  EXPECT_EQ(level1.errors[1].cause, "the bolt did not come out: the socket is empty");
  EXPECT_EQ(level1.errors[1].commands_after_faulty, 1);  // the tap after the unscrew
  EXPECT_EQ(level1.points, 3);
  EXPECT_GT(level1.commands, level0.commands);
}

}  // namespace
}  // namespace jig::teleprog
