#include <gtest/gtest.h>
#include <jig/dds/fact_conversion.h>

namespace jig::dds {
namespace {

TEST(FactConversionTest, RoundTripIsExact) {
  const FactSetting a{"hole1.has_bolt", true, "ana", 0x1234567890abcdefull, 1234567890123};
  const FactSetting b = FromMsg(ToMsg(a));
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.holds, a.holds);
  EXPECT_EQ(b.operator_name, a.operator_name);
  EXPECT_EQ(b.session, a.session);
  EXPECT_EQ(b.stamp_ns, a.stamp_ns);
}

TEST(FactConversionTest, TheLatestSettingWinsAndTheSessionBreaksATie) {
  const FactSetting early{"f", true, "ana", 2, 100};
  const FactSetting late{"f", false, "bob", 1, 101};
  EXPECT_TRUE(late.Newer(early));
  EXPECT_FALSE(early.Newer(late));
  const FactSetting tie{"f", false, "bob", 3, 100};
  EXPECT_TRUE(tie.Newer(early));
  EXPECT_FALSE(early.Newer(tie));
  EXPECT_FALSE(early.Newer(early));
}

}  // namespace
}  // namespace jig::dds
