#include <gtest/gtest.h>
#include <jig/teleprog/encoding.h>

#include "support/expect_throw_message.h"

namespace jig::teleprog {
namespace {

Command Guarded() {
  Command c;
  c.id = 4711;
  c.seq = 65000;
  c.type = CommandType::kGuardedMove;
  c.frame = LabelRef::Fixture("Hole3");
  c.target = {0.0, 0.0, 0.05};
  c.direction = {0, 0, -1};
  c.contact = {0.024, 0.036};
  c.expect.contact = Expectations::Contact::kMake;
  for (auto& r : c.expect.force) r = {-80, 80};
  c.expect.duration_s = 0.5;
  return c;
}

TEST(EncodingTest, GuardedMoveRoundTripsAtTheWireResolution) {
  const Command c = Guarded();
  const auto bytes = EncodeCommand(c);
  // 8 header + 6 label + 12 target + 6 direction + 4 range + 13 forces + 2 duration.
  EXPECT_EQ(bytes.size(), 51u);
  const Command d = DecodeCommand(bytes);
  EXPECT_EQ(d.id, c.id);
  EXPECT_EQ(d.seq, c.seq);
  EXPECT_EQ(d.type, c.type);
  EXPECT_EQ(d.frame, c.frame);
  EXPECT_TRUE(d.target.isApprox(c.target, 1e-7));
  EXPECT_NEAR((d.direction - c.direction).norm(), 0, 1e-4);
  EXPECT_NEAR(d.contact.min, 0.024, 1e-4);
  EXPECT_NEAR(d.contact.max, 0.036, 1e-4);
  EXPECT_EQ(d.expect.contact, Expectations::Contact::kMake);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_DOUBLE_EQ(d.expect.force[axis].min, -80);
    EXPECT_DOUBLE_EQ(d.expect.force[axis].max, 80);
  }
  EXPECT_FALSE(d.expect.gripper.bounded());
  EXPECT_DOUBLE_EQ(d.expect.duration_s, 0.5);
  EXPECT_FALSE(d.verification);
}

TEST(EncodingTest, SizesOfEveryKindStayWithinTheirBounds) {
  Command move;
  move.id = 1;
  move.frame = LabelRef::Contact(17);
  move.target = {0, 0, 0.02};
  for (auto& r : move.expect.force) r = {-20, 20};
  move.expect.contact = Expectations::Contact::kNone;
  EXPECT_EQ(EncodeCommand(move).size(), 22u + 4 + 13);

  Command bare;
  EXPECT_EQ(EncodeCommand(bare).size(), kMinCommandBytes);

  Command widest = Guarded();
  widest.frame = LabelRef::Fixture("eleven_char");
  widest.expect.gripper = {0.03, 0.04};
  widest.verification = true;
  EXPECT_EQ(EncodeCommand(widest).size(), kMaxCommandBytes);
  const Command back = DecodeCommand(EncodeCommand(widest));
  EXPECT_TRUE(back.verification);
  EXPECT_NEAR(back.expect.gripper.min, 0.03, 1e-5);
  EXPECT_NEAR(back.expect.gripper.max, 0.04, 1e-5);
  EXPECT_EQ(back.frame.name, "eleven_char");
}

TEST(EncodingTest, HalfBoundedForceKeepsItsOpenSide) {
  Command c;
  c.expect.force[2] = {-Range::kInf, 25};
  const Command d = DecodeCommand(EncodeCommand(c));
  EXPECT_EQ(d.expect.force[2].min, -Range::kInf);
  EXPECT_DOUBLE_EQ(d.expect.force[2].max, 25);
  EXPECT_FALSE(d.expect.force[0].bounded());
}

TEST(EncodingTest, VerificationWithoutForceBoundsRoundTrips) {
  Command c;
  c.verification = true;
  const auto bytes = EncodeCommand(c);
  EXPECT_EQ(bytes.size(), kMinCommandBytes + 1);
  EXPECT_TRUE(DecodeCommand(bytes).verification);
}

TEST(EncodingTest, AcksAndFailureReportsRoundTrip) {
  Ack ok;
  ok.id = 9;
  ok.status = Ack::Status::kExecuted;
  ok.actual = {0.9, 0.1, 0.33};
  ok.remote_time_s = 12.3;
  EXPECT_EQ(EncodeAck(ok).size(), kAckBytes);
  ok.has_contact = true;
  ok.contact = {0.9, 0.1, 0.32};
  EXPECT_EQ(EncodeAck(ok).size(), kAckBytes + 12);
  const Ack back = DecodeAck(EncodeAck(ok));
  EXPECT_EQ(back.status, Ack::Status::kExecuted);
  EXPECT_TRUE(back.has_contact);
  EXPECT_TRUE(back.contact.isApprox(ok.contact, 1e-6));
  EXPECT_NEAR(back.remote_time_s, 12.3, 1e-9);

  Ack fail;
  fail.id = 10;
  fail.status = Ack::Status::kFailed;
  fail.detection.kind = ErrorKind::kEarlyContact;
  fail.detection.axis = 2;
  fail.detection.sign = -1;
  fail.detection.value = 0.031;
  fail.detection.expected = 0.044;
  fail.state = BehaviourState::kInserting;
  fail.cause = 1;
  fail.before = {0.9, 0.1, 0.4};
  fail.after = {0.908, 0.1, 0.37};
  const auto bytes = EncodeAck(fail);
  EXPECT_EQ(bytes.size(), kAckBytes + 36);
  const Ack f = DecodeAck(bytes);
  EXPECT_EQ(f.detection.kind, ErrorKind::kEarlyContact);
  EXPECT_EQ(f.detection.axis, 2);
  EXPECT_EQ(f.detection.sign, -1);
  EXPECT_NEAR(f.detection.value, 0.031, 1e-7);
  EXPECT_EQ(f.state, BehaviourState::kInserting);
  EXPECT_EQ(f.cause, 1);
  EXPECT_TRUE(f.after.isApprox(fail.after, 1e-6));
}

TEST(EncodingTest, SamplesRoundTrip) {
  ActualSample s;
  s.command = 3;
  s.time_s = 101.25;
  s.position = {0.9, -0.1, 0.35};
  s.force = {0, 0, 6.1};
  s.paused = true;
  const auto bytes = EncodeSample(s);
  EXPECT_EQ(bytes.size(), kSampleBytes);
  const ActualSample d = DecodeSample(bytes);
  EXPECT_EQ(d.command, 3u);
  EXPECT_DOUBLE_EQ(d.time_s, 101.25);
  EXPECT_NEAR(d.force.z(), 6.1, 1e-9);
  EXPECT_TRUE(d.paused);
}

TEST(EncodingTest, MalformedBytesAreRefusedWithTheReason) {
  auto bytes = EncodeCommand(Guarded());
  auto truncated = bytes;
  truncated.resize(20);
  EXPECT_THROW_MESSAGE(DecodeCommand(truncated), "command bytes: truncated at offset 18 (of 20)");
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_THROW_MESSAGE(DecodeCommand(longer),
                       "command bytes: 1 bytes past the end at offset 51 (of 52)");
  auto bad_type = bytes;
  bad_type[6] = 42;
  EXPECT_THROW_MESSAGE(DecodeCommand(bad_type),
                       "command bytes: unknown command type 42 at offset 6 (of 51)");
  EXPECT_THROW_MESSAGE(DecodeAck({1, 0, 0, 0, 9}),
                       "ack bytes: unknown status 9 at offset 4 (of 5)");
  EXPECT_THROW_MESSAGE(DecodeSample({1, 2}), "sample bytes: truncated at offset 0 (of 2)");
}

}  // namespace
}  // namespace jig::teleprog
