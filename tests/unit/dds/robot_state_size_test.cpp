// What one robot state sample costs on the wire, as the executor fills it for the
// CHIMP-like robot (7 arm joints, 2 fingers): the joint names go once, in the robot
// description, and each sample names their order by a 4-byte id.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <jig/dds/robot_description_conversion.h>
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
  s.joint_names_id = JointNamesId(kChimpJoints);
  s.q = Eigen::VectorXd::Constant(9, 0.3);
  s.qd = Eigen::VectorXd::Constant(9, 0.01);
  s.tcp = core::Pose::FromXyzRpy(1, 0.2, 1.1, 0.1, 0.2, 0.3);
  s.wrench << 1, 2, 3, 0.1, 0.2, 0.3;
  s.gripper_opening = 0.1;
  s.mode = "Trj";
  return s;
}

// Before: 532 B with the names in every sample (and 344 B more of true objects before
// those went to jig/truth). The names' 180 B now go once.
TEST(RobotStateSizeTest, ASampleCarriesNoJointNames) {
  const std::uint32_t bytes = SerializedBytes<idl::RobotStateMsgPubSubType>(ToMsg(ChimpState()));
  RobotDescriptionView d;
  d.robot = "chimp";
  d.joint_names = kChimpJoints;
  d.joint_names_id = JointNamesId(kChimpJoints);
  const std::uint32_t description = SerializedBytes<idl::RobotDescriptionMsgPubSubType>(ToMsg(d));
  std::cout << "robot state sample: " << bytes << " B; robot description (once): " << description
            << " B\n";
  RecordProperty("robot_state_bytes", static_cast<int>(bytes));
  RecordProperty("robot_description_bytes", static_cast<int>(description));
  // The names as CDR: a count, then per name its length, its characters and a NUL,
  // padded to 4 bytes.
  std::uint32_t names = 4;
  for (const std::string& n : kChimpJoints) names += 4 + (n.size() + 1 + 3) / 4 * 4;
  EXPECT_EQ(names, 180u);
  EXPECT_EQ(bytes, 532u - names + 4);
  // Header, "chimp", the id, the names (the last one unpadded at the end of the sample).
  EXPECT_LE(description, 4 + 12 + 4 + names);
  EXPECT_GE(description, 4 + 12 + 4 + names - 3);
}

TEST(RobotStateSizeTest, TheDescriptionNamesTheOrderOfEverySample) {
  RobotDescriptionView d;
  d.robot = "chimp";
  d.joint_names = kChimpJoints;
  d.joint_names_id = JointNamesId(kChimpJoints);
  const RobotDescriptionView back = FromMsg(ToMsg(d));
  EXPECT_TRUE(back.valid);
  EXPECT_EQ(back.joint_names, kChimpJoints);
  EXPECT_EQ(back.joint_names_id, FromMsg(ToMsg(ChimpState())).joint_names_id);
  // Another order is another id: a sample never reads with the wrong names.
  std::vector<std::string> swapped = kChimpJoints;
  std::swap(swapped[0], swapped[1]);
  EXPECT_NE(JointNamesId(swapped), d.joint_names_id);
  EXPECT_NE(JointNamesId({"ab", "c"}), JointNamesId({"a", "bc"}));
  idl::RobotDescriptionMsg bad = ToMsg(d);
  bad.joint_names_id(bad.joint_names_id() + 1);
  EXPECT_THROW(FromMsg(bad), std::invalid_argument);
}

}  // namespace
}  // namespace jig::dds
