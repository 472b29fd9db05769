#include <gtest/gtest.h>
#include <jig/core/fixture_store.h>
#include <support/expect_throw_message.h>

#include <algorithm>
#include <random>

namespace jig::core {
namespace {

const Author kAlice{"alice", 1};
const Author kBob{"bob", 2};
const Author kCarol{"carol", 3};

std::map<std::string, std::string> Cylinder() { return {{"radius", "0.05"}, {"length", "0.3"}}; }

Fixture Create(const FixtureStore& store, const Author& who, const std::string& name = "G1") {
  return store.PrepareCreate(who, "GraspCylinder", name, FrameRef::World(), Pose{}, Cylinder());
}

using ::jig::test::ErrorOf;

TEST(FixtureStoreTest, CreateFillsStampAndDefaults) {
  FixtureStore store;
  Fixture f = Create(store, kAlice);
  EXPECT_EQ(f.stamp.generation, 1u);
  EXPECT_EQ(f.stamp.revision, 1u);
  EXPECT_EQ(f.stamp.base_revision, 0u);
  EXPECT_EQ(f.stamp.author, "alice");
  EXPECT_FALSE(f.auto_named);
  EXPECT_GT(f.params.size(), 2u);  // defaults filled
  EXPECT_EQ(store.Apply(f).status, ApplyResult::Status::kApplied);
  EXPECT_EQ(store.Apply(f).status, ApplyResult::Status::kDuplicate);
}

TEST(FixtureStoreTest, HigherRevisionWinsWhateverTheOrder) {
  FixtureStore a;
  Fixture v1 = Create(a, kAlice);
  a.Apply(v1);
  Fixture v2 = a.PrepareSet(kBob, "G1", {{"radius", "0.07"}}, std::nullopt);
  EXPECT_EQ(v2.stamp.revision, 2u);
  EXPECT_EQ(v2.stamp.base_revision, 1u);
  EXPECT_EQ(v2.stamp.base_author, "alice");
  FixtureStore b;
  b.Apply(v2);
  EXPECT_EQ(b.Apply(v1).status, ApplyResult::Status::kStale);
  a.Apply(v2);
  EXPECT_EQ(a.Digest(), b.Digest());
}

TEST(FixtureStoreTest, EqualRevisionsAreBrokenByAuthor) {
  FixtureStore base;
  Fixture v1 = Create(base, kAlice);
  base.Apply(v1);
  Fixture by_bob = base.PrepareSet(kBob, "G1", {{"radius", "0.07"}}, std::nullopt);
  Fixture by_carol = base.PrepareSet(kCarol, "G1", {{"radius", "0.09"}}, std::nullopt);
  FixtureStore x = base, y = base;
  x.Apply(by_bob);
  x.Apply(by_carol);
  y.Apply(by_carol);
  y.Apply(by_bob);
  EXPECT_EQ(x.Digest(), y.Digest());
  EXPECT_EQ(x.FindLive("G1")->stamp.author, "carol");
}

TEST(FixtureStoreTest, LocalEditThatLosesIsReported) {
  FixtureStore bob_view;
  Fixture v1 = Create(bob_view, kAlice);
  bob_view.Apply(v1);
  Fixture mine = bob_view.PrepareSet(kBob, "G1", {{"radius", "0.07"}}, std::nullopt);
  Fixture theirs = bob_view.PrepareSet(kCarol, "G1", {{"radius", "0.09"}}, std::nullopt);
  bob_view.Apply(mine, kBob);
  ApplyResult r = bob_view.Apply(theirs, kBob);
  EXPECT_EQ(r.status, ApplyResult::Status::kApplied);
  EXPECT_TRUE(r.local_edit_lost);
  ASSERT_TRUE(r.previous.has_value());
  EXPECT_EQ(r.previous->stamp.author, "bob");
}

TEST(FixtureStoreTest, EditOnTopOfLocalEditIsNoConflict) {
  FixtureStore store;
  store.Apply(Create(store, kAlice), kAlice);
  Fixture next = store.PrepareSet(kBob, "G1", {{"radius", "0.07"}}, std::nullopt);
  ApplyResult r = store.Apply(next, kAlice);
  EXPECT_EQ(r.status, ApplyResult::Status::kApplied);
  EXPECT_FALSE(r.local_edit_lost);
}

TEST(FixtureStoreTest, DeleteBeatsAStaleWriteOfHigherRevision) {
  FixtureStore a;
  a.Apply(Create(a, kAlice));
  Fixture set2 = a.PrepareSet(kBob, "G1", {{"radius", "0.07"}}, std::nullopt);
  FixtureStore b = a;
  b.Apply(set2);
  Fixture set3 = b.PrepareSet(kBob, "G1", {{"radius", "0.08"}}, std::nullopt);  // r3, based on r2
  Fixture tomb = a.PrepareDelete(kAlice, "G1");                                 // r2 tombstone
  EXPECT_TRUE(tomb.deleted);
  FixtureStore x = a, y = a;
  x.Apply(tomb);
  EXPECT_EQ(x.Apply(set2).status, ApplyResult::Status::kStale);
  EXPECT_EQ(x.Apply(set3).status, ApplyResult::Status::kStale);
  y.Apply(set2);
  y.Apply(set3);
  y.Apply(tomb);
  EXPECT_EQ(x.FindLive("G1"), nullptr);
  EXPECT_EQ(y.FindLive("G1"), nullptr);
  EXPECT_EQ(x.Digest(), y.Digest());
}

TEST(FixtureStoreTest, RecreateAfterDeleteStartsANewGenerationThatWins) {
  FixtureStore s;
  s.Apply(Create(s, kAlice));
  Fixture tomb = s.PrepareDelete(kAlice, "G1");
  s.Apply(tomb);
  Fixture again = Create(s, kBob);
  EXPECT_EQ(again.stamp.generation, 2u);
  EXPECT_EQ(again.stamp.revision, tomb.stamp.revision + 1);
  FixtureStore t;
  t.Apply(again);
  EXPECT_EQ(t.Apply(tomb).status, ApplyResult::Status::kStale);
  EXPECT_NE(t.FindLive("G1"), nullptr);
}

TEST(FixtureStoreTest, ConvergesUnderEveryArrivalOrder) {
  // Writes by three authors: creates, concurrent edits, a delete and a recreate.
  FixtureStore s;
  std::vector<Fixture> writes;
  writes.push_back(Create(s, kAlice, "A"));
  writes.push_back(Create(s, kBob, "B"));
  s.Apply(writes[0]);
  s.Apply(writes[1]);
  writes.push_back(s.PrepareSet(kBob, "A", {{"radius", "0.06"}}, std::nullopt));
  writes.push_back(s.PrepareSet(kCarol, "A", {{"radius", "0.08"}}, std::nullopt));
  writes.push_back(s.PrepareDelete(kAlice, "B"));
  s.Apply(writes.back());
  writes.push_back(Create(s, kCarol, "B"));
  std::mt19937 rng(7);
  std::string expected;
  for (int trial = 0; trial < 50; ++trial) {
    std::shuffle(writes.begin(), writes.end(), rng);
    FixtureStore t;
    for (const auto& w : writes) t.Apply(w);
    if (trial == 0) expected = t.Digest();
    EXPECT_EQ(t.Digest(), expected);
  }
}

TEST(FixtureStoreTest, RefusedEditsChangeNothing) {
  FixtureStore s;
  s.Apply(Create(s, kAlice));
  const std::string before = s.Digest();
  EXPECT_EQ(ErrorOf([&] { Create(s, kBob); }), "fixture 'G1' already exists");
  EXPECT_EQ(ErrorOf([&] {
              s.PrepareSet(kBob, "nope", {{"radius", "1"}}, std::nullopt);
            }),
            "no fixture named 'nope'");
  EXPECT_EQ(ErrorOf([&] { s.PrepareDelete(kBob, "nope"); }), "no fixture named 'nope'");
  EXPECT_EQ(ErrorOf([&] {
              s.PrepareSet(kBob, "G1", {{"radius", "-0.1"}}, std::nullopt);
            }),
            "GraspCylinder 'G1': radius must be > 0 (got -0.1)");
  EXPECT_EQ(s.Digest(), before);
}

TEST(FixtureStoreTest, DeletingAParentIsRefused) {
  FixtureStore s;
  s.Apply(Create(s, kAlice, "G1"));
  s.Apply(s.PrepareCreate(kAlice, "Box", "B1", FrameRef::OfFixture("G1"), Pose{},
                          {{"size", "0.1 0.1 0.1"}}));
  EXPECT_EQ(ErrorOf([&] { s.PrepareDelete(kAlice, "G1"); }),
            "fixture 'G1' is the parent of B1: attach or delete them first");
}

TEST(FixtureStoreTest, AutoNamesCountUpAndSkipDeletedNames) {
  FixtureStore s;
  Fixture f = s.PrepareCreate(kAlice, "GraspCylinder", "", FrameRef::World(), Pose{}, Cylinder());
  EXPECT_EQ(f.name, "GraspCylinder1");
  EXPECT_TRUE(f.auto_named);
  s.Apply(f);
  s.Apply(s.PrepareDelete(kAlice, "GraspCylinder1"));
  EXPECT_EQ(s.NextAutoName("GraspCylinder"), "GraspCylinder2");
  EXPECT_EQ(s.NextAutoName("GraspCylinder", {"GraspCylinder2"}), "GraspCylinder3");
}

}  // namespace
}  // namespace jig::core
