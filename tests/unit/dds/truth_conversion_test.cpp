// The judge's truth (jig/truth) apart from what the robot senses (jig/robot_state): the
// robot state's wire type has no objects, and the truth round-trips.
#include <gtest/gtest.h>
#include <jig/dds/robot_state_conversion.h>
#include <jig/dds/truth_conversion.h>

#include <type_traits>
#include <utility>

namespace jig::dds {
namespace {

template <typename T, typename = void>
struct HasObjects : std::false_type {};
template <typename T>
struct HasObjects<T, std::void_t<decltype(std::declval<T&>().objects())>> : std::true_type {};

// What an operator receives carries no object poses: neither the wire type nor the view.
static_assert(!HasObjects<idl::RobotStateMsg>::value, "robot state must not carry the truth");
static_assert(HasObjects<idl::TaskTruthMsg>::value);

template <typename T, typename = void>
struct ViewHasObjects : std::false_type {};
template <typename T>
struct ViewHasObjects<T, std::void_t<decltype(std::declval<T&>().objects)>> : std::true_type {};
static_assert(!ViewHasObjects<RobotStateView>::value, "robot state must not carry the truth");

TaskTruthView SampleTruth() {
  TaskTruthView s;
  s.robot = "chimp";
  s.stamp_ns = 123456789;
  s.sim_time_s = 4.5;
  s.objects.push_back({"lever", "valve", core::Pose::FromXyzRpy(1, 0, 1, 0, 0, 1), {0.7}, {}, 0});
  s.objects.push_back({"wall", "wall", core::Pose{}, {}, {{1, 2, 3}, {4, 5, 6}}, 2});
  return s;
}

TEST(TruthConversionTest, RoundTripsEveryField) {
  const TaskTruthView s = SampleTruth();
  const TaskTruthView back = FromMsg(ToMsg(s));
  EXPECT_TRUE(back.valid);
  EXPECT_EQ(back.robot, s.robot);
  EXPECT_EQ(back.stamp_ns, s.stamp_ns);
  EXPECT_EQ(back.sim_time_s, s.sim_time_s);
  ASSERT_EQ(back.objects.size(), 2u);
  EXPECT_EQ(back.objects[0].name, "lever");
  EXPECT_EQ(back.objects[0].kind, "valve");
  EXPECT_TRUE(back.objects[0].pose.IsApprox(s.objects[0].pose, 1e-15));
  EXPECT_EQ(back.objects[0].angles, s.objects[0].angles);
  EXPECT_TRUE(back.objects[0].trace.empty());
  EXPECT_EQ(back.objects[1].trace, s.objects[1].trace);
  EXPECT_EQ(back.objects[1].trace_count, 2u);
  EXPECT_TRUE(back.TracesComplete());
}

TEST(TruthConversionTest, ATraceNotSentKeepsItsCount) {
  TaskTruthView s = SampleTruth();
  s.objects[1].trace.clear();
  s.objects[1].trace_count = 40;
  const TaskTruthView back = FromMsg(ToMsg(s));
  EXPECT_TRUE(back.objects[1].trace.empty());
  EXPECT_EQ(back.objects[1].trace_count, 40u);
  EXPECT_FALSE(back.TracesComplete());
}

TEST(TruthConversionTest, RefusesAMalformedPose) {
  idl::TaskTruthMsg msg = ToMsg(SampleTruth());
  msg.objects()[0].pose().orientation().w(0);
  msg.objects()[0].pose().orientation().x(0);
  msg.objects()[0].pose().orientation().y(0);
  msg.objects()[0].pose().orientation().z(0);
  EXPECT_THROW(FromMsg(msg), std::invalid_argument);
}

}  // namespace
}  // namespace jig::dds
