#include <gtest/gtest.h>
#include <jig/core/frames.h>
#include <support/expect_throw_message.h>

namespace jig::core {
namespace {

Fixture Make(const std::string& name, const FrameRef& parent, const Pose& pose) {
  Fixture f;
  f.name = name;
  f.kind = "Point";
  f.parent = parent;
  f.pose = pose;
  return f;
}

void Put(FixtureMap* map, const Fixture& f) { (*map)[f.name] = f; }

TEST(FramesTest, ResolvesAChainOfFixtures) {
  FixtureMap map;
  const Pose a = Pose::FromXyzRpy(1, 0, 0, 0, 0, M_PI / 2);
  const Pose b = Pose::FromXyzRpy(1, 0, 0, 0, 0, 0);
  const Pose c = Pose::FromXyzRpy(0, 0, 1, 0.3, 0, 0);
  Put(&map, Make("A", FrameRef::World(), a));
  Put(&map, Make("B", FrameRef::OfFixture("A"), b));
  Put(&map, Make("C", FrameRef::OfFixture("B"), c));
  EXPECT_TRUE(ResolveInWorld("A", map, nullptr).IsApprox(a));
  EXPECT_TRUE(
      ResolveInWorld("B", map, nullptr).IsApprox(Pose::FromXyzRpy(1, 1, 0, 0, 0, M_PI / 2)));
  EXPECT_TRUE(ResolveInWorld("C", map, nullptr).IsApprox(a * b * c));
}

TEST(FramesTest, ResolvesThroughALink) {
  FixtureMap map;
  const Pose palm = Pose::FromXyzRpy(0.5, 0.2, 1.0, 0, M_PI / 2, 0);
  const Pose tool = Pose::FromXyzRpy(0, 0, 0.1, 0, 0, 0);
  Put(&map, Make("Drill", FrameRef::Link("right_palm"), tool));
  Put(&map, Make("Bit", FrameRef::OfFixture("Drill"), tool));
  const LinkPoseProvider links = [&](const std::string& link) -> std::optional<Pose> {
    if (link == "right_palm") return palm;
    return std::nullopt;
  };
  EXPECT_TRUE(ResolveInWorld("Drill", map, links).IsApprox(palm * tool));
  EXPECT_TRUE(ResolveInWorld("Bit", map, links).IsApprox(palm * tool * tool));
  // Pitch +90 degrees turns z onto world +x: the bit is 0.2 m along +x from the palm.
  EXPECT_TRUE(ResolveInWorld("Bit", map, links).position.isApprox(Eigen::Vector3d(0.7, 0.2, 1.0)));
}

TEST(FramesTest, UnknownLinks) {
  FixtureMap map;
  Put(&map, Make("A", FrameRef::Link("gripper"), Pose::Identity()));
  Put(&map, Make("B", FrameRef::OfFixture("A"), Pose::Identity()));
  const char* kMessage = "link 'gripper' of fixture 'A' is unknown to the robot model";
  EXPECT_THROW_MESSAGE(ResolveInWorld("A", map, nullptr), kMessage);
  EXPECT_THROW_MESSAGE(ResolveInWorld("B", map, nullptr), kMessage);
  const LinkPoseProvider none = [](const std::string&) { return std::optional<Pose>(); };
  EXPECT_THROW_MESSAGE(ResolveInWorld("A", map, none), kMessage);
}

TEST(FramesTest, MissingAndDeletedFixtures) {
  FixtureMap map;
  Put(&map, Make("A", FrameRef::OfFixture("Gone"), Pose::Identity()));
  Put(&map, Make("B", FrameRef::OfFixture("T"), Pose::Identity()));
  Fixture tombstone = Make("T", FrameRef::World(), Pose::Identity());
  tombstone.deleted = true;
  Put(&map, tombstone);
  EXPECT_THROW_MESSAGE(ResolveInWorld("Nope", map, nullptr), "fixture 'Nope' does not exist");
  EXPECT_THROW_MESSAGE(ResolveInWorld("T", map, nullptr), "fixture 'T' does not exist");
  EXPECT_THROW_MESSAGE(ResolveInWorld("A", map, nullptr),
                       "parent fixture 'Gone' of 'A' does not exist");
  EXPECT_THROW_MESSAGE(ResolveInWorld("B", map, nullptr),
                       "parent fixture 'T' of 'B' does not exist");
}

TEST(FramesTest, ResolveReportsACycle) {
  FixtureMap map;
  Put(&map, Make("A", FrameRef::OfFixture("B"), Pose::Identity()));
  Put(&map, Make("B", FrameRef::OfFixture("C"), Pose::Identity()));
  Put(&map, Make("C", FrameRef::OfFixture("A"), Pose::Identity()));
  Put(&map, Make("D", FrameRef::OfFixture("D"), Pose::Identity()));
  EXPECT_THROW_MESSAGE(ResolveInWorld("A", map, nullptr), "cycle: A -> B -> C -> A");
  EXPECT_THROW_MESSAGE(ResolveInWorld("D", map, nullptr), "cycle: D -> D");
}

TEST(FramesTest, WalkParentsSaysWhereAChainEnds) {
  FixtureMap map;
  const Pose a = Pose::FromXyzRpy(1, 0, 0, 0, 0, M_PI / 2);
  const Pose b = Pose::FromXyzRpy(0, 1, 0, 0, 0.2, 0);
  Put(&map, Make("A", FrameRef::Link("palm"), a));
  Put(&map, Make("B", FrameRef::OfFixture("A"), b));
  Put(&map, Make("W", FrameRef::World(), b));
  Put(&map, Make("L", FrameRef::OfFixture("Gone"), b));
  Put(&map, Make("X", FrameRef::OfFixture("Y"), b));
  Put(&map, Make("Y", FrameRef::OfFixture("X"), b));

  const ParentChain on_link = WalkParents("B", map);
  EXPECT_EQ(on_link.end, ParentChain::End::kLink);
  EXPECT_EQ(on_link.end_name, "palm");
  EXPECT_EQ(on_link.Names(), (std::vector<std::string>{"B", "A"}));
  EXPECT_TRUE(on_link.InEndFrame().IsApprox(a * b));
  const Pose palm = Pose::FromXyzRpy(0, 0, 1, 0, 0, 0);
  EXPECT_TRUE(on_link.InEndFrame(palm).IsApprox(palm * a * b));

  EXPECT_EQ(WalkParents("W", map).end, ParentChain::End::kWorld);
  const ParentChain broken = WalkParents("L", map);
  EXPECT_EQ(broken.end, ParentChain::End::kMissing);
  EXPECT_EQ(broken.end_name, "Gone");
  const ParentChain missing = WalkParents("Nope", map);
  EXPECT_EQ(missing.end, ParentChain::End::kMissing);
  EXPECT_EQ(missing.end_name, "Nope");
  EXPECT_TRUE(missing.fixtures.empty());
  const ParentChain cycle = WalkParents("X", map);
  EXPECT_EQ(cycle.end, ParentChain::End::kCycle);
  EXPECT_EQ(cycle.end_name, "X");
  EXPECT_EQ(cycle.Names(), (std::vector<std::string>{"X", "Y"}));
}

TEST(FramesTest, CheckParentAcceptsGoodParents) {
  FixtureMap map;
  Put(&map, Make("A", FrameRef::World(), Pose::Identity()));
  Put(&map, Make("B", FrameRef::OfFixture("A"), Pose::Identity()));
  EXPECT_NO_THROW(CheckParent("X", FrameRef::World(), map));
  EXPECT_NO_THROW(CheckParent("X", FrameRef::Link("anything"), map));
  EXPECT_NO_THROW(CheckParent("X", FrameRef::OfFixture("B"), map));
  // Re-parenting A onto a fixture that does not hang from it.
  Put(&map, Make("C", FrameRef::World(), Pose::Identity()));
  EXPECT_NO_THROW(CheckParent("A", FrameRef::OfFixture("C"), map));
}

TEST(FramesTest, CheckParentRefusesSelfMissingAndCycles) {
  FixtureMap map;
  Put(&map, Make("A", FrameRef::World(), Pose::Identity()));
  Put(&map, Make("B", FrameRef::OfFixture("C"), Pose::Identity()));
  Put(&map, Make("C", FrameRef::OfFixture("A"), Pose::Identity()));
  Fixture tombstone = Make("T", FrameRef::World(), Pose::Identity());
  tombstone.deleted = true;
  Put(&map, tombstone);
  EXPECT_THROW_MESSAGE(CheckParent("A", FrameRef::OfFixture("A"), map),
                       "fixture 'A' cannot be its own parent");
  EXPECT_THROW_MESSAGE(CheckParent("A", FrameRef::OfFixture("Z"), map),
                       "parent fixture 'Z' of 'A' does not exist");
  EXPECT_THROW_MESSAGE(CheckParent("A", FrameRef::OfFixture("T"), map),
                       "parent fixture 'T' of 'A' does not exist");
  EXPECT_THROW_MESSAGE(CheckParent("A", FrameRef::OfFixture("B"), map),
                       "parent fixture:B of 'A' would make a cycle: A -> B -> C -> A");
  EXPECT_THROW_MESSAGE(CheckParent("A", FrameRef::OfFixture("C"), map),
                       "parent fixture:C of 'A' would make a cycle: A -> C -> A");
  // The map is only read.
  EXPECT_EQ(map.at("A").parent, FrameRef::World());
}

Fixture Written(Fixture f, std::uint64_t revision, const std::string& author,
                std::uint64_t session) {
  f.stamp.revision = revision;
  f.stamp.author = author;
  f.stamp.session = session;
  return f;
}

// ana put A under B while ben put B under A: the later write (revision, then author,
// session, name) is the one undone, whatever order a replica heard them in.
TEST(FramesTest, AConcurrentCycleIsUndoneAtTheLatestWrite) {
  FixtureMap map;
  Put(&map, Written(Make("A", FrameRef::OfFixture("B"), Pose::Identity()), 2, "ana", 7));
  Put(&map, Written(Make("B", FrameRef::OfFixture("A"), Pose::Identity()), 2, "ben", 3));
  Put(&map, Written(Make("C", FrameRef::OfFixture("A"), Pose::Identity()), 9, "zoe", 1));
  Put(&map, Written(Make("W", FrameRef::World(), Pose::Identity()), 5, "zoe", 1));
  const auto cycle = FindParentCycle("A", map);
  ASSERT_TRUE(cycle.has_value());
  EXPECT_EQ(cycle->undone, "B");  // revision 2 each: "ben" > "ana"
  EXPECT_EQ(cycle->undone_author, "ben");
  EXPECT_EQ(cycle->undone_session, 3u);
  EXPECT_EQ(cycle->undone_revision, 2u);
  EXPECT_EQ(cycle->members, (std::vector<std::string>{"B", "A"}));
  EXPECT_EQ(cycle->Text(), "B -> A -> B");
  // The same cycle seen from its other member.
  EXPECT_EQ(FindParentCycle("B", map)->undone, "B");
  // C hangs below the cycle but is no member of it; W is fine.
  EXPECT_FALSE(FindParentCycle("C", map).has_value());
  EXPECT_FALSE(FindParentCycle("W", map).has_value());
  EXPECT_FALSE(FindParentCycle("Nope", map).has_value());
  const auto all = FindParentCycles(map);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].undone, "B");
}

TEST(FramesTest, TheCycleRuleOrdersByRevisionThenAuthorSessionAndName) {
  const Fixture a = Written(Make("A", FrameRef::World(), Pose::Identity()), 3, "ana", 1);
  EXPECT_TRUE(
      LaterInCycle(a, Written(Make("B", FrameRef::World(), Pose::Identity()), 2, "zoe", 9)));
  EXPECT_TRUE(LaterInCycle(Written(a, 3, "ben", 1), a));
  EXPECT_TRUE(LaterInCycle(Written(a, 3, "ana", 2), a));
  Fixture z = a;
  z.name = "Z";
  EXPECT_TRUE(LaterInCycle(z, a));
  EXPECT_FALSE(LaterInCycle(a, a));
  // Three members: the latest of the three is undone.
  FixtureMap map;
  Put(&map, Written(Make("A", FrameRef::OfFixture("B"), Pose::Identity()), 4, "ana", 1));
  Put(&map, Written(Make("B", FrameRef::OfFixture("C"), Pose::Identity()), 6, "ana", 1));
  Put(&map, Written(Make("C", FrameRef::OfFixture("A"), Pose::Identity()), 5, "ben", 2));
  const auto cycles = FindParentCycles(map);
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_EQ(cycles[0].undone, "B");
  EXPECT_EQ(cycles[0].Text(), "B -> C -> A -> B");
}

}  // namespace
}  // namespace jig::core
