// A sample no reader can deserialise (a faulty or hostile writer's), sent over real DDS
// to a real client: it is not read as a fixture, and the samples after it still arrive.
// Before GuardedType the client aborted on either sample: Fast CDR's BadParamException
// ("Unexpected CDR type received in Cdr::read_encapsulation", "Unexpected byte value in
// Cdr::deserialize(bool), expected 0 or 1") left the generated deserialize on Fast DDS's
// receive thread, where nothing catches it.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "harness.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

void SendUnreadableThenAGoodOne(const std::string& how) {
  const std::string dir = TestDir("hostile_" + how);
  Process ana = StartClient(dir, "ana", "wait fixture After timeout=40\nsleep 0.5\nfixture list\n");
  Process inject({Bin("jig-test-inject"), "--domain", std::to_string(TestDomain()), "--name",
                  "Hostile", "--param", "radius=0.05", "--param", "length=0.3", "--hostile", how},
                 dir + "/inject.log");
  ASSERT_EQ(inject.Wait(30s), 0) << ReadFile(dir + "/inject.log");
  Process zed = StartClient(dir, "zed",
                            "fixture create GraspCylinder After radius=0.05 length=0.3\nsleep 1\n");
  ASSERT_EQ(zed.Wait(60s), 0) << ReadFile(dir + "/zed.log");
  ASSERT_EQ(ana.Wait(60s), 0) << ReadFile(dir + "/ana.log");
  const auto list = Results(dir + "/ana.log", "fixture list");
  ASSERT_EQ(list.size(), 1u) << ReadFile(dir + "/ana.log");
  EXPECT_EQ(Names(list[0], "fixtures", "name"), std::vector<std::string>{"After"}) << list[0];
  // Nothing of the unreadable sample became a fixture: at most an empty sample was
  // dropped with its reason.
  EXPECT_TRUE(Events(dir + "/ana.log", "created").size() == 1u) << ReadFile(dir + "/ana.log");
  for (const auto& dropped : Events(dir + "/ana.log", "dropped")) {
    EXPECT_EQ(Field(dropped, "fixture"), "") << dropped;
  }
}

TEST(HostileTest, AnUnknownEncapsulationIsDroppedAndTheNextSampleArrives) {
  SendUnreadableThenAGoodOne("encapsulation");
}

TEST(HostileTest, ABadBooleanByteIsDroppedAndTheNextSampleArrives) {
  SendUnreadableThenAGoodOne("boolean");
}

}  // namespace
}  // namespace jig::testing
