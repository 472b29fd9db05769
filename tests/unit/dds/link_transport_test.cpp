#include <gtest/gtest.h>
#include <jig/dds/link_transport.h>
#include <jig/dds/teleprog_ack_conversion.h>
#include <jig/dds/teleprog_command_conversion.h>
#include <jig/dds/teleprog_control_conversion.h>
#include <jig/dds/teleprog_sample_conversion.h>
#include <jig/dds/topics.h>
#include <jig/link/sizing.h>

#include <algorithm>
#include <cstring>
#include <vector>

namespace jig::dds {
namespace {

using Bytes = std::vector<std::uint8_t>;

void Append32(Bytes* b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

Bytes Header() {
  Bytes b = {'R', 'T', 'P', 'S', 2, 3, 0x01, 0x0f};
  for (int i = 0; i < 12; ++i) b.push_back(static_cast<std::uint8_t>(0xa0 + i));
  return b;
}

void InfoDst(Bytes* b, std::uint8_t who) {
  b->insert(b->end(), {0x0e, 0x01, 12, 0});
  for (int i = 0; i < 12; ++i) b->push_back(who);
}

// An ACKNACK from reader 0x3c7 to writer 0x3c2 with bitmap base `base` and no bits.
void AckNack(Bytes* b, std::uint32_t base, std::uint32_t reader = 0x3c7) {
  b->insert(b->end(), {0x06, 0x01, 24, 0});
  Append32(b, reader);
  Append32(b, 0x3c2);
  Append32(b, 0);
  Append32(b, base);
  Append32(b, 0);
  Append32(b, 7);  // count
}

void Statistics(Bytes* b) {
  b->insert(b->end(), {0x80, 0x01, 56, 0});
  b->insert(b->end(), 56, 0);
}

std::uint32_t Pass(LinkFilter& filter, const Bytes& in, LinkFilter::Clock::time_point t,
                   Bytes* out = nullptr) {
  Bytes buffer(in.size());
  const auto n = filter.Filter(in.data(), static_cast<std::uint32_t>(in.size()), buffer.data(), t);
  if (out) *out = Bytes(buffer.begin(), buffer.begin() + n);
  return n;
}

TEST(LinkFilterTest, RemovesTheStatisticsSubmessage) {
  LinkFilter filter(2.5);
  Bytes m = Header();
  InfoDst(&m, 1);
  AckNack(&m, 5);
  const Bytes plain = m;
  Statistics(&m);
  Bytes out;
  EXPECT_EQ(Pass(filter, m, LinkFilter::Clock::now(), &out), plain.size());
  EXPECT_EQ(out, plain);
}

// Fast DDS' UDP transport writes its statistics over the last 56 bytes of any datagram
// whose byte 60 from the end is 0x80: once the submessage is gone, that byte is content.
TEST(LinkFilterTest, PadsADatagramThatFastDdsWouldTakeForOneEndingInStatistics) {
  LinkFilter filter(2.5);
  Bytes m = Header();
  InfoDst(&m, 1);
  // A DATA whose payload has 0x80 exactly 60 bytes before the end of the datagram.
  m.insert(m.end(), {0x15, 0x01, 64, 0});
  m.insert(m.end(), 64, 0x11);
  m[m.size() - 60] = 0x80;
  const Bytes plain = m;
  Statistics(&m);
  Bytes out;
  const auto n = Pass(filter, m, LinkFilter::Clock::now(), &out);
  ASSERT_EQ(n, plain.size() + 4);
  EXPECT_TRUE(std::equal(plain.begin(), plain.end(), out.begin()));
  EXPECT_EQ(Bytes(out.end() - 4, out.end()), (Bytes{0x01, 0x01, 0, 0}));  // PAD, no body
  EXPECT_NE(out[out.size() - 60], 0x80);
  // Content that puts 0x80 where the PAD's shift lands too: padded again.
  Bytes twice = plain;
  twice[twice.size() - 56] = 0x80;
  const Bytes plain_twice = twice;
  Statistics(&twice);
  EXPECT_EQ(Pass(filter, twice, LinkFilter::Clock::now(), &out), plain_twice.size() + 8);
  EXPECT_NE(out[out.size() - 60], 0x80);
  // Without 0x80 there nothing is added.
  Bytes clean = plain;
  clean[clean.size() - 60] = 0x11;
  const Bytes plain_clean = clean;
  Statistics(&clean);
  EXPECT_EQ(Pass(filter, clean, LinkFilter::Clock::now(), &out), plain_clean.size());
  EXPECT_EQ(out, plain_clean);
}

TEST(LinkFilterTest, SendsARepeatedAckNackOncePerIntervalAndEveryNewOne) {
  LinkFilter filter(2.5);
  Bytes m = Header();
  InfoDst(&m, 1);
  AckNack(&m, 0);
  Statistics(&m);
  const auto t0 = LinkFilter::Clock::now();
  EXPECT_GT(Pass(filter, m, t0), 0u);
  EXPECT_EQ(Pass(filter, m, t0 + std::chrono::milliseconds(70)), 0u);
  EXPECT_EQ(Pass(filter, m, t0 + std::chrono::milliseconds(2400)), 0u);
  EXPECT_GT(Pass(filter, m, t0 + std::chrono::milliseconds(2500)), 0u);
  // Another destination, another reader, and an ACKNACK that acknowledges: all sent.
  Bytes other_dst = Header();
  InfoDst(&other_dst, 2);
  AckNack(&other_dst, 0);
  EXPECT_GT(Pass(filter, other_dst, t0 + std::chrono::milliseconds(2600)), 0u);
  Bytes other_reader = Header();
  InfoDst(&other_reader, 1);
  AckNack(&other_reader, 0, 0x4c7);
  EXPECT_GT(Pass(filter, other_reader, t0 + std::chrono::milliseconds(2600)), 0u);
  // An ACKNACK that says something new goes at once; repeating it waits as long.
  for (std::uint32_t base : {3u, 4u, 5u}) {
    Bytes acking = Header();
    InfoDst(&acking, 1);
    AckNack(&acking, base);
    EXPECT_GT(Pass(filter, acking, t0), 0u) << base;
    EXPECT_EQ(Pass(filter, acking, t0 + std::chrono::milliseconds(1000)), 0u) << base;
  }
}

TEST(LinkFilterTest, HeartbeatsAreRepeatedOncePerIntervalDataAlways) {
  LinkFilter filter(2.5);
  auto heartbeat = [](std::uint32_t last, bool with_data) {
    Bytes m = Header();
    if (with_data) m.insert(m.end(), {0x15, 0x01, 4, 0, 9, 9, 9, 9});
    m.insert(m.end(), {0x07, 0x01, 28, 0});
    Append32(&m, 0);
    Append32(&m, 0x4c2);
    Append32(&m, 0);
    Append32(&m, 1);
    Append32(&m, 0);
    Append32(&m, last);
    Append32(&m, 11);  // count
    Statistics(&m);
    return m;
  };
  const auto t0 = LinkFilter::Clock::now();
  EXPECT_GT(Pass(filter, heartbeat(1, false), t0), 0u);
  EXPECT_EQ(Pass(filter, heartbeat(1, false), t0 + std::chrono::seconds(1)), 0u);
  EXPECT_GT(Pass(filter, heartbeat(2, false), t0 + std::chrono::seconds(1)), 0u);
  EXPECT_GT(Pass(filter, heartbeat(2, true), t0 + std::chrono::seconds(1)), 0u);
  EXPECT_GT(Pass(filter, heartbeat(2, false), t0 + std::chrono::seconds(4)), 0u);
}

TEST(LinkFilterTest, PassesWhatItDoesNotKnowUnchanged) {
  LinkFilter filter(2.5);
  const Bytes junk = {1, 2, 3, 4, 5};
  Bytes out;
  EXPECT_EQ(Pass(filter, junk, LinkFilter::Clock::now(), &out), junk.size());
  EXPECT_EQ(out, junk);
  Bytes truncated = Header();
  truncated.insert(truncated.end(), {0x06, 0x01, 200, 0, 1, 2});
  EXPECT_EQ(Pass(filter, truncated, LinkFilter::Clock::now(), &out), truncated.size());
  EXPECT_EQ(out, truncated);
}

TEST(LinkFilterTest, PrioritiesNameJigsTopics) {
  const auto s = link::SizeForLink(link::FindLinkProfile("drc-bad"), link::Side::kRobot,
                                   link::Role::kExecutor);
  const std::vector<std::string> topics = {kFixturesTopic,
                                           kActivityTopic,
                                           kWorldMapTopic,
                                           kPlanRequestsTopic,
                                           kPlanResultsTopic,
                                           kRobotStateTopic,
                                           kExecutorCommandsTopic,
                                           kExecutorStatusTopic,
                                           kChatTopic,
                                           kEStopTopic,
                                           kTruthTopic,
                                           kRobotDescriptionTopic,
                                           kFactsTopic,
                                           kTeleprogCommandsTopic,
                                           kTeleprogControlTopic,
                                           kTeleprogAcksTopic,
                                           kTeleprogActualTopic};
  ASSERT_EQ(s.priorities.size(), topics.size());
  for (const auto& p : s.priorities) {
    EXPECT_NE(std::find(topics.begin(), topics.end(), p.topic), topics.end()) << p.topic;
  }
}

}  // namespace
}  // namespace jig::dds
