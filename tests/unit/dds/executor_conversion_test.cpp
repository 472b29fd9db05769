// Round trips of the executor's topics (robot state, status, commands) and of
// poses, with no participant.
#include <gtest/gtest.h>
#include <jig/dds/executor_command_conversion.h>
#include <jig/dds/executor_status_conversion.h>
#include <jig/dds/pose_conversion.h>
#include <jig/dds/robot_state_conversion.h>

namespace jig::dds {
namespace {

RobotStateView SampleState() {
  RobotStateView s;
  s.robot = "chimp";
  s.stamp_ns = 123456789;
  s.sim_time_s = 4.5;
  s.joint_names_id = 0xc0ffee;
  s.q = Eigen::Vector2d(0.1, -0.2);
  s.qd = Eigen::Vector2d(1.5, 2.5);
  s.base_x = 1;
  s.base_y = -2;
  s.base_yaw = 0.3;
  s.tcp = core::Pose::FromXyzRpy(0.5, 0.1, 1.2, 0.1, 0.2, 0.3);
  s.wrench << 1, 2, 3, 4, 5, 6;
  s.gripper_opening = 0.1;
  s.grasped = "object";
  s.mode = "Tel";
  return s;
}

TEST(PoseConversionTest, RoundTripsAPose) {
  const core::Pose p = core::Pose::FromXyzRpy(1, 2, 3, 0.4, -0.5, 0.6);
  EXPECT_TRUE(FromMsg(ToMsg(p)).IsApprox(p, 1e-15));
}

TEST(PoseConversionTest, RefusesAZeroQuaternion) {
  idl::PoseMsg msg = ToMsg(core::Pose{});
  msg.orientation().w(0);
  EXPECT_THROW(FromMsg(msg), std::invalid_argument);
}

TEST(RobotStateConversionTest, RoundTripsEveryField) {
  const RobotStateView s = SampleState();
  const RobotStateView back = FromMsg(ToMsg(s));
  EXPECT_TRUE(back.valid);
  EXPECT_EQ(back.robot, s.robot);
  EXPECT_EQ(back.stamp_ns, s.stamp_ns);
  EXPECT_EQ(back.sim_time_s, s.sim_time_s);
  EXPECT_EQ(back.joint_names_id, s.joint_names_id);
  EXPECT_TRUE(back.joint_names.empty());  // the names come once, in the robot description
  EXPECT_EQ(back.q, s.q);
  EXPECT_EQ(back.qd, s.qd);
  EXPECT_EQ(back.base_x, s.base_x);
  EXPECT_EQ(back.base_y, s.base_y);
  EXPECT_EQ(back.base_yaw, s.base_yaw);
  EXPECT_TRUE(back.tcp.IsApprox(s.tcp, 1e-15));
  EXPECT_EQ(back.wrench, s.wrench);
  EXPECT_EQ(back.gripper_opening, s.gripper_opening);
  EXPECT_EQ(back.grasped, s.grasped);
  EXPECT_EQ(back.mode, s.mode);
}

TEST(RobotStateConversionTest, AWrenchOfTheWrongSizeReadsAsZero) {
  idl::RobotStateMsg msg = ToMsg(SampleState());
  msg.wrist_wrench({1, 2});
  EXPECT_EQ(FromMsg(msg).wrench, (Eigen::Matrix<double, 6, 1>::Zero()));
}

TEST(ExecutorStatusConversionTest, RoundTripsWithIndexedRecentEvents) {
  ExecutorStatusView s;
  s.robot = "chimp";
  s.stamp_ns = 99;
  s.mode = "Trj";
  s.state = "executing";
  s.current_segment = "P1/0";
  s.queue = {"P1/1", "P1/2"};
  s.last_stop_reason = "wrench limit";
  s.event_count = 7;
  ExecutorEventView command;
  command.stamp_ns = 5;
  command.sim_time_s = 1.5;
  command.type = "command";
  command.detail = "execute P1 from ana, 1.23 ms after it was sent";
  command.command = "execute";
  command.operator_name = "ana";
  command.plan_id = "P1";
  command.step = 2;
  command.delay_ms = 1.234;
  ExecutorEventView started;
  started.type = "segment_started";
  started.segment = "P1/0";
  started.detail = "joint";
  s.recent_events = {command, started};
  const ExecutorStatusView back = FromMsg(ToMsg(s));
  EXPECT_TRUE(back.valid);
  EXPECT_EQ(back.robot, s.robot);
  EXPECT_EQ(back.stamp_ns, s.stamp_ns);
  EXPECT_EQ(back.mode, s.mode);
  EXPECT_EQ(back.state, s.state);
  EXPECT_EQ(back.current_segment, s.current_segment);
  EXPECT_EQ(back.queue, s.queue);
  EXPECT_EQ(back.last_stop_reason, s.last_stop_reason);
  EXPECT_EQ(back.event_count, 7u);
  ASSERT_EQ(back.recent_events.size(), 2u);
  const ExecutorEventView& c = back.recent_events[0];
  EXPECT_EQ(c.index, 5u);
  EXPECT_EQ(c.stamp_ns, 5);
  EXPECT_EQ(c.sim_time_s, 1.5);
  EXPECT_EQ(c.type, "command");
  EXPECT_EQ(c.detail, command.detail);
  EXPECT_EQ(c.command, "execute");
  EXPECT_EQ(c.operator_name, "ana");
  EXPECT_EQ(c.plan_id, "P1");
  EXPECT_EQ(c.step, 2);
  EXPECT_EQ(c.delay_ms, 1.234);
  EXPECT_EQ(back.recent_events[1].index, 6u);
  EXPECT_EQ(back.recent_events[1].segment, "P1/0");
  EXPECT_EQ(back.recent_events[1].step, -1);
}

TEST(ExecutorStatusConversionTest, RefusesMoreRecentEventsThanEvents) {
  ExecutorStatusView s;
  s.recent_events.resize(2);
  s.event_count = 1;
  try {
    FromMsg(ToMsg(s));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "executor status has 2 recent events of 1 events");
  }
}

TEST(ExecutorCommandConversionTest, RoundTripsEveryField) {
  const ExecutorCommand c{"ana-1-2", "ana", "teleop", "P3", 1, {0.1, 0.2, 0.3}, 42};
  const ExecutorCommand back = FromMsg(ToMsg(c));
  EXPECT_EQ(back.id, c.id);
  EXPECT_EQ(back.operator_name, c.operator_name);
  EXPECT_EQ(back.command, c.command);
  EXPECT_EQ(back.plan_id, c.plan_id);
  EXPECT_EQ(back.step, c.step);
  EXPECT_EQ(back.values, c.values);
  EXPECT_EQ(back.stamp_ns, c.stamp_ns);
}

}  // namespace
}  // namespace jig::dds
