#include <gtest/gtest.h>
#include <jig/dds/link_transport.h>
#include <jig/dds/teleprog_ack_conversion.h>
#include <jig/dds/teleprog_command_conversion.h>
#include <jig/dds/teleprog_control_conversion.h>
#include <jig/dds/teleprog_sample_conversion.h>
#include <jig/dds/topics.h>
#include <jig/link/sizing.h>

#include <algorithm>
#include <array>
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

TEST(LinkFilterTest, AHandshakeMessageIsResentOncePerIntervalOtherDataAlways) {
  LinkFilter filter(2.5);
  // INFO_DST, INFO_TS (`stamp`) and a DATA of writer `writer` (0x000201c3: the DDS
  // Security handshake's) with sequence number `sn` and a 40-byte payload.
  auto message = [](std::uint32_t writer, std::uint32_t sn, std::uint8_t stamp) {
    Bytes m = Header();
    InfoDst(&m, 1);
    m.insert(m.end(), {0x09, 0x01, 8, 0});
    Append32(&m, stamp);
    Append32(&m, stamp);
    m.insert(m.end(), {0x15, 0x05, 60, 0, 0, 0, 16, 0});
    Append32(&m, 0xc4010200);  // reader 0x000201c4, as bytes 00 02 01 c4
    for (int i = 3; i >= 0; --i) m.push_back(static_cast<std::uint8_t>(writer >> (8 * i)));
    Append32(&m, 0);
    Append32(&m, sn);
    m.insert(m.end(), 40, 0x5a);
    return m;
  };
  const auto t0 = LinkFilter::Clock::now();
  const std::uint32_t kHandshake = 0x000201c3, kFixtures = 0x00000102;
  EXPECT_EQ(Pass(filter, message(kHandshake, 1, 1), t0), message(kHandshake, 1, 1).size());
  // Fast DDS' resends 500 ms apart, with a new time stamp: dropped within the interval.
  EXPECT_EQ(Pass(filter, message(kHandshake, 1, 2), t0 + std::chrono::milliseconds(500)), 0u);
  EXPECT_EQ(Pass(filter, message(kHandshake, 1, 3), t0 + std::chrono::milliseconds(2000)), 0u);
  // The next message of the handshake goes at once; the first one again after the interval.
  EXPECT_GT(Pass(filter, message(kHandshake, 2, 3), t0 + std::chrono::milliseconds(2000)), 0u);
  EXPECT_GT(Pass(filter, message(kHandshake, 1, 4), t0 + std::chrono::milliseconds(2600)), 0u);
  // Any other writer's data always passes, repeated or not.
  EXPECT_GT(Pass(filter, message(kFixtures, 1, 1), t0), 0u);
  EXPECT_GT(Pass(filter, message(kFixtures, 1, 1), t0 + std::chrono::milliseconds(10)), 0u);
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
                                           kTeleprogActualTopic,
                                           kLinkStatsTopic};
  ASSERT_EQ(s.priorities.size(), topics.size());
  for (const auto& p : s.priorities) {
    EXPECT_NE(std::find(topics.begin(), topics.end(), p.topic), topics.end()) << p.topic;
  }
}

}  // namespace
}  // namespace jig::dds

namespace jig::dds {
namespace {

// A DATA submessage of `payload` bytes from writer `entity` (its 4 octets as on the wire).
void Data(Bytes* b, std::array<std::uint8_t, 4> entity, std::uint16_t payload) {
  const std::uint16_t len = 20 + payload;  // flags, inline QoS offset, reader, writer, seq
  b->insert(b->end(), {0x15, 0x05, static_cast<std::uint8_t>(len & 0xff),
                       static_cast<std::uint8_t>(len >> 8)});
  b->insert(b->end(), {0, 0, 16, 0});
  b->insert(b->end(), 4, 0);  // reader: unknown
  b->insert(b->end(), entity.begin(), entity.end());
  b->insert(b->end(), 8, 0);  // sequence number
  b->insert(b->end(), payload, 0x11);
}

TEST(LinkCountersTest, EachDataSubmessageIsItsWritersTopicsAndTheRestIsControl) {
  LinkCounters counters;
  const Bytes header = Header();
  WireGuid fixtures{};
  std::copy(header.begin() + 8, header.begin() + 20, fixtures.begin());
  fixtures[14] = 1;
  fixtures[15] = 0x02;
  counters.AddWriter(fixtures, kFixturesTopic);
  Bytes m = Header();
  InfoDst(&m, 1);
  Data(&m, {0, 0, 1, 0x02}, 100);  // the fixtures writer
  Data(&m, {0, 0, 2, 0x03}, 50);   // a writer nobody named
  Data(&m, {0, 1, 0, 0xc2}, 30);   // the participant announcer (builtin)
  AckNack(&m, 1);
  counters.Count(m.data(), static_cast<std::uint32_t>(m.size()), true);
  auto per = counters.PerTopic();
  EXPECT_EQ(per[kFixturesTopic].tx, 124u);
  EXPECT_EQ(per[kUnknownBytes].tx, 74u);
  EXPECT_EQ(per[kDiscoveryBytes].tx, 54u);
  EXPECT_EQ(per[kControlBytes].tx, 20u + 16u + 28u);
  std::uint64_t sum = 0;
  for (const auto& [topic, bytes] : per) sum += bytes.tx + bytes.rx;
  EXPECT_EQ(sum, m.size());

  // Another participant's writer with the same entity id is not ours: its prefix differs.
  Bytes other = Header();
  other[8] = 0x01;
  Data(&other, {0, 0, 1, 0x02}, 10);
  counters.Count(other.data(), static_cast<std::uint32_t>(other.size()), false);
  per = counters.PerTopic();
  EXPECT_EQ(per[kFixturesTopic].rx, 0u);
  EXPECT_EQ(per[kUnknownBytes].rx, 34u);
  // Once discovery names it, its bytes are its topic's.
  WireGuid remote = fixtures;
  remote[0] = 0x01;
  counters.AddWriter(remote, kPlanResultsTopic);
  counters.Count(other.data(), static_cast<std::uint32_t>(other.size()), false);
  EXPECT_EQ(counters.PerTopic()[kPlanResultsTopic].rx, 34u);

  // What is not RTPS is control, all of it.
  const Bytes junk(40, 0x55);
  counters.Count(junk.data(), static_cast<std::uint32_t>(junk.size()), false);
  EXPECT_EQ(counters.PerTopic()[kControlBytes].rx, 20u + 20u + 40u);
}

TEST(LinkCountersTest, WholeDatagramsOnTheWireAreSharedAmongTheirTopics) {
  LinkCounters counters;
  const Bytes header = Header();
  WireGuid commands{};
  std::copy(header.begin() + 8, header.begin() + 20, commands.begin());
  commands[14] = 1;
  commands[15] = 0x02;
  counters.AddWriter(commands, kTeleprogCommandsTopic);
  // One datagram of commands: its header, INFO_DST and all, and IP and UDP, are theirs.
  Bytes m = Header();
  InfoDst(&m, 1);
  Data(&m, {0, 0, 1, 0x02}, 60);
  counters.Count(m.data(), static_cast<std::uint32_t>(m.size()), true);
  auto per = counters.PerTopic();
  EXPECT_EQ(per[kTeleprogCommandsTopic].tx, 84u);
  EXPECT_EQ(per[kTeleprogCommandsTopic].wire_tx, m.size() + kIpUdpBytes);
  EXPECT_EQ(per[kControlBytes].wire_tx, 0u);

  // Two topics in one datagram share it by the sizes of their DATA submessages.
  Bytes two = Header();
  Data(&two, {0, 0, 1, 0x02}, 76);  // 100 bytes
  Data(&two, {0, 0, 2, 0x03}, 26);  // 50 bytes, nobody's
  counters.Count(two.data(), static_cast<std::uint32_t>(two.size()), true);
  per = counters.PerTopic();
  const std::uint64_t wire = two.size() + kIpUdpBytes;  // 198
  EXPECT_EQ(per[kTeleprogCommandsTopic].wire_tx, m.size() + kIpUdpBytes + wire - wire * 50 / 150);
  EXPECT_EQ(per[kUnknownBytes].wire_tx, wire * 50 / 150);

  // A datagram of only an ACKNACK is the topic of the writer it answers (the INFO_DST's
  // participant and the writer's entity id), received here.
  WireGuid remote{};
  std::fill(remote.begin(), remote.begin() + 12, 7);
  remote[12] = 0xc2;
  remote[13] = 0x03;
  counters.AddWriter(remote, kTeleprogControlTopic);
  Bytes ack = Header();
  InfoDst(&ack, 7);
  AckNack(&ack, 1);
  counters.Count(ack.data(), static_cast<std::uint32_t>(ack.size()), false);
  per = counters.PerTopic();
  EXPECT_EQ(per[kTeleprogControlTopic].wire_rx, ack.size() + kIpUdpBytes);
  EXPECT_EQ(per[kTeleprogControlTopic].rx, 0u);  // no DATA: its bytes are control's
  EXPECT_EQ(per[kControlBytes].rx, ack.size());
  std::uint64_t sum = 0;
  for (const auto& [topic, bytes] : per) sum += bytes.wire_tx + bytes.wire_rx;
  EXPECT_EQ(sum, m.size() + two.size() + ack.size() + 3 * kIpUdpBytes);
}

}  // namespace
}  // namespace jig::dds
