// The drc-bad scenario of the link tests (link_test.cpp plain, secure_link_test.cpp
// under DDS Security): real services and clients on either side of a shaped link.
#pragma once

#include <gtest/gtest.h>
#include <harness.h>
#include <jig/link/harness.h>

#include <chrono>
#include <iostream>
#include <map>
#include <string>

#include "link_namespaces.h"

namespace jig::link {

using jig::testing::WithEnv;

// The real services on the robot side, two operators' clients on either side of a
// drc-bad link (100 kbit/s, 1 s one way), shaped below DDS: a fixture edit arrives one
// link delay after it was written, and a plan round trip works. Every participant is
// sized to its share of its side of the link (link::SizeForLink), and the link filter
// keeps discovery's repeated acknowledgements and heartbeats off it.
// `dir` holds the logs, `tag` names the link's namespaces, every participant is on
// `domain_id`; with a `security_dir` (scripts/pki's, with ana a supervisor and ben a
// fixturer) every process loads its identity from it.
// With `gateway`, each side's jig-bridge is its only participant on the link (its logs in
// `dir` too), and every process is on its side's own domain.
inline void CrossADrcBadLink(const std::string& dir, const std::string& tag, int domain_id,
                             const std::string& security_dir, bool gateway = false) {
  using jig::testing::Bin;
  using jig::testing::Process;
  using jig::testing::ReadFile;

  HarnessOptions options;
  options.profile = FindLinkProfile("drc-bad");
  options.tag = tag;
  if (gateway) {
    options.bridge = Bin("jig-bridge");
    options.domain = domain_id;
    options.bridge_log_dir = dir;
  }
  LinkHarness link(options);
  // Every process of either side: the link's transport, and the deployment's identities.
  const auto env = [&](Side side) {
    auto e = link.Environment(side);
    if (!security_dir.empty()) e["JIG_SECURITY"] = security_dir;
    return e;
  };
  const std::string scene = std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene";
  auto robot = [&](std::vector<std::string> args, const std::string& log) {
    return Process(link.Command(Side::kRobot, args), dir + "/" + log, WithEnv(env(Side::kRobot)));
  };
  const std::string domain = std::to_string(domain_id);
  Process world =
      robot({Bin("jig-world"), "--domain", domain, "--scene", scene, "--no-watch"}, "world.log");
  Process executor = robot({Bin("jig-executor"), "--domain", domain, "--scene", scene, "--base",
                            "0 -0.55 0 0 0 0", "--link", "drc-bad"},
                           "executor.log");
  Process planner = robot({Bin("jig-planner"), "--domain", domain}, "planner.log");
  ASSERT_TRUE(
      jig::testing::WaitForText(dir + "/planner.log", "world 'valves'", std::chrono::seconds(30)))
      << ReadFile(dir + "/planner.log");
  // ben stands next to the robot; ana is across the link.
  auto client = [&](Side side, const std::string& name, const std::string& script) {
    jig::testing::WriteFile(dir + "/" + name + ".jig", script);
    return Process(link.Command(side, {Bin("jig"), "--operator", name, "--domain", domain, "--json",
                                       "--script", dir + "/" + name + ".jig"}),
                   dir + "/" + name + ".log", WithEnv(env(side)));
  };
  // ben's mark reaching ana says that both sides have found each other.
  Process ben = client(Side::kRobot, "ben",
                       "fixture create Point BenMark pose=\"0 0 0 0 0 0\"\n"
                       "wait fixture LeverValve timeout=120\nwait plan ana-1 timeout=150\n");
  Process ana = client(
      Side::kOperator, "ana",
      "wait fixture BenMark timeout=90\nsleep 3\n"
      "fixture create GraspCylinder LeverHandle radius=0.015 length=0.2 pregrasp_offset=0.12 "
      "pose=\"1.10 -0.67 1.00 0 0 0.7071067811865475 0.7071067811865476\"\n"
      "fixture create Axis LeverValve target=LeverHandle points=\"0 0.1 0; 0 0 0.1; 0 -0.1 0\" "
      "labels=\"min:0 max:90deg goal:90deg\" pose=\"1.10 -0.55 1.00 0 0 0\"\n"
      "wizard valve LeverHandle LeverValve\nplan send budget=10\nwait plan timeout=150\n"
      "wait link timeout=60\nsleep 12\nlink\n");
  ASSERT_TRUE(ana.Wait(std::chrono::seconds(240)).has_value()) << ReadFile(dir + "/ana.log");
  ASSERT_TRUE(ben.Wait(std::chrono::seconds(60)).has_value()) << ReadFile(dir + "/ben.log");
  const std::string alog = dir + "/ana.log", blog = dir + "/ben.log";

  // The edit arrived on the robot's side, one link delay after it was written.
  const auto waited = jig::testing::Results(blog, "wait fixture");
  ASSERT_EQ(waited.size(), 1u) << ReadFile(blog);
  EXPECT_EQ(jig::testing::Field(waited[0], "ok"), "true") << waited[0];
  double latency = -1;
  for (const auto& e : jig::testing::Events(blog, "created")) {
    if (e["fixture"] == "LeverValve") {
      latency = (e["applied_ns"].get<double>() - e["written_ns"].get<double>()) / 1e9;
    }
  }
  std::cout << "a fixture edit took " << latency << " s to cross the link\n";
  EXPECT_NEAR(latency, 1.0, 0.2) << ReadFile(blog);

  // A plan round trip across the link: the request out, the answer back to both.
  const auto plans = jig::testing::Results(alog, "wait plan");
  ASSERT_EQ(plans.size(), 1u) << ReadFile(alog) << ReadFile(dir + "/planner.log");
  EXPECT_EQ(jig::testing::Field(plans[0], "ok"), "true") << plans[0];
  const auto ben_plans = jig::testing::Results(blog, "wait plan");
  ASSERT_EQ(ben_plans.size(), 1u) << ReadFile(blog);
  EXPECT_EQ(jig::testing::Field(ben_plans[0], "ok"), "true") << ben_plans[0];

  // The link as both ends measured it (jig/link_stats): ana's round trip to the executor
  // and the executor's own (to its slowest operator, ana) are the profile's, 2 s, within
  // 20 %; both ends count bytes, per topic too. Samples go every 4 s here: ana waits for a
  // few (one measurement alone may have queued behind the services' start-up traffic).
  const auto links = jig::testing::Results(alog, "link");
  ASSERT_EQ(links.size(), 1u) << ReadFile(alog);
  const jig::testing::Json& l = links[0];
  std::cout << "ana's link: " << l.dump() << "\n";
  // A figure by its JSON pointer ("/topics/jig~1fixtures/tx_bytes"), -1 when absent.
  const auto figure = [&l](const std::string& pointer) {
    const jig::testing::Json::json_pointer at(pointer);
    return l.contains(at) && l[at].is_number() ? l[at].get<double>() : -1.0;
  };
  ASSERT_EQ(l.value("ok", false), true) << l.dump();
  EXPECT_EQ(l.value("peer", ""), "jig-executor") << l.dump();
  EXPECT_NEAR(figure("/rtt_ms"), 2000, 400) << l.dump();
  EXPECT_GT(figure("/rx_bytes"), 0) << l.dump();
  EXPECT_GT(figure("/tx_bytes"), 0) << l.dump();
  EXPECT_GT(figure("/topics/jig~1fixtures/tx_bytes"), 0) << l.dump();
  EXPECT_GT(figure("/topics/jig~1plan_results/rx_bytes"), 0) << l.dump();
  EXPECT_NEAR(figure("/peers/jig-executor/own_rtt_ms"), 2000, 400) << l.dump();
  EXPECT_GT(figure("/peers/jig-executor/tx_bytes"), 0) << l.dump();
  EXPECT_EQ(l.value(jig::testing::Json::json_pointer("/peers/jig-executor/side"), ""), "robot")
      << l.dump();
}

}  // namespace jig::link
