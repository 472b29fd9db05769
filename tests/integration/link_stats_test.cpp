// The link statistics on loopback (jig/link_stats): the real executor and two real clients
// measure each other's round trip by probe and echo and count their bytes, per topic too.
// The shaped drc-bad link's figures are checked in link_test.cpp (label "link").
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <string>

#include "harness.h"
#include "readiness.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

// A figure of `j` by its JSON pointer ("/topics/jig~1fixtures/tx_bytes"); -1 when absent.
double Figure(const Json& j, const std::string& pointer) {
  const Json::json_pointer at(pointer);
  return j.contains(at) && j[at].is_number() ? j[at].get<double>() : -1.0;
}

TEST(IntegrationTest, BothEndsMeasureTheLinkAndCountItsBytesPerTopic) {
  const std::string dir = TestDir("link_stats");
  const std::string domain = std::to_string(TestDomain());
  Process executor({Bin("jig-executor"), "--domain", domain, "--scene",
                    std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene"},
                   dir + "/executor.log");
  Readiness ready;
  ASSERT_TRUE(ready.WaitForExecutor(20s)) << ready.missing() << ReadFile(executor.log());
  Process ben = StartClient(dir, "ben", "wait fixture Mark timeout=20\nsleep 4\nlink\n");
  Process ana = StartClient(dir, "ana",
                            "wait link timeout=20\nfixture create Point Mark pose=\"0 0 0 0 0 0\"\n"
                            "sleep 4\nlink\nhelp link\nlink extra\n");
  ASSERT_TRUE(ana.Wait(60s).has_value()) << ReadFile(dir + "/ana.log");
  ASSERT_TRUE(ben.Wait(60s).has_value()) << ReadFile(dir + "/ben.log");

  const auto waited = Results(dir + "/ana.log", "wait link");
  ASSERT_EQ(waited.size(), 1u) << ReadFile(dir + "/ana.log");
  EXPECT_EQ(waited[0].value("ok", false), true) << waited[0].dump();
  const auto links = Results(dir + "/ana.log", "link");
  ASSERT_EQ(links.size(), 2u) << ReadFile(dir + "/ana.log");
  const Json& l = links[0];
  ASSERT_EQ(l.value("ok", false), true) << l.dump();
  // The round trip to the executor over loopback: well under 100 ms, and measured more
  // than once (a sample a second each way).
  EXPECT_EQ(l.value("peer", ""), "jig-executor") << l.dump();
  EXPECT_GT(Figure(l, "/rtt_ms"), 0) << l.dump();
  EXPECT_LT(Figure(l, "/rtt_ms"), 100) << l.dump();
  EXPECT_GE(Figure(l, "/rtt_samples"), 2) << l.dump();
  EXPECT_EQ(l.value("state", ""), "up") << l.dump();
  // Bytes each way, and per topic: the fixture ana wrote went out on jig/fixtures, the
  // robot's state came in on jig/robot_state; every byte is some topic's (or control's).
  EXPECT_GT(Figure(l, "/rx_bytes_per_s"), 0) << l.dump();
  EXPECT_GT(Figure(l, "/tx_bytes_per_s"), 0) << l.dump();
  EXPECT_GT(Figure(l, "/topics/jig~1fixtures/tx_bytes"), 0) << l.dump();
  EXPECT_GT(Figure(l, "/topics/jig~1robot_state/rx_bytes"), 0) << l.dump();
  EXPECT_GT(Figure(l, "/topics/(discovery)/tx_bytes"), 0) << l.dump();
  double tx = 0, rx = 0;
  for (const auto& [topic, bytes] : l["topics"].items()) {
    tx += bytes.value("tx_bytes", 0.0);
    rx += bytes.value("rx_bytes", 0.0);
  }
  EXPECT_NEAR(tx, Figure(l, "/tx_bytes"), 0.02 * Figure(l, "/tx_bytes")) << l.dump();
  EXPECT_NEAR(rx, Figure(l, "/rx_bytes"), 0.02 * Figure(l, "/rx_bytes")) << l.dump();
  // The other ends' own figures: the executor's round trip to its clients, and ben's.
  EXPECT_EQ(l.value(Json::json_pointer("/peers/jig-executor/side"), ""), "operator")
      << "unshaped: every participant is on the operator's side\n"
      << l.dump();
  EXPECT_GT(Figure(l, "/peers/jig-executor/own_rtt_ms"), 0) << l.dump();
  EXPECT_LT(Figure(l, "/peers/jig-executor/own_rtt_ms"), 100) << l.dump();
  EXPECT_GT(Figure(l, "/peers/jig-executor/tx_bytes"), 0) << l.dump();
  EXPECT_GT(Figure(l, "/peers/jig:ben/rtt_ms"), 0) << l.dump();
  // No command here is slow to reach the robot.
  EXPECT_TRUE(Events(dir + "/ana.log", "slow_link").empty()) << ReadFile(dir + "/ana.log");
  // `link` takes nothing more.
  EXPECT_EQ(links[1].value("ok", true), false);
  EXPECT_EQ(links[1].value("error", ""), "usage: link") << links[1].dump();

  const auto ben_links = Results(dir + "/ben.log", "link");
  ASSERT_EQ(ben_links.size(), 1u) << ReadFile(dir + "/ben.log");
  EXPECT_LT(Figure(ben_links[0], "/rtt_ms"), 100) << ben_links[0].dump();
  EXPECT_GT(Figure(ben_links[0], "/topics/jig~1fixtures/rx_bytes"), 0) << ben_links[0].dump();

  executor.Signal(SIGTERM);
  EXPECT_EQ(executor.Wait(10s), 0);
  EXPECT_NE(ReadFile(executor.log()).find("jig-executor: link: round trip "), std::string::npos)
      << ReadFile(executor.log());
}

}  // namespace
}  // namespace jig::testing
