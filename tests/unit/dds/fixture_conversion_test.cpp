#include <gtest/gtest.h>
#include <jig/core/fixture_store.h>
#include <jig/dds/fixture_conversion.h>

namespace jig::dds {
namespace {

core::Fixture Sample() {
  core::FixtureStore store;
  core::Author alice{"alice", 42};
  core::Fixture f = store.PrepareCreate(alice, "Axis", "Axis1", core::FrameRef::World(),
                                        core::Pose::FromXyzRpy(1, 2, 3, 0.1, 0.2, 0.3),
                                        {{"center", "0 0 0"},
                                         {"points", "1 0 0; 0 1 0; -1 0 0; 0 -1 0"},
                                         {"labels", "min:0 max:3.14 goal:1.57"},
                                         {"target", "GraspCylinder1"}});
  return f;
}

TEST(FixtureConversionTest, RoundTripIsExact) {
  core::Fixture f = Sample();
  core::Fixture back = FromMsg(ToMsg(f));
  // The quaternion is normalised on the way in, so compare a second trip.
  core::Fixture again = FromMsg(ToMsg(back));
  EXPECT_TRUE(again == back);
  EXPECT_EQ(back.name, f.name);
  EXPECT_EQ(back.kind, f.kind);
  EXPECT_EQ(back.params.size(), f.params.size());
  for (const auto& [name, value] : f.params) {
    ASSERT_TRUE(back.params.count(name)) << name;
    EXPECT_TRUE(core::ParamEquals(value, back.params.at(name))) << name;
  }
  EXPECT_TRUE(back.pose.IsApprox(f.pose, 1e-15));
  EXPECT_EQ(back.stamp.author, "alice");
  EXPECT_EQ(back.stamp.session, 42u);
}

TEST(FixtureConversionTest, TombstoneCarriesStampOnly) {
  core::Fixture f = Sample();
  f.deleted = true;
  idl::FixtureMsg msg = ToMsg(f);
  msg.parent("garbage");  // ignored for a tombstone
  core::Fixture back = FromMsg(msg);
  EXPECT_TRUE(back.deleted);
  EXPECT_EQ(back.stamp.revision, f.stamp.revision);
}

TEST(FixtureConversionTest, MalformedSamplesAreRefused) {
  idl::FixtureMsg msg = ToMsg(Sample());
  idl::FixtureMsg bad_parent = msg;
  bad_parent.parent("moon:base");
  EXPECT_THROW(FromMsg(bad_parent), std::invalid_argument);

  idl::FixtureMsg bad_quat = msg;
  bad_quat.pose().orientation().w(0);
  bad_quat.pose().orientation().x(0);
  bad_quat.pose().orientation().y(0);
  bad_quat.pose().orientation().z(0);
  EXPECT_THROW(FromMsg(bad_quat), std::invalid_argument);

  idl::FixtureMsg bad_vector = msg;
  for (auto& p : bad_vector.params()) {
    if (p.name() == "center") p.numbers().pop_back();
  }
  try {
    FromMsg(bad_vector);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "parameter center: a vector needs exactly 3 numbers (got 2 numbers)");
  }

  idl::FixtureMsg twice = msg;
  twice.params().push_back(twice.params().front());
  EXPECT_THROW(FromMsg(twice), std::invalid_argument);
}

}  // namespace
}  // namespace jig::dds
