#include <gtest/gtest.h>
#include <jig/teleprog/bolts_task.h>
#include <jig/teleprog/cause_table.h>
#include <jig/teleprog/remote_site.h>

namespace jig::teleprog {
namespace {

class RemoteTest : public ::testing::Test {
 protected:
  RemoteTest() : site_(layout_.TrueHoles(), layout_.site), remote_(&site_) {
    site_.Place({0.85, -0.15, 0.40}, false);
    for (const auto& h : layout_.holes)
      remote_.SetFeature(h.name, Eigen::Isometry3d(Eigen::Translation3d(h.position)));
  }
  Command Guarded(std::uint32_t id, const std::string& hole, double from, double expect) {
    Command c;
    c.id = id;
    c.seq = static_cast<std::uint16_t>(id);
    c.type = CommandType::kGuardedMove;
    c.frame = LabelRef::Fixture(hole);
    c.target = {0, 0, from};
    c.direction = {0, 0, -1};
    c.contact = {expect - 0.006, expect + 0.006};
    c.expect.contact = Expectations::Contact::kMake;
    for (auto& r : c.expect.force) r = {-80, 80};
    c.expect.duration_s = 0.5;
    return c;
  }
  Command Move(std::uint32_t id, const LabelRef& frame, const Eigen::Vector3d& target) {
    Command c;
    c.id = id;
    c.seq = static_cast<std::uint16_t>(id);
    c.frame = frame;
    c.target = target;
    c.expect.contact = Expectations::Contact::kNone;
    for (auto& r : c.expect.force) r = {-20, 20};
    return c;
  }
  Command Wrench(std::uint32_t id, std::uint32_t contact) {
    Command c;
    c.id = id;
    c.seq = static_cast<std::uint16_t>(id);
    c.type = CommandType::kToolOn;
    c.frame = LabelRef::Contact(contact);
    c.expect.contact = Expectations::Contact::kKeep;
    c.expect.duration_s = 1.7;
    return c;
  }
  std::vector<Ack> RunUntilIdle(double max_s = 20) {
    std::vector<Ack> acks;
    for (int i = 0; i < max_s * 1000 && !(remote_.idle() && i > 0); ++i) {
      remote_.Step();
      for (const Ack& a : remote_.TakeAcks()) acks.push_back(a);
    }
    return acks;
  }

  BoltsLayout layout_ = DefaultBoltsLayout();
  BoltsSite site_;
  RemoteExecutor remote_;
};

TEST_F(RemoteTest, UnscrewsABoltWithGuardedCompliantCommands) {
  EXPECT_EQ(remote_.Submit(Guarded(1, "Hole1", 0.05, 0.05)).status, Ack::Status::kReceived);
  remote_.Submit(Wrench(2, 1));
  remote_.Submit(Move(3, LabelRef::Contact(1), {0, 0, 0.1}));
  const auto acks = RunUntilIdle();
  ASSERT_EQ(acks.size(), 3u);
  for (const Ack& a : acks) EXPECT_EQ(a.status, Ack::Status::kExecuted) << a.id;
  EXPECT_TRUE(acks[0].has_contact);
  EXPECT_NEAR(acks[0].contact.z(), 0.30, 0.001);
  EXPECT_FALSE(site_.hole("Hole1").has_bolt);
  EXPECT_TRUE(site_.carrying());
  EXPECT_NEAR(site_.tool().z(), 0.40, 0.003);
  EXPECT_EQ(remote_.started(), 3u);
}

TEST_F(RemoteTest, DuplicateDeliveryNeverRunsACommandTwice) {
  const Command down = Guarded(1, "Hole1", 0.05, 0.05);
  remote_.Submit(down);
  EXPECT_EQ(remote_.Submit(down).status, Ack::Status::kReceived);
  EXPECT_EQ(remote_.queued(), 1u);
  RunUntilIdle();
  // A late duplicate of a finished command is acknowledged with its outcome.
  const Ack again = remote_.Submit(down);
  EXPECT_EQ(again.status, Ack::Status::kExecuted);
  const Eigen::Vector3d where = site_.tool();
  RunUntilIdle(1);
  EXPECT_EQ(remote_.started(), 1u);
  EXPECT_NEAR((site_.tool() - where).norm(), 0, 0.001);
}

TEST_F(RemoteTest, MissedHoleIsDetectedPausesAndReportsWithTheCause) {
  // Carry a bolt over Hole3, which truly is 8 mm from where the model has it.
  site_.Place({0.95, 0.0, 0.40}, true);
  remote_.Submit(Move(1, LabelRef::Fixture("Hole3"), {0, 0, 0.06}));
  remote_.Submit(Guarded(2, "Hole3", 0.06, 0.04));
  remote_.Submit(Wrench(3, 2));
  const auto acks = RunUntilIdle(10);
  ASSERT_EQ(acks.size(), 2u);
  EXPECT_EQ(acks[0].status, Ack::Status::kExecuted);
  const Ack& fail = acks[1];
  EXPECT_EQ(fail.id, 2u);
  EXPECT_EQ(fail.status, Ack::Status::kFailed);
  EXPECT_EQ(fail.detection.kind, ErrorKind::kEarlyContact);
  EXPECT_EQ(fail.detection.DirectionText(), "-Z");
  EXPECT_NEAR(fail.detection.value, 0.02, 0.002);
  EXPECT_EQ(fail.state, BehaviourState::kInserting);
  EXPECT_EQ(CauseText(fail.cause), "missed the hole: the bolt is pushing on the surface");
  EXPECT_NEAR(fail.before.z(), 0.36, 0.003);
  EXPECT_NEAR(fail.after.z(), 0.34, 0.002);
  EXPECT_TRUE(remote_.paused());
  // Paused: the wrench does not run, and a command sent meanwhile is held.
  remote_.Submit(Move(4, LabelRef::Fixture("Hole3"), {0, 0, 0.1}));
  RunUntilIdle(2);
  EXPECT_EQ(remote_.started(), 2u);
  EXPECT_EQ(remote_.queued(), 2u);
  // Resuming from sequence 5 withdraws what was sent before the station knew.
  remote_.Resume(5);
  const auto withdrawn = remote_.TakeAcks();
  ASSERT_EQ(withdrawn.size(), 2u);
  EXPECT_EQ(withdrawn[0].status, Ack::Status::kWithdrawn);
  EXPECT_EQ(withdrawn[1].status, Ack::Status::kWithdrawn);
  EXPECT_EQ(remote_.Submit(Move(3, LabelRef::Fixture("Hole3"), {0, 0, 0.1})).status,
            Ack::Status::kWithdrawn);  // a late copy of a withdrawn id
  // With the fixture moved to the truth, the insertion goes in.
  remote_.SetFeature("Hole3",
                     Eigen::Isometry3d(Eigen::Translation3d(layout_.TrueHoles()[2].position)));
  remote_.Submit(Move(5, LabelRef::Fixture("Hole3"), {0, 0, 0.06}));
  remote_.Submit(Guarded(6, "Hole3", 0.06, 0.04));
  remote_.Submit(Wrench(7, 6));
  const auto redo = RunUntilIdle();
  ASSERT_EQ(redo.size(), 3u);
  for (const Ack& a : redo) EXPECT_EQ(a.status, Ack::Status::kExecuted) << a.id;
  EXPECT_TRUE(site_.hole("Hole3").has_bolt);
  EXPECT_NEAR(site_.hole("Hole3").bolt_out, 0, 1e-6);
}

TEST_F(RemoteTest, ACommandOnAContactThatNeverHappenedFailsWithTheReason) {
  remote_.Submit(Wrench(1, 99));
  const auto acks = RunUntilIdle(1);
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_EQ(acks[0].status, Ack::Status::kFailed);
  EXPECT_EQ(acks[0].detection.kind, ErrorKind::kUnknownLabel);
  EXPECT_EQ(CauseText(acks[0].cause),
            "the command refers to a contact that did not happen at the remote site");
  EXPECT_EQ(acks[0].detection.Text(), "the command's label is unknown at the remote site");
}

TEST_F(RemoteTest, CloseGripperChecksTheWidthOfTheCarriedBoltHead) {
  Command close;
  close.id = 1;
  close.seq = 1;
  close.type = CommandType::kCloseGripper;
  close.expect.gripper = {0.03, 0.04};
  close.expect.duration_s = 1;
  remote_.Submit(close);
  auto acks = RunUntilIdle(2);
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_EQ(acks[0].status, Ack::Status::kFailed);  // nothing in the socket: closed to 0
  EXPECT_EQ(acks[0].detection.kind, ErrorKind::kGripperWidth);
  EXPECT_EQ(CauseText(acks[0].cause),
            "nothing (or the wrong thing) between the fingers: the bolt is not in the socket");
}

}  // namespace
}  // namespace jig::teleprog
