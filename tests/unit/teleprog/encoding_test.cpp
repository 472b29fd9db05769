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

TEST(EncodingTest, ABatchCarriesConsecutiveCommandsForThreeBytesEachBesidesTheirBodies) {
  Command move;
  move.id = 4712;
  move.seq = 65001;
  move.frame = LabelRef::Contact(4711);
  move.target = {0.0123, -0.5, 0.02};
  move.expect.duration_s = 0.5;
  const std::vector<std::uint8_t> bytes = EncodeCommandBatch({Guarded(), move});
  // 6 header; the guarded move: 3 + 39 (its target 6 bytes); the move: 3 + 1 type + 1
  // flags + 4 contact id + 6 target + 2 duration.
  EXPECT_EQ(bytes.size(), 6u + 3 + 39 + 3 + 14);
  const std::vector<Command> back = DecodeCommandBatch(bytes);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].id, 4711u);
  EXPECT_EQ(back[0].seq, 65000);
  EXPECT_EQ(back[0].frame, Guarded().frame);
  EXPECT_NEAR(back[0].contact.max, 0.036, 1e-4);
  EXPECT_EQ(back[1].id, 4712u);
  EXPECT_EQ(back[1].seq, 65001);
  EXPECT_EQ(back[1].frame, LabelRef::Contact(4711));
  // The target at 0.1 mm.
  EXPECT_NEAR(back[1].target.x(), 0.0123, 1e-9);
  EXPECT_NEAR(back[1].target.y(), -0.5, 1e-9);
}

TEST(EncodingTest, ABatchRefusesWhatItCannotSayWithTheReason) {
  Command far = Guarded();
  far.id = 5000;
  EXPECT_THROW_MESSAGE(EncodeCommandBatch({Guarded(), far}),
                       "command batch: command 5000 (sequence number 65000) does not follow "
                       "command 4711 (65000) within 255");
  Command wide = Guarded();
  wide.target = {3.5, 0, 0};
  EXPECT_THROW_MESSAGE(EncodeCommandBatch({wide}),
                       "command batch: command 4711's target is over 3.2 m from its label");
  EXPECT_THROW_MESSAGE(EncodeCommandBatch({}), "command batch: no command");
  auto bytes = EncodeCommandBatch({Guarded()});
  bytes[6] = 40;  // the length says one byte more than the body has
  bytes.push_back(0);
  EXPECT_THROW_MESSAGE(DecodeCommandBatch(bytes),
                       "command batch bytes: command 4711 is 39 bytes, not the 40 its length "
                       "says at offset 6 (of 49)");
  // What does not fit one batch is split, in order.
  std::vector<Command> many;
  for (std::uint32_t i = 0; i < 12; ++i) {
    Command c = Guarded();
    c.id = 10 + i;
    c.seq = static_cast<std::uint16_t>(10 + i);
    many.push_back(c);
  }
  many.push_back(far);
  const auto batches = SplitIntoBatches(many);
  // 5 of 42 bytes fill 216 of 250, then 5 more, then 2; 5000 is too far from 21.
  ASSERT_EQ(batches.size(), 4u);
  EXPECT_EQ(batches[0].size(), 5u);
  EXPECT_EQ(batches[2].size(), 2u);
  ASSERT_EQ(batches[3].size(), 1u);
  EXPECT_EQ(batches[3].front().id, 5000u);
  for (const auto& b : batches) EXPECT_LE(EncodeCommandBatch(b).size(), kMaxBatchBytes);
}

TEST(EncodingTest, ASiteReportCarriesWhatArrivedAndTheRecordsSinceTheLastOne) {
  SiteReport r;
  r.sample.command = 7;
  r.sample.time_s = 20.5;
  EXPECT_EQ(EncodeSiteReport(r).size(), kSampleBytes);
  for (std::uint32_t id : {3u, 5u, 6u}) r.MarkReceived(id);
  EXPECT_TRUE(r.Received(3));
  EXPECT_FALSE(r.Received(4));
  EXPECT_TRUE(r.Received(5));
  for (std::uint32_t id : {24u, 8u}) r.MarkReceived(id);
  EXPECT_EQ(r.received_top, 24u);
  EXPECT_TRUE(r.Received(24));
  EXPECT_TRUE(r.Received(24 - 16));
  EXPECT_FALSE(r.Received(7));  // never arrived
  EXPECT_FALSE(r.Received(6));  // arrived, but 18 below the highest: past the mask
  EXPECT_FALSE(r.Received(25));
  Ack done;
  done.id = 6;
  done.status = Ack::Status::kExecuted;
  done.actual = {0.9, -0.05, 0.36};
  done.has_contact = true;
  done.contact = {0.9, -0.05, 0.3512};
  Ack fail;
  fail.id = 8;
  fail.status = Ack::Status::kFailed;
  fail.detection.kind = ErrorKind::kEarlyContact;
  fail.detection.sign = -1;
  fail.detection.value = 0.0202;
  fail.detection.expected = 0.0345;
  fail.state = BehaviourState::kInserting;
  fail.cause = 1;
  fail.before = {0.95, 0, 0.4};
  fail.after = {0.95, 0, 0.3698};
  r.acks = {done, fail};
  EXPECT_EQ(RecordBytes(done), 17u);
  EXPECT_EQ(RecordBytes(fail), 35u);
  const auto bytes = EncodeSiteReport(r);
  EXPECT_EQ(bytes.size(), kSampleBytes + 7 + 17 + 35);
  const SiteReport back = DecodeSiteReport(bytes);
  EXPECT_TRUE(back.Received(24));
  EXPECT_TRUE(back.Received(8));
  ASSERT_EQ(back.acks.size(), 2u);
  EXPECT_EQ(back.acks[0].status, Ack::Status::kExecuted);
  EXPECT_NEAR(back.acks[0].contact.z(), 0.3512, 1e-9);
  EXPECT_DOUBLE_EQ(back.acks[0].remote_time_s, 20.5);
  EXPECT_EQ(back.acks[1].detection.kind, ErrorKind::kEarlyContact);
  EXPECT_EQ(back.acks[1].detection.sign, -1);
  EXPECT_NEAR(back.acks[1].detection.value, 0.0202, 1e-7);
  EXPECT_NEAR(back.acks[1].after.z(), 0.3698, 1e-9);
  EXPECT_EQ(back.acks[1].state, BehaviourState::kInserting);
  auto bad = bytes;
  bad[kSampleBytes + 7 + 4] = 9;
  EXPECT_THROW_MESSAGE(DecodeSiteReport(bad),
                       "site report bytes: unknown status 9 at offset 38 (of 86)");
}

}  // namespace
}  // namespace jig::teleprog
