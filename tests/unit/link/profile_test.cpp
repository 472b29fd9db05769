#include <gtest/gtest.h>
#include <jig/link/profile.h>

#include <stdexcept>

namespace jig::link {
namespace {

TEST(LinkProfileTest, HasTheFiveProfilesWithTheirNumbers) {
  const auto& good = FindLinkProfile("drc-good");
  ASSERT_EQ(good.states.size(), 1u);
  EXPECT_EQ(good.states[0].rate_bps, 1e6);
  EXPECT_EQ(good.states[0].delay_s, 0.1);
  const auto& bad = FindLinkProfile("drc-bad");
  EXPECT_EQ(bad.states[0].rate_bps, 1e5);
  EXPECT_EQ(bad.states[0].delay_s, 1.0);
  const auto& drc = FindLinkProfile("drc");
  ASSERT_EQ(drc.states.size(), 2u);
  EXPECT_TRUE(drc.alternating());
  EXPECT_EQ(drc.period_s, 60);
  EXPECT_EQ(drc.states[0].rate_bps, good.states[0].rate_bps);
  EXPECT_EQ(drc.states[1].delay_s, bad.states[0].delay_s);
  EXPECT_EQ(drc.min_rate_bps(), 1e5);
  EXPECT_EQ(drc.max_delay_s(), 1.0);
  const auto& acoustic = FindLinkProfile("acoustic");
  EXPECT_EQ(acoustic.states[0].rate_bps, 1e4);
  EXPECT_EQ(acoustic.states[0].delay_s, 5.0);
  EXPECT_EQ(acoustic.states[0].loss, 0.01);
  EXPECT_FALSE(FindLinkProfile("local").shaped());
  EXPECT_TRUE(acoustic.shaped());
  EXPECT_EQ(FindLinkProfile("local").robot_state_hz, 100);
  EXPECT_EQ(bad.robot_state_hz, 5);
}

TEST(LinkProfileTest, RefusesAnUnknownProfile) {
  try {
    FindLinkProfile("moon");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "link profile must be local, drc-good, drc-bad, drc or acoustic (got 'moon')");
  }
}

TEST(LinkProfileTest, DescribesEveryProfileWithItsNumbers) {
  EXPECT_EQ(DescribeState({1e5, 1.0, 0}), "100 kbit/s, 1 s one way");
  EXPECT_EQ(DescribeState({1e6, 0.1, 0}), "1 Mbit/s, 100 ms one way");
  EXPECT_EQ(DescribeState({1e4, 5, 0.01}), "10 kbit/s, 5 s one way, 1 % loss");
  EXPECT_EQ(DescribeState({}), "unshaped");
  const std::string all = DescribeLinkProfiles();
  EXPECT_NE(all.find("drc       1 Mbit/s, 100 ms one way / 100 kbit/s, 1 s one way, alternating "
                     "every 60 s"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("acoustic  10 kbit/s, 5 s one way, 1 % loss"), std::string::npos) << all;
}

TEST(LinkProfileTest, ParsesRatesAndRefusesNegativeOrMalformedOnes) {
  EXPECT_EQ(ParseRate("--rate", "100k"), 1e5);
  EXPECT_EQ(ParseRate("--rate", "1.5M"), 1.5e6);
  EXPECT_EQ(ParseRate("--rate", "9600"), 9600);
  EXPECT_EQ(ParseRate("--rate", "100kbit/s"), 1e5);
  EXPECT_EQ(ParseRate("--rate", "0"), 0);
  try {
    ParseRate("--rate", "-5k");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--rate must not be negative (got '-5k')");
  }
  try {
    ParseRate("--rate", "fast");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--rate must be a rate in bits/s such as 100k or 1M (got 'fast')");
  }
}

}  // namespace
}  // namespace jig::link
