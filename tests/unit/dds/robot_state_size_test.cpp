// What one robot state sample costs on the wire, as the executor fills it for the
// CHIMP-like robot (7 arm joints, 2 fingers).
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <jig/dds/robot_state_conversion.h>
#include <jig/idl/executorPubSubTypes.h>

#include <iostream>
#include <string>
#include <vector>

namespace jig::dds {
namespace {

const std::vector<std::string> kChimpJoints = {"arm_joint_1",
                                               "arm_joint_2",
                                               "arm_joint_3",
                                               "arm_joint_4",
                                               "arm_joint_5",
                                               "arm_joint_6",
                                               "arm_joint_7",
                                               "gripper_finger_left_joint",
                                               "gripper_finger_right_joint"};

// Serialized bytes of `msg`, the 4-byte encapsulation header included (as in a DATA
// submessage's payload).
template <typename PubSubType, typename Msg>
std::uint32_t SerializedBytes(Msg msg) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  EXPECT_TRUE(type.serialize(&msg, &payload));
  return payload.length;
}

RobotStateView ChimpState() {
  RobotStateView s;
  s.robot = "chimp";
  s.stamp_ns = 1765800000000000000;
  s.sim_time_s = 12.5;
  s.joint_names = kChimpJoints;
  s.q = Eigen::VectorXd::Constant(9, 0.3);
  s.qd = Eigen::VectorXd::Constant(9, 0.01);
  s.tcp = core::Pose::FromXyzRpy(1, 0.2, 1.1, 0.1, 0.2, 0.3);
  s.wrench << 1, 2, 3, 0.1, 0.2, 0.3;
  s.gripper_opening = 0.1;
  s.mode = "Trj";
  return s;
}

TEST(RobotStateSizeTest, ASampleCarriesWhatTheRobotSenses) {
  const std::uint32_t bytes = SerializedBytes<idl::RobotStateMsgPubSubType>(ToMsg(ChimpState()));
  std::cout << "robot state sample: " << bytes << " B\n";
  RecordProperty("robot_state_bytes", static_cast<int>(bytes));
  EXPECT_GT(bytes, 0u);
}

}  // namespace
}  // namespace jig::dds
