#include <gtest/gtest.h>
#include <jig/dds/activity_conversion.h>

namespace jig::dds {
namespace {

TEST(ActivityConversionTest, RoundTripIsExact) {
  Activity a{"ana", "GraspCylinder1", "editing", 1234567890123};
  Activity b = FromMsg(ToMsg(a));
  EXPECT_EQ(b.operator_name, a.operator_name);
  EXPECT_EQ(b.fixture, a.fixture);
  EXPECT_EQ(b.action, a.action);
  EXPECT_EQ(b.stamp_ns, a.stamp_ns);
}

}  // namespace
}  // namespace jig::dds
