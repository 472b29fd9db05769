#include <gtest/gtest.h>
#include <jig/link/link_monitor.h>

namespace jig::link {
namespace {

TEST(LinkMonitorTest, NothingIsKnownBeforeTheFirstMeasurement) {
  LinkMonitor monitor;
  const LinkFigures f = monitor.Figures(10);
  EXPECT_EQ(f.rtt_s, -1);
  EXPECT_EQ(f.state, "unknown");
  EXPECT_EQ(f.changed_s, -1);
  EXPECT_EQ(f.changes, 0);
  EXPECT_EQ(ShortLinkText(f), "rtt ?, Rx 0 B/s, Tx 0 B/s");
}

TEST(LinkMonitorTest, TheRoundTripIsTheMedianOfItsLevelAndOneOutlierIsNoChange) {
  LinkMonitor monitor;
  monitor.AddRoundTrip(1, 2.00);
  monitor.AddRoundTrip(3, 2.10);
  monitor.AddRoundTrip(5, 1.95);
  monitor.AddRoundTrip(7, 5.0);  // one datagram stuck behind a plan result
  monitor.AddRoundTrip(9, 2.05);
  const LinkFigures f = monitor.Figures(10);
  EXPECT_DOUBLE_EQ(f.rtt_s, 2.025);
  EXPECT_EQ(f.rtt_samples, 4);
  EXPECT_DOUBLE_EQ(f.last_rtt_s, 2.05);
  EXPECT_EQ(f.state, "up");
  EXPECT_EQ(f.changes, 1);
  EXPECT_EQ(f.changed_s, 1);
  EXPECT_EQ(f.change, "first round trip 2.0 s");
}

TEST(LinkMonitorTest, TheDrcLinkSwitchingIsAChangeTimedAtItsFirstMeasurement) {
  LinkMonitor monitor;
  for (int i = 0; i < 5; ++i) monitor.AddRoundTrip(i, 0.2 + 0.01 * (i % 2));
  monitor.AddRoundTrip(60, 2.0);
  EXPECT_EQ(monitor.Figures(60).changes, 1) << "one measurement is not yet a change";
  EXPECT_NEAR(monitor.Figures(60).rtt_s, 0.2, 0.011);
  monitor.AddRoundTrip(62, 2.04);
  const LinkFigures f = monitor.Figures(63);
  EXPECT_EQ(f.changes, 2);
  EXPECT_EQ(f.changed_s, 60);
  EXPECT_EQ(f.change, "round trip 200 ms -> 2.0 s");
  EXPECT_DOUBLE_EQ(f.rtt_s, 2.02);
  // And back.
  monitor.AddRoundTrip(120, 0.21);
  monitor.AddRoundTrip(121, 0.2);
  const LinkFigures back = monitor.Figures(122);
  EXPECT_EQ(back.changes, 3);
  EXPECT_EQ(back.changed_s, 120);
  EXPECT_NEAR(back.rtt_s, 0.205, 1e-9);
}

TEST(LinkMonitorTest, SmallJitterUnderTheFloorIsNoChange) {
  LinkMonitor monitor;
  monitor.AddRoundTrip(0, 0.001);
  for (int i = 1; i < 10; ++i) monitor.AddRoundTrip(i, 0.001 + 0.03 * (i % 2));
  EXPECT_EQ(monitor.Figures(10).changes, 1);
}

TEST(LinkMonitorTest, ASilenceAndTheReturnAreChanges) {
  LinkMonitor::Options options;
  options.silence_s = 20;
  LinkMonitor monitor(options);
  monitor.AddRoundTrip(0, 1.0);
  EXPECT_EQ(monitor.Figures(19).state, "up");
  const LinkFigures silent = monitor.Figures(25);
  EXPECT_EQ(silent.state, "silent");
  EXPECT_EQ(silent.changed_s, 20);
  EXPECT_EQ(silent.change, "silent: no round trip for 20.0 s");
  EXPECT_EQ(monitor.Figures(26).changes, 2) << "silent once, not at every look";
  monitor.AddRoundTrip(30, 10.0);
  const LinkFigures back = monitor.Figures(30);
  EXPECT_EQ(back.state, "up");
  EXPECT_EQ(back.changes, 3);
  EXPECT_EQ(back.rtt_s, 10.0) << "a new level after a silence, without confirmation";
  EXPECT_EQ(back.change, "back after a silence, round trip 10.0 s");
}

TEST(LinkMonitorTest, RatesAreTheCountersGrowthOverTheWindow) {
  LinkMonitor::Options options;
  options.rate_window_s = 10;
  LinkMonitor monitor(options);
  for (int t = 0; t <= 30; ++t) {
    // 1000 B/s in, 250 B/s out; from t=20 on 5000 B/s in.
    const std::uint64_t rx = t <= 20 ? 1000 * t : 20000 + 5000 * (t - 20);
    monitor.AddTraffic(t, rx, 250 * t, {{"jig/fixtures", 100u * t}});
  }
  const LinkFigures f = monitor.Figures(30);
  EXPECT_DOUBLE_EQ(f.rx_bytes_per_s, 5000);
  EXPECT_DOUBLE_EQ(f.tx_bytes_per_s, 250);
  EXPECT_EQ(f.rx_bytes, 70000u);
  EXPECT_EQ(f.tx_bytes, 7500u);
  EXPECT_EQ(f.tx_topic_bytes.at("jig/fixtures"), 3000u);
  EXPECT_EQ(ShortLinkText(f), "rtt ?, Rx 5.0 kB/s, Tx 250 B/s");
}

TEST(RoundTripProbeTest, AnEchoGivesTheRoundTripLessTheTimeTheEchoerHeldIt) {
  RoundTripProbe ana("jig:ana"), executor("jig-executor");
  const std::int64_t ms = 1000000;
  const std::uint32_t seq = ana.Next(1000 * ms);
  // One second on the way out; the executor holds it for 700 ms until its next sample.
  executor.Heard("jig:ana", seq, 1000 * ms, 50000 * ms);  // its clock: any origin
  const auto echoes = executor.TakeEchoes(50700 * ms);
  ASSERT_EQ(echoes.size(), 1u);
  EXPECT_EQ(echoes[0].node, "jig:ana");
  EXPECT_EQ(echoes[0].held_ns, 700 * ms);
  EXPECT_TRUE(executor.TakeEchoes(51000 * ms).empty()) << "each probe is echoed once";
  // One second back.
  const auto rtt = ana.Echoed(echoes[0], 3700 * ms);
  ASSERT_TRUE(rtt.has_value());
  EXPECT_NEAR(*rtt, 2.0, 1e-9);
}

TEST(RoundTripProbeTest, EchoesOfOthersOrOfAnEarlierRunAreNotRoundTrips) {
  RoundTripProbe ana("jig:ana");
  const std::uint32_t seq = ana.Next(5000);
  EXPECT_FALSE(ana.Echoed({"jig:ben", seq, 5000, 0}, 9000).has_value());
  EXPECT_FALSE(ana.Echoed({"jig:ana", seq, 4000, 0}, 9000).has_value()) << "other stamp";
  EXPECT_FALSE(ana.Echoed({"jig:ana", seq + 1, 5000, 0}, 9000).has_value()) << "not sent";
  EXPECT_TRUE(ana.Echoed({"jig:ana", seq, 5000, 0}, 9000).has_value());
  ana.Heard("jig:ana", 3, 1, 2);
  EXPECT_TRUE(ana.TakeEchoes(10).empty()) << "a node does not echo itself";
}

TEST(RoundTripProbeTest, OnlyTheLatestProbeOfEachPeerIsEchoed) {
  RoundTripProbe executor("jig-executor");
  executor.Heard("jig:ana", 1, 100, 1000);
  executor.Heard("jig:ana", 2, 200, 2000);
  executor.Heard("jig:ben", 7, 300, 2500);
  const auto echoes = executor.TakeEchoes(3000);
  ASSERT_EQ(echoes.size(), 2u);
  EXPECT_EQ(echoes[0].seq, 2u);
  EXPECT_EQ(echoes[0].held_ns, 1000);
  EXPECT_EQ(echoes[1].node, "jig:ben");
}

TEST(DeliveryEstimateTest, HalfTheRoundTripPlusWhatIsQueuedAtTheRate) {
  LinkFigures f;
  EXPECT_EQ(DeliveryEstimate(f, 0, 100, 1000), -1) << "unknown before a round trip";
  f.rtt_s = 2.0;
  EXPECT_DOUBLE_EQ(DeliveryEstimate(f, 0, 100, 0), 1.0);
  EXPECT_DOUBLE_EQ(DeliveryEstimate(f, 1500, 500, 1000), 3.0);
  f.rtt_s = 10.0;
  EXPECT_GT(DeliveryEstimate(f, 0, 100, 1250), kSlowCommandS);
}

TEST(LinkTextTest, BytesAndDurations) {
  EXPECT_EQ(BytesText(999), "999 B");
  EXPECT_EQ(BytesText(1234), "1.2 kB");
  EXPECT_EQ(BytesText(3.4e6), "3.4 MB");
  EXPECT_EQ(DurationText(0.85), "850 ms");
  EXPECT_EQ(DurationText(0.0004), "0.4 ms");
  EXPECT_EQ(DurationText(2.04), "2.0 s");
  EXPECT_EQ(DurationText(-1), "?");
}

}  // namespace
}  // namespace jig::link
