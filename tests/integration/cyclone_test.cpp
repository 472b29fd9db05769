// Interoperability with Cyclone DDS: jig-cyclone-fixtures (Cyclone DDS, types from jig's own
// idl/fixture.idl by Cyclone's idlc) and jig clients (Fast DDS) on one domain, in both
// directions.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "harness.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

// The parameter `name` of a decoded fixture.
const Json* Param(const Json& fixture, const std::string& name) {
  for (const auto& p : fixture["params"]) {
    if (p["name"] == name) return &p;
  }
  return nullptr;
}

TEST(CycloneTest, ACycloneReaderDecodesAFixtureAJigClientCreates) {
  const std::string dir = TestDir("cyclone_read");
  const std::string domain = std::to_string(TestDomain());
  Process cyclone(
      {Bin("jig-cyclone-fixtures"), "--domain", domain, "read", "--count", "2", "--timeout", "60"},
      dir + "/cyclone.log");
  // The client waits until the Cyclone reader matched its fixtures writer: the partitions, type
  // name and QoS agree.
  Process ana =
      StartClient(dir, "ana",
                  "wait readers 1 timeout=30\n"
                  "fixture create GraspCylinder Handle radius=0.031 length=0.25 gripper=left "
                  "pose=\"0.5 -0.25 1.125 0 0 0.7071067811865475 0.7071067811865476\"\n"
                  "fixture create Axis Valve target=Handle points=\"0 0.1 0; 0 0 0.1; 0 -0.1 0\" "
                  "labels=\"min:0 max:90deg goal:90deg\" pose=\"1 2 3 0 0 0\"\n"
                  "fixture show Handle\n");
  ASSERT_TRUE(ana.Wait(60s).has_value());
  ASSERT_EQ(cyclone.Wait(70s), 0) << ReadFile(cyclone.log()) << ReadFile(dir + "/ana.log");
  const auto readers = Results(dir + "/ana.log", "wait readers");
  ASSERT_EQ(readers.size(), 1u) << ReadFile(dir + "/ana.log");
  EXPECT_EQ(Field(readers[0], "ok"), "true") << readers[0];

  std::vector<Json> fixtures;
  for (const auto& line : JsonLines(cyclone.log())) {
    if (Field(line, "type") == "fixture") fixtures.push_back(line);
  }
  ASSERT_EQ(fixtures.size(), 2u) << ReadFile(cyclone.log());
  const Json& f = fixtures[0].at("name") == "Handle" ? fixtures[0] : fixtures[1];
  const Json& valve = fixtures[0].at("name") == "Handle" ? fixtures[1] : fixtures[0];
  EXPECT_EQ(Field(f, "name"), "Handle");
  EXPECT_EQ(Field(f, "kind"), "GraspCylinder");
  EXPECT_EQ(Field(f, "parent"), "world");
  EXPECT_EQ(f["position"], Json::parse("[0.5, -0.25, 1.125]")) << f;
  const auto& q = f["orientation"];
  EXPECT_NEAR(q[0].get<double>(), 0, 1e-15);
  EXPECT_NEAR(q[1].get<double>(), 0, 1e-15);
  EXPECT_NEAR(q[2].get<double>(), 0.7071067811865475, 1e-15);
  EXPECT_NEAR(q[3].get<double>(), 0.7071067811865476, 1e-15);
  EXPECT_EQ(Field(f, "deleted"), "false");
  EXPECT_EQ(Field(f["stamp"], "author"), "ana");
  EXPECT_EQ(Field(f["stamp"], "generation"), "1");
  EXPECT_EQ(Field(f["stamp"], "revision"), "1");
  // Every parameter of the kind, typed, the given ones exactly and the defaults filled in.
  ASSERT_EQ(f["params"].size(), 7u) << f;
  const Json* radius = Param(f, "radius");
  ASSERT_NE(radius, nullptr) << f;
  EXPECT_EQ(Field(*radius, "type"), "PARAM_NUMBER");
  EXPECT_EQ((*radius)["numbers"], Json::parse("[0.031]"));
  EXPECT_EQ((*Param(f, "length"))["numbers"], Json::parse("[0.25]"));
  EXPECT_EQ((*Param(f, "pregrasp_offset"))["numbers"], Json::parse("[0.15]"));
  EXPECT_EQ(Field(*Param(f, "gripper"), "type"), "PARAM_TEXT");
  EXPECT_EQ(Field(*Param(f, "gripper"), "text"), "left");
  // Points, labels and vectors too.
  EXPECT_EQ(Field(valve, "kind"), "Axis");
  EXPECT_EQ(valve["position"], Json::parse("[1.0, 2.0, 3.0]"));
  ASSERT_NE(Param(valve, "points"), nullptr) << valve;
  EXPECT_EQ(Field(*Param(valve, "points"), "type"), "PARAM_POINTS");
  EXPECT_EQ((*Param(valve, "points"))["numbers"],
            Json::parse("[0.0, 0.1, 0.0, 0.0, 0.0, 0.1, 0.0, -0.1, 0.0]"));
  const Json& labels = *Param(valve, "labels");
  EXPECT_EQ(Field(labels, "type"), "PARAM_LABELS");
  EXPECT_EQ(labels["labels"], Json::parse(R"(["goal", "max", "min"])"));
  EXPECT_EQ(labels["numbers"], Json::array({M_PI / 2, M_PI / 2, 0.0}));
  EXPECT_EQ(Field(*Param(valve, "center"), "type"), "PARAM_VECTOR");
  EXPECT_EQ(Field(*Param(valve, "target"), "text"), "Handle");
}

TEST(CycloneTest, ACycloneWritersFixtureReachesAJigClient) {
  const std::string dir = TestDir("cyclone_write");
  const std::string domain = std::to_string(TestDomain());
  Process ben =
      StartClient(dir, "ben", "wait fixture Pipe timeout=60\nfixture show Pipe\nfixture list\n");
  Process cyclone({Bin("jig-cyclone-fixtures"),
                   "--domain",
                   domain,
                   "write",
                   "Pipe",
                   "--kind",
                   "GraspCylinder",
                   "--pose",
                   "0.75 0.5 1.25 1 0 0 0",
                   "--number",
                   "radius=0.045",
                   "--number",
                   "length=0.3",
                   "--number",
                   "grasp_offset=0",
                   "--number",
                   "pregrasp_offset=0.2",
                   "--number",
                   "roll_range=0",
                   "--number",
                   "slide_range=0.5",
                   "--text",
                   "gripper=right",
                   "--readers",
                   "1",
                   "--timeout",
                   "40",
                   "--linger",
                   "3"},
                  dir + "/cyclone.log");
  ASSERT_EQ(cyclone.Wait(60s), 0) << ReadFile(cyclone.log());
  ASSERT_TRUE(ben.Wait(60s).has_value());
  const std::string log = dir + "/ben.log";
  const auto waited = Results(log, "wait fixture");
  ASSERT_EQ(waited.size(), 1u) << ReadFile(log);
  EXPECT_EQ(Field(waited[0], "ok"), "true") << waited[0] << ReadFile(cyclone.log());
  const auto shown = Results(log, "fixture show");
  ASSERT_EQ(shown.size(), 1u) << ReadFile(log);
  const Json& f = shown[0]["fixture"];
  EXPECT_EQ(Field(f, "name"), "Pipe");
  EXPECT_EQ(Field(f, "kind"), "GraspCylinder");
  EXPECT_EQ(Field(f, "author"), "cyclone");
  EXPECT_EQ(Field(f, "revision"), "1");
  EXPECT_EQ(Field(f, "parent"), "world");
  EXPECT_EQ(Field(f, "world_pose"), "0.7500 0.5000 1.2500 0.0000 0.0000 0.0000");
  EXPECT_EQ(Field(f["params"], "radius"), "0.045");
  EXPECT_EQ(Field(f["params"], "slide_range"), "0.5");
  EXPECT_EQ(Field(f["params"], "gripper"), "right");
  // Its constraints resolve like those of a fixture made in jig.
  EXPECT_FALSE(f["constraints"].empty()) << f;
  // No event said a sample was dropped.
  EXPECT_TRUE(Events(log, "dropped").empty()) << ReadFile(log);
}

}  // namespace
}  // namespace jig::testing
