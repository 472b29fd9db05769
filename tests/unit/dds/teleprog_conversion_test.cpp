#include <gtest/gtest.h>
#include <jig/dds/teleprog_ack_conversion.h>
#include <jig/dds/teleprog_channel.h>
#include <jig/dds/teleprog_command_conversion.h>
#include <jig/dds/teleprog_control_conversion.h>
#include <jig/dds/teleprog_sample_conversion.h>
#include <jig/teleprog/encoding.h>

#include "support/expect_throw_message.h"

namespace jig::dds {
namespace {

teleprog::Command Guarded() {
  teleprog::Command c;
  c.id = 16;
  c.seq = 16;
  c.type = teleprog::CommandType::kGuardedMove;
  c.frame = teleprog::LabelRef::Fixture("Hole3");
  c.target = {0, 0, 0.06};
  c.direction = {0, 0, -1};
  c.contact = {0.034, 0.046};
  c.expect.contact = teleprog::Expectations::Contact::kMake;
  for (auto& r : c.expect.force) r = {-80, 80};
  return c;
}

TEST(TeleprogConversionTest, CommandBatchRoundTripsAndItsPayloadIsSmall) {
  const teleprog::Command c = Guarded();
  const idl::TeleCommandMsg msg = ToMsg(std::vector<teleprog::Command>{c});
  EXPECT_EQ(msg.bytes(), teleprog::EncodeCommandBatch({c}));
  const std::vector<teleprog::Command> back = FromMsg(msg);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].id, c.id);
  EXPECT_EQ(back[0].frame, c.frame);
  EXPECT_EQ(back[0].type, c.type);
  EXPECT_NEAR(back[0].contact.max, 0.046, 1e-4);
  // 4 encapsulation + 4 sequence length + the batch: 6 header, 3 per command, the body (39).
  EXPECT_EQ(SerializedSize(msg), 4u + 4 + 6 + 3 + 39);
  // A second command in the same sample adds only its 3 bytes and its body.
  teleprog::Command next = c;
  next.id = 17;
  next.seq = 17;
  EXPECT_EQ(SerializedSize(ToMsg({c, next})), 4u + 4 + 6 + 2 * (3 + 39));
}

TEST(TeleprogConversionTest, AckAndSiteReportRoundTrip) {
  teleprog::Ack a;
  a.id = 16;
  a.status = teleprog::Ack::Status::kFailed;
  a.detection.kind = teleprog::ErrorKind::kEarlyContact;
  a.state = teleprog::BehaviourState::kInserting;
  a.cause = 1;
  a.after = {0.95, 0, 0.34};
  const idl::TeleAckMsg msg = ToMsg(a);
  const teleprog::Ack back = FromMsg(msg);
  EXPECT_EQ(back.status, teleprog::Ack::Status::kFailed);
  EXPECT_EQ(back.detection.kind, teleprog::ErrorKind::kEarlyContact);
  EXPECT_EQ(back.cause, 1);
  EXPECT_TRUE(back.after.isApprox(a.after, 1e-6));
  EXPECT_EQ(SerializedSize(msg), 4u + 4 + teleprog::kAckBytes + 36);

  teleprog::SiteReport r;
  r.sample.command = 16;
  r.sample.time_s = 12.5;
  r.sample.position = {0.95, 0, 0.34};
  const teleprog::SiteReport plain = FromMsg(ToMsg(r));
  EXPECT_EQ(plain.sample.command, 16u);
  EXPECT_DOUBLE_EQ(plain.sample.time_s, 12.5);
  EXPECT_FALSE(plain.has_acks);
  EXPECT_EQ(SerializedSize(ToMsg(r)), 4u + 4 + teleprog::kSampleBytes);
  r.MarkReceived(16);
  teleprog::Ack done;
  done.id = 15;
  done.status = teleprog::Ack::Status::kExecuted;
  done.actual = {0.95, 0, 0.36};
  r.acks.push_back(done);
  const teleprog::SiteReport acked = FromMsg(ToMsg(r));
  EXPECT_TRUE(acked.Received(16));
  ASSERT_EQ(acked.acks.size(), 1u);
  EXPECT_EQ(acked.acks[0].id, 15u);
  // The sample, 7 bytes of what arrived and an 11-byte record.
  EXPECT_EQ(SerializedSize(ToMsg(r)), 4u + 4 + teleprog::kSampleBytes + 7 + 11);
}

TEST(TeleprogConversionTest, MalformedSamplesAreRefusedWithTheReason) {
  idl::TeleCommandMsg msg;
  msg.bytes({1, 0, 0, 0});
  EXPECT_THROW_MESSAGE(FromMsg(msg), "command batch bytes: truncated at offset 4 (of 4)");
}

TEST(TeleprogConversionTest, ControlRoundTripsAndRefusesBadValues) {
  TeleprogControl c;
  c.id = 3;
  c.kind = TeleprogControl::Kind::kFeature;
  c.feature = "Hole3";
  c.position = {0.958, 0, 0.3};
  const idl::TeleControlMsg msg = ToMsg(c);
  const TeleprogControl back = FromMsg(msg);
  EXPECT_EQ(back.id, 3u);
  EXPECT_EQ(back.kind, TeleprogControl::Kind::kFeature);
  EXPECT_EQ(back.feature, "Hole3");
  EXPECT_TRUE(back.position.isApprox(c.position, 1e-6));
  // Encapsulation 4, id 4, kind 1 and seq 2 (aligned), the name's length and text, 3 floats.
  EXPECT_EQ(SerializedSize(msg), 4u + 4 + 1 + 1 + 2 + 4 + 6 + 2 + 12);

  c.feature = "a_long_fixture";
  EXPECT_THROW_MESSAGE(ToMsg(c), "feature name 'a_long_fixture' is longer than 11 characters");
  idl::TeleControlMsg bad;
  bad.kind(7);
  EXPECT_THROW_MESSAGE(FromMsg(bad), "control kind 7 is not resume (1) or feature (2)");
}

TEST(TeleprogConversionTest, StaticDiscoveryDescribesTheSiteAndEachStation) {
  const std::string xml = TeleprogStaticXml({"ana"});
  EXPECT_NE(xml.find("<name>jig-executor</name>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<name>jig:ana</name>"), std::string::npos) << xml;
  // Four endpoints each: commands and control one way, acknowledgements and samples back.
  std::size_t endpoints = 0;
  for (std::size_t at = xml.find("<userId>"); at != std::string::npos;
       at = xml.find("<userId>", at + 1)) {
    ++endpoints;
  }
  EXPECT_EQ(endpoints, 8u);
  EXPECT_NE(xml.find("<topicName>jig/teleprog_actual</topicName>"), std::string::npos);
  // Only the control topic is reliable (one writer, one reader): the rest is best effort,
  // so no heartbeat or ACKNACK crosses the link for commands and their acknowledgements.
  std::size_t reliable = 0;
  for (std::size_t at = xml.find(">RELIABLE_RELIABILITY_QOS<"); at != std::string::npos;
       at = xml.find(">RELIABLE_RELIABILITY_QOS<", at + 1)) {
    ++reliable;
  }
  EXPECT_EQ(reliable, 2u);
}

}  // namespace
}  // namespace jig::dds
