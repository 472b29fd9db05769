#include <gtest/gtest.h>
#include <jig/link/sizing.h>
#include <support/expect_throw_message.h>

#include <fstream>
#include <sstream>

namespace jig::link {
namespace {

double SideTotal(Side side, const std::vector<Role>& roles) {
  double total = 0;
  for (Role r : roles) total += LinkShare(side, r);
  return total;
}

TEST(LinkSizingTest, UnshapedKeepsTheLoopbackDefaults) {
  const DdsSizing s = SizeForLink(FindLinkProfile("local"), Side::kRobot, Role::kExecutor);
  EXPECT_FALSE(s.shaped);
  EXPECT_EQ(s.max_message_size, 0u);
  EXPECT_EQ(s.flow_period_ms, 0u);
  EXPECT_EQ(s.flow_bytes_per_s(), 0);
  EXPECT_EQ(s.lease_s, 4);
  EXPECT_EQ(s.initial_acknack_s, 0.07);
}

TEST(LinkSizingTest, ASideTogetherStaysWithinItsShareOfTheLink) {
  const auto& bad = FindLinkProfile("drc-bad");
  const std::vector<Role> robot = {Role::kExecutor, Role::kPlanner, Role::kWorld, Role::kStore,
                                   Role::kClient};
  const std::vector<Role> ops = {Role::kClient, Role::kClient, Role::kClient, Role::kStore};
  EXPECT_NEAR(SideTotal(Side::kRobot, robot), 1.0, 1e-9);
  EXPECT_NEAR(SideTotal(Side::kOperator, ops), 0.9, 1e-9);
  double robot_bytes = 0;
  for (Role r : robot) robot_bytes += SizeForLink(bad, Side::kRobot, r).flow_bytes_per_s();
  // 60 % of 100 kbit/s; each controller rounds down to whole bytes per period.
  EXPECT_LE(robot_bytes, kDataFraction * 1e5 / 8 + 1);
  EXPECT_GT(robot_bytes, 0.95 * kDataFraction * 1e5 / 8);
}

TEST(LinkSizingTest, DrcBadIsSizedForItsTwoSecondRoundTrip) {
  const DdsSizing s = SizeForLink(FindLinkProfile("drc-bad"), Side::kOperator, Role::kClient);
  EXPECT_TRUE(s.shaped);
  EXPECT_EQ(s.max_message_size, kLinkMaxMessage);
  EXPECT_EQ(s.lease_s, 14);
  EXPECT_EQ(s.announce_s, 3.5);
  EXPECT_EQ(s.heartbeat_s, 3);
  EXPECT_EQ(s.nack_suppression_s, 2);
  EXPECT_EQ(s.initial_acknack_s, 2.5);
  EXPECT_EQ(s.status_period_s, 2);  // one executor status per round trip
  // A client's share: 0.25 of 60 % of 12.5 kB/s, in periods of one full datagram.
  EXPECT_EQ(s.flow_period_ms, 747u);
  EXPECT_EQ(s.flow_bytes_per_period, 1400);
  EXPECT_NEAR(s.flow_bytes_per_s(), 1875, 2);
  // A secure participant's datagrams hold its handshake, and its periods one of them.
  const DdsSizing secure =
      SizeForLink(FindLinkProfile("drc-bad"), Side::kOperator, Role::kClient, 6144);
  EXPECT_EQ(secure.max_message_size, 6144u);
  EXPECT_GE(secure.flow_bytes_per_period, 6144);
}

TEST(LinkSizingTest, AcousticIsSizedForItsTenSecondRoundTrip) {
  const DdsSizing s = SizeForLink(FindLinkProfile("acoustic"), Side::kRobot, Role::kExecutor);
  // Each of these would take more than a tenth of 10 kbit/s at the round trip's periods:
  // the link statistics every 20 s, the state and status of a robot at rest at their rates.
  EXPECT_EQ(s.lease_s, 54);
  EXPECT_EQ(s.idle_repeat_s, 274);
  EXPECT_EQ(s.heartbeat_s, 15);
  EXPECT_EQ(s.nack_suppression_s, 10);
  EXPECT_EQ(s.initial_acknack_s, 12.5);
  EXPECT_NEAR(s.flow_bytes_per_s(), 0.6 * 0.5 * 1250, 1);
  EXPECT_EQ(s.stats_period_s, 116) << "link statistics within a quarter of a quiet link's tenth";
  // Together within half of 125 B/s.
  EXPECT_LE(kRepeatBytes / s.idle_repeat_s + kStatsBytes / s.stats_period_s, 125 * 0.5);
}

TEST(LinkSizingTest, LinkStatisticsGoRightAfterTheCommandsEverySecondOrTwoRoundTrips) {
  EXPECT_EQ(SizeForLink(FindLinkProfile("local"), Side::kRobot, Role::kExecutor).stats_period_s, 1);
  EXPECT_EQ(SizeForLink(FindLinkProfile("drc-good"), Side::kRobot, Role::kExecutor).stats_period_s,
            2);
  const DdsSizing s = SizeForLink(FindLinkProfile("drc-bad"), Side::kOperator, Role::kClient);
  EXPECT_EQ(s.stats_period_s, 12);  // 3.6 kB a round in a quarter of 1250 B/s
  int commands = 0, stats = 0;
  for (const auto& p : s.priorities) {
    if (p.topic == "jig/executor_commands") commands = p.priority;
    if (p.topic == "jig/link_stats") stats = p.priority;
  }
  EXPECT_EQ(stats, commands + 1);
  for (const auto& p : s.priorities) {
    if (p.topic != "jig/estop" && p.topic != "jig/executor_commands") {
      EXPECT_GE(p.priority, stats) << p.topic;
    }
  }
}

TEST(LinkSizingTest, EstopAndCommandsGoFirstTheTruthLast) {
  const DdsSizing s = SizeForLink(FindLinkProfile("drc"), Side::kOperator, Role::kClient);
  auto priority = [&](const std::string& topic) {
    for (const auto& p : s.priorities) {
      if (p.topic == topic) return p.priority;
    }
    return 0;
  };
  EXPECT_LT(priority("jig/executor_commands"), priority("jig/fixtures"));
  EXPECT_LT(priority("jig/fixtures"), priority("jig/world_map"));
  EXPECT_LT(priority("jig/plan_results"), priority("jig/executor_status"));
  EXPECT_LT(priority("jig/executor_status"), priority("jig/robot_state"));
  EXPECT_LT(priority("jig/robot_state"), priority("jig/truth"));
  for (const auto& p : s.priorities) {
    EXPECT_LE(p.priority, priority("jig/truth")) << p.topic;
    EXPECT_GE(p.priority, -10);
    EXPECT_LE(p.priority, 10);
  }
}

TEST(LinkSizingTest, RolesAndSidesByName) {
  EXPECT_EQ(RoleOf("jig-executor"), Role::kExecutor);
  EXPECT_EQ(RoleOf("jig-planner"), Role::kPlanner);
  EXPECT_EQ(RoleOf("jig-world"), Role::kWorld);
  EXPECT_EQ(RoleOf("jig-store"), Role::kStore);
  EXPECT_EQ(RoleOf("jig:ana"), Role::kClient);
  EXPECT_EQ(RoleOf("jig-mission"), Role::kOther);
  EXPECT_EQ(RoleOf("jig-bridge"), Role::kBridge);
  EXPECT_EQ(ParseSide("robot"), Side::kRobot);
  EXPECT_EQ(ParseSide("operator"), Side::kOperator);
  EXPECT_THROW_MESSAGE(ParseSide("moon"), "link side must be robot or operator (got 'moon')");
}

TEST(LinkSizingTest, ABridgeCarriesItsWholeSideAndAnnouncesItselfWithinAQuietLink) {
  const auto& acoustic = FindLinkProfile("acoustic");
  const DdsSizing bridge = SizeForLink(acoustic, Side::kRobot, Role::kBridge);
  const DdsSizing executor = SizeForLink(acoustic, Side::kRobot, Role::kExecutor);
  EXPECT_DOUBLE_EQ(LinkShare(Side::kRobot, Role::kBridge), 1.0);
  EXPECT_DOUBLE_EQ(LinkShare(Side::kOperator, Role::kBridge), 1.0);
  EXPECT_NEAR(bridge.flow_bytes_per_s(), kDataFraction * 1e4 / 8, 1);
  // Two bridges' announcements (kAnnounceBytes each) at 40 % of a tenth of 10 kbit/s.
  EXPECT_EQ(bridge.announce_s, 44);
  EXPECT_EQ(bridge.lease_s, 176);
  EXPECT_GT(bridge.announce_s, executor.announce_s);
  // Over drc-bad the same share is a few seconds; the round trip's lease still holds.
  const DdsSizing bad = SizeForLink(FindLinkProfile("drc-bad"), Side::kOperator, Role::kBridge);
  EXPECT_EQ(bad.announce_s, 5);
  EXPECT_EQ(bad.lease_s, 20);
}

TEST(LinkSizingTest, RefusesANegativeRate) {
  LinkProfile p;
  p.name = "custom";
  p.states = {LinkState{-5, 1, 0}};
  EXPECT_THROW_MESSAGE(SizeForLink(p, Side::kRobot, Role::kClient),
                       "link profile 'custom' has a negative rate or delay (got -5 bit/s, 1 s)");
}

// config/dds/PROFILE.xml is what SizeForLink says: edited by hand, it would mislead.
TEST(LinkSizingTest, TheShippedXmlProfilesAreTheTable) {
  for (const auto& p : LinkProfiles()) {
    if (!p.shaped()) continue;
    const std::string path = std::string(JIG_SOURCE_DIR) + "/config/dds/" + p.name + ".xml";
    std::ifstream in(path);
    ASSERT_TRUE(in) << "missing " << path << " (jig-link --dds-profiles config/dds writes it)";
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), DdsProfilesXml(p))
        << path << " differs from the table: jig-link --dds-profiles config/dds rewrites it";
  }
  EXPECT_THROW_MESSAGE(DdsProfilesXml(FindLinkProfile("local")),
                       "link profile 'local' is not shaped: Fast DDS' defaults apply");
}

TEST(LinkSizingTest, XmlProfilesCarryTheSizing) {
  const std::string xml = DdsProfilesXml(FindLinkProfile("drc-bad"));
  EXPECT_NE(xml.find("<participant profile_name=\"jig.drc-bad.operator.client\">"),
            std::string::npos);
  EXPECT_NE(xml.find("<!-- flow controller jig.link: HIGH_PRIORITY, 1400 bytes every 747 ms -->"),
            std::string::npos);
  EXPECT_NE(xml.find("<maxMessageSize>1400</maxMessageSize>"), std::string::npos);
  EXPECT_NE(xml.find("<initialAcknackDelay><sec>2</sec><nanosec>500000000</nanosec>"),
            std::string::npos);
}

}  // namespace
}  // namespace jig::link
