// jig-bridge's relay on the loopback: two sides on their own domains, a bridge each, the
// two bridges on a third domain. Real participants, real fixture sessions and chat.
#include <gtest/gtest.h>
#include <harness.h>
#include <jig/dds/bridge.h>
#include <jig/dds/chat_channel.h>
#include <jig/dds/endpoint.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/participant.h>
#include <jig/dds/topics.h>
#include <jig/idl/executorPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <mutex>
#include <thread>

namespace jig::dds {
namespace {

using namespace std::chrono_literals;
using eprosima::fastdds::dds::DataReader;
using eprosima::fastdds::dds::DataReaderListener;
using eprosima::fastdds::dds::SampleInfo;
using eprosima::fastdds::dds::StatusMask;
using eprosima::fastdds::dds::TypeSupport;
using jig::testing::TestDomain;

bool Poll(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

// Side A on the test's domain, side B on the next, the bridges on the one after.
BridgeOptions Side(int local, link::Side side, double state_hz = 0) {
  BridgeOptions o;
  o.local_domain = local;
  o.link_domain = TestDomain() + 2;
  o.side = side;
  o.link_address = "127.0.0.1";
  o.peer_address = "127.0.0.1";
  o.state_hz = state_hz;
  // Both bridges in one process: side A's is participant 0 of the link's domain, B's 50
  // (ids are unique in a process; the others' count up from 0).
  o.link_participant_id = side == link::Side::kRobot ? 0 : 50;
  o.peer_participant_id = 50 - o.link_participant_id;
  return o;
}

ParticipantOptions Local(int domain, const std::string& name) {
  ParticipantOptions o;
  o.domain = domain;
  o.name = name;
  o.initial_peers = {"127.0.0.1"};
  return o;
}

std::uint64_t Sum(const Bridge& b, std::uint64_t BridgeCounts::*field) {
  std::uint64_t n = 0;
  for (const auto& [topic, c] : b.Counts()) n += c.*field;
  return n;
}

bool Has(const FixtureSession& s, const std::string& name) { return s.Get(name).has_value(); }

// What each bridge relayed, for a failure's message.
std::string Relayed(const Bridge& a, const Bridge& b) {
  std::string text;
  for (const Bridge* bridge : {&a, &b}) {
    text += bridge == &a ? "A:" : " B:";
    for (const auto& [topic, c] : bridge->Counts()) {
      if (c.to_link + c.to_local == 0) continue;
      text += " " + topic + " " + std::to_string(c.to_link) + "/" + std::to_string(c.to_local);
    }
  }
  return text;
}

TEST(BridgeTest, RelaysBothWaysWithoutLoopsOrLossAndServesLateJoiners) {
  const int da = TestDomain(), db = TestDomain() + 1;
  Bridge a(Side(da, link::Side::kRobot));
  Bridge b(Side(db, link::Side::kOperator));
  // Every topic has a writer and a reader on each link participant, each matched with the
  // other bridge's and with its own participant's (whose samples the relay skips).
  const int all = 4 * static_cast<int>(BridgedTopics().size());
  ASSERT_TRUE(Poll([&] { return a.LinkMatches() == all && b.LinkMatches() == all; }, 20s))
      << a.LinkMatches() << " and " << b.LinkMatches() << " of " << all;

  Participant pa(Local(da, "jig:ana"));
  Participant pb(Local(db, "jig:ben"));
  const auto quiet = [](const SessionEvent&) {};
  FixtureSession ana(pa, {"ana", NewSessionId()}, quiet);
  auto ben = std::make_unique<FixtureSession>(pb, core::Author{"ben", NewSessionId()}, quiet);
  ASSERT_TRUE(Poll([&] { return ana.MatchedReaders() >= 1 && ben->MatchedReaders() >= 1; }, 10s));

  ana.Create("Point", "AnaMark", {}, core::Pose{}, {});
  ASSERT_TRUE(Poll([&] { return Has(*ben, "AnaMark"); }, 10s)) << Relayed(a, b);
  ben->Create("Point", "BenMark", {}, core::Pose{}, {});
  ASSERT_TRUE(Poll([&] { return Has(ana, "BenMark"); }, 10s));
  core::Pose moved;
  moved.position.x() = 0.25;
  ana.Set("AnaMark", {}, moved);
  ASSERT_TRUE(Poll([&] { return ben->Get("AnaMark")->stamp.revision == 2; }, 10s));
  EXPECT_EQ(ana.Digest(), ben->Digest());

  // No sample is lost, and every one keeps its order: fifty lines said on side A.
  ChatChannel say(pa, "ana", NewSessionId(), [](const ChatLine&) {});
  ChatChannel hear(pb, "ben", NewSessionId(), [](const ChatLine&) {});
  ASSERT_TRUE(Poll([&] { return b.Counts().at(kChatTopic).to_local == 0; }, 1s));
  std::this_thread::sleep_for(500ms);
  for (int i = 0; i < 50; ++i) say.Say("line " + std::to_string(i));
  ASSERT_TRUE(hear.WaitUntil([](const std::vector<ChatLine>& l) { return l.size() >= 50; }, 10s))
      << hear.lines().size();
  const auto lines = hear.lines();
  ASSERT_EQ(lines.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(lines[i].text, "line " + std::to_string(i));

  // No loops: once everything arrived, nothing more is relayed, and what one bridge sent
  // the other wrote on its side, once.
  std::this_thread::sleep_for(1s);
  const auto before_a = a.Counts(), before_b = b.Counts();
  std::this_thread::sleep_for(2s);
  const auto after_a = a.Counts(), after_b = b.Counts();
  for (const auto& topic : {kFixturesTopic, kChatTopic, kActivityTopic}) {
    EXPECT_EQ(after_a.at(topic).to_link, before_a.at(topic).to_link) << topic;
    EXPECT_EQ(after_b.at(topic).to_link, before_b.at(topic).to_link) << topic;
    EXPECT_EQ(after_a.at(topic).to_link, after_b.at(topic).to_local) << topic;
    EXPECT_EQ(after_b.at(topic).to_link, after_a.at(topic).to_local) << topic;
  }
  EXPECT_EQ(after_a.at(kChatTopic).to_link, 50u);
  EXPECT_EQ(after_b.at(kChatTopic).to_link, 0u);
  // Ana's two writes and whatever she re-published of ben's that the link had carried.
  EXPECT_GE(after_a.at(kFixturesTopic).to_link, 2u);
  EXPECT_LE(after_a.at(kFixturesTopic).to_link, 3u);

  // A late joiner on side B, with ben gone: the bridge's own writer holds the fixtures.
  ben.reset();
  Participant pc(Local(db, "jig:cat"));
  FixtureSession cat(pc, {"cat", NewSessionId()}, quiet);
  ASSERT_TRUE(Poll([&] { return Has(cat, "AnaMark") && Has(cat, "BenMark"); }, 10s));
  EXPECT_EQ(cat.Get("AnaMark")->stamp.revision, 2);
  EXPECT_DOUBLE_EQ(cat.Get("AnaMark")->pose.position.x(), 0.25);
}

// Counts every robot state of one reader, and keeps the last.
class StateCounter : public DataReaderListener {
 public:
  void on_data_available(DataReader* reader) override {
    idl::RobotStateMsg msg;
    SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      ++count_;
      last_ = msg.stamp_ns();
    }
  }
  int count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  long long last() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_;
  }

 private:
  mutable std::mutex mutex_;
  int count_ = 0;
  long long last_ = -1;
};

TEST(BridgeTest, DecimatesRobotStateTowardsTheLinkOnlyAndSendsTheLastOne) {
  const int da = TestDomain(), db = TestDomain() + 1;
  Bridge a(Side(da, link::Side::kRobot, 5));
  Bridge b(Side(db, link::Side::kOperator, 5));
  const int all = 4 * static_cast<int>(BridgedTopics().size());
  ASSERT_TRUE(Poll([&] { return a.LinkMatches() == all && b.LinkMatches() == all; }, 20s));

  Participant robot(Local(da, "jig-executor"));
  Participant planner(Local(da, "jig-planner"));
  Participant op(Local(db, "jig:ana"));
  const auto type = [] { return TypeSupport(new idl::RobotStateMsgPubSubType()); };
  Writer writer;
  writer.Open(robot, robot.GetTopic(kRobotStateTopic, type()), RobotStateWriterQos(), "state");
  StateCounter near, far;
  Reader near_reader, far_reader;
  near_reader.Open(planner, planner.GetTopic(kRobotStateTopic, type()), RobotStateReaderQos(),
                   &near, StatusMask::data_available(), "state");
  far_reader.Open(op, op.GetTopic(kRobotStateTopic, type()), RobotStateReaderQos(), &far,
                  StatusMask::data_available(), "state");
  ASSERT_TRUE(Poll([&] { return writer.MatchedReaders() >= 2; }, 10s));

  // 100 Hz for 2 s.
  idl::RobotStateMsg msg;
  msg.robot("jig");
  const auto start = std::chrono::steady_clock::now();
  for (int i = 1; i <= 200; ++i) {
    msg.stamp_ns(i);
    writer.Write(&msg, "state");
    std::this_thread::sleep_until(start + i * 10ms);
  }
  ASSERT_TRUE(Poll([&] { return far.last() == 200; }, 2s)) << far.last();
  std::cout << "near " << near.count() << ", across " << far.count() << " of 200\n";
  // The side's own reader gets them all (best effort on the loopback: nearly all).
  EXPECT_GE(near.count(), 190);
  // Across: 5 Hz for 2 s, and the last one after its turn.
  EXPECT_GE(far.count(), 9);
  EXPECT_LE(far.count(), 12);
  // What crossed is what the bridge let through (best effort: the first one may have come
  // before the far reader matched its side's bridge).
  EXPECT_NEAR(static_cast<double>(a.Counts().at(kRobotStateTopic).to_link), far.count(), 1);
  EXPECT_GE(a.Counts().at(kRobotStateTopic).decimated, 180u);
}

}  // namespace
}  // namespace jig::dds
