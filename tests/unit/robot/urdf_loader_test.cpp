#include <gtest/gtest.h>
#include <jig/robot/robot_model.h>
#include <support/expect_throw_message.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "robot_test_util.h"

namespace jig::robot {
namespace {

// A two-link planar arm: base, link1 (1 m along x), link2 (0.5 m), tip.
const char* const kTwoLink = R"(<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/>
  <link name="link1">
    <collision><geometry><cylinder radius="0.05" length="1"/></geometry></collision>
  </link>
  <link name="link2">
    <collision>
      <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><box size="0.1 0.1 0.5"/></geometry>
    </collision>
    <collision><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="tip"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="2" effort="10"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="1 0 0"/>
    <axis xyz="0 0 2"/>
  </joint>
  <joint name="j3" type="fixed">
    <parent link="link2"/><child link="tip"/>
    <origin xyz="0.5 0 0"/>
  </joint>
</robot>
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(UrdfLoaderTest, ReadsLinksJointsAndVariablesInTreeOrder) {
  const RobotModel model = RobotModel::FromUrdfString(kTwoLink, "two_link.urdf");
  EXPECT_EQ(model.name(), "two_link");
  ASSERT_EQ(model.links().size(), 4u);
  EXPECT_EQ(model.links()[0].name, "base");
  EXPECT_EQ(model.links()[0].parent_joint, -1);
  EXPECT_EQ(model.LinkIndex("tip"), 3);
  EXPECT_EQ(model.LinkIndex("nope"), -1);
  ASSERT_EQ(model.joints().size(), 3u);
  EXPECT_EQ(model.num_variables(), 2);
  EXPECT_EQ(model.VariableNames(), (std::vector<std::string>{"j1", "j2"}));
  EXPECT_EQ(model.VariableIndex("j2"), 1);
  EXPECT_EQ(model.VariableIndex("j3"), -1);
  EXPECT_EQ(model.JointIndex("j3"), 2);

  const Joint& j1 = model.joints()[model.JointIndex("j1")];
  EXPECT_EQ(j1.type, Joint::Type::kRevolute);
  EXPECT_EQ(j1.lower, -3);
  EXPECT_EQ(j1.upper, 3);
  EXPECT_EQ(j1.velocity, 2);
  EXPECT_EQ(j1.effort, 10);
  EXPECT_TRUE(j1.origin.IsApprox(core::Pose::FromXyzRpy(0, 0, 0.1, 0, 0, 0)));
  const Joint& j2 = model.joints()[model.JointIndex("j2")];
  EXPECT_EQ(j2.type, Joint::Type::kContinuous);
  EXPECT_TRUE(j2.axis.isApprox(Eigen::Vector3d::UnitZ()));  // normalised
  EXPECT_TRUE(std::isinf(j2.lower) && j2.lower < 0);
  EXPECT_TRUE(std::isinf(j2.upper) && j2.upper > 0);
  EXPECT_EQ(model.joints()[2].variable, -1);

  const Link& link2 = model.links()[model.LinkIndex("link2")];
  ASSERT_EQ(link2.collision.size(), 2u);
  EXPECT_EQ(link2.collision[0].type, CollisionShape::Type::kBox);
  EXPECT_TRUE(link2.collision[0].box_size.isApprox(Eigen::Vector3d(0.1, 0.1, 0.5)));
  EXPECT_TRUE(link2.collision[0].origin.IsApprox(core::Pose::FromXyzRpy(0.25, 0, 0, 0, M_PI / 2, 0),
                                                 1e-12));
  EXPECT_EQ(link2.collision[1].type, CollisionShape::Type::kSphere);
  EXPECT_EQ(link2.collision[1].radius, 0.06);
  const Link& link1 = model.links()[model.LinkIndex("link1")];
  ASSERT_EQ(link1.collision.size(), 1u);
  EXPECT_EQ(link1.collision[0].type, CollisionShape::Type::kCylinder);
  EXPECT_EQ(link1.collision[0].radius, 0.05);
  EXPECT_EQ(link1.collision[0].length, 1);
}

TEST(UrdfLoaderTest, AllowsAdjacentPairsAcrossFixedJointsAndListedPairs) {
  const RobotModel model = RobotModel::FromUrdfString(kTwoLink, "two_link.urdf");
  const auto& allowed = model.AllowedCollisionPairs();
  auto has = [&](const std::string& a, const std::string& b) {
    const int i = model.LinkIndex(a), j = model.LinkIndex(b);
    return std::find(allowed.begin(), allowed.end(),
                     std::make_pair(std::min(i, j), std::max(i, j))) != allowed.end();
  };
  EXPECT_TRUE(has("base", "link1"));
  EXPECT_TRUE(has("link1", "link2"));
  EXPECT_TRUE(has("link2", "tip"));  // same rigid body
  EXPECT_TRUE(has("link1", "tip"));  // across the fixed joint
  EXPECT_FALSE(has("base", "link2"));
  EXPECT_FALSE(has("base", "tip"));
  EXPECT_EQ(allowed.size(), 4u);

  const RobotModel listed = RobotModel::FromUrdfString(
      Replace(kTwoLink, "</robot>", "<disable_collisions link1=\"link2\" link2=\"base\"/></robot>"),
      "two_link.urdf");
  const auto& pairs = listed.AllowedCollisionPairs();
  EXPECT_EQ(pairs.size(), 5u);
  EXPECT_NE(std::find(pairs.begin(), pairs.end(), std::make_pair(0, 2)), pairs.end());
}

TEST(UrdfLoaderTest, MissingFileNamesThePathAndTheReason) {
  EXPECT_THROW_MESSAGE(RobotModel::FromUrdfFile("config/robots/x.urdf"),
                       "config/robots/x.urdf: cannot read file (No such file or directory)");
  const std::string dir = std::string(JIG_SOURCE_DIR) + "/config";
  EXPECT_THROW_MESSAGE(RobotModel::FromUrdfFile(dir), dir + ": cannot read file (Is a directory)");
}

TEST(UrdfLoaderTest, UnknownLinkInAJointIsNamed) {
  EXPECT_THROW_MESSAGE(
      RobotModel::FromUrdfString(
          Replace(kTwoLink, "<child link=\"link2\"/>", "<child link=\"foo\"/>"), "robot.urdf"),
      "robot.urdf: joint 'j2' refers to unknown link 'foo'");
}

TEST(UrdfLoaderTest, MeshCollisionGeometryIsRefused) {
  const std::string xml = Replace(kTwoLink, "<link name=\"tip\"/>", R"(<link name="l3">
    <visual><geometry><mesh filename="package://x/l3.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://x/l3.stl"/></geometry></collision>
  </link>
  <link name="tip"/>
  <joint name="j4" type="fixed"><parent link="tip"/><child link="l3"/></joint>)");
  EXPECT_THROW_MESSAGE(
      RobotModel::FromUrdfString(xml, "robot.urdf"),
      "robot.urdf: link 'l3' has a mesh collision geometry; only box, cylinder and sphere are "
      "supported");
}

TEST(UrdfLoaderTest, MeshVisualGeometryIsFine) {
  const std::string xml = Replace(
      kTwoLink, "<link name=\"tip\"/>",
      R"(<link name="tip"><visual><geometry><mesh filename="package://x/t.stl"/></geometry></visual></link>)");
  EXPECT_EQ(RobotModel::FromUrdfString(xml, "robot.urdf").links().size(), 4u);
}

TEST(UrdfLoaderTest, RevoluteJointWithoutLimitIsRefused) {
  EXPECT_THROW_MESSAGE(
      RobotModel::FromUrdfString(
          Replace(kTwoLink, "<limit lower=\"-3\" upper=\"3\" velocity=\"2\" effort=\"10\"/>", ""),
          "robot.urdf"),
      "robot.urdf: revolute joint 'j1' has no <limit>");
}

TEST(UrdfLoaderTest, MalformedXmlGivesTheLine) {
  // Syntax errors are classified by tinyxml2: the line it reports and what kind of error.
  EXPECT_THROW_MESSAGE(
      RobotModel::FromUrdfString("<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n",
                                 "robot.urdf"),
      "robot.urdf: not a valid URDF (line 2: the element opened here is closed by a different "
      "tag)");
  EXPECT_THROW_MESSAGE(
      RobotModel::FromUrdfString("<robot name=\"r\">\n  <link name=\"a\"/>\n", "robot.urdf"),
      "robot.urdf: not a valid URDF (line 1: the element opened here is not closed)");
  EXPECT_THROW_MESSAGE(
      RobotModel::FromUrdfString("<robot name=\"r\">\n<link name=a/></robot>", "robot.urdf"),
      "robot.urdf: not a valid URDF (line 2: a malformed or repeated attribute)");
  EXPECT_THROW_MESSAGE(RobotModel::FromUrdfString("", "robot.urdf"),
                       "robot.urdf: not a valid URDF (line 1: no root element)");
  EXPECT_THROW_MESSAGE(
      RobotModel::FromUrdfString("<!-- a\n\n comment --><model name=\"r\"/>", "robot.urdf"),
      "robot.urdf: not a valid URDF (line 3: the root element is <model>, expected <robot>)");
  EXPECT_THROW_MESSAGE(RobotModel::FromUrdfString(
                           "<robot name=\"r\"><link name=\"a\" name=\"b\"/></robot>", "robot.urdf"),
                       "robot.urdf: not a valid URDF (line 1: a malformed or repeated attribute)");
  EXPECT_THROW_MESSAGE(
      RobotModel::FromUrdfString("<robot name=\"r\"/>\n<robot name=\"s\"/>", "robot.urdf"),
      "robot.urdf: not a valid URDF (line 2: content after the root element <robot>)");
  EXPECT_THROW_MESSAGE(RobotModel::FromUrdfString("<!-- nothing -->\n", "robot.urdf"),
                       "robot.urdf: not a valid URDF (line 2: no root element)");
}

TEST(UrdfLoaderTest, UrdfdomsReasonIsPassedOn) {
  // Well-formed XML and a sound tree, but a number urdfdom cannot read.
  try {
    RobotModel::FromUrdfString(
        Replace(kTwoLink, "<origin xyz=\"1 0 0\"/>", "<origin xyz=\"1 zero 0\"/>"), "robot.urdf");
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("robot.urdf: not a valid URDF (", 0), 0u) << what;
    EXPECT_GT(what.size(), std::string("robot.urdf: not a valid URDF ()").size()) << what;
  }
}

TEST(UrdfLoaderTest, RefusesOtherBadTrees) {
  EXPECT_THROW_MESSAGE(
      RobotModel::FromUrdfString(Replace(kTwoLink, "type=\"continuous\"", "type=\"floating\""),
                                 "robot.urdf"),
      "robot.urdf: joint 'j2' has type 'floating'; only revolute, continuous, prismatic and fixed "
      "are supported");
  EXPECT_THROW_MESSAGE(
      RobotModel::FromUrdfString(
          Replace(kTwoLink, "<link name=\"tip\"/>", "<link name=\"tip\"/><link name=\"loose\"/>"),
          "robot.urdf"),
      "robot.urdf: more than one root link ('base' and 'loose'); a URDF is one tree");
  EXPECT_THROW_MESSAGE(
      RobotModel::FromUrdfString(
          Replace(kTwoLink, "<link name=\"tip\"/>", "<link name=\"link1\"/>"), "robot.urdf"),
      "robot.urdf: duplicate link 'link1'");
  EXPECT_THROW_MESSAGE(RobotModel::FromUrdfString(
                           Replace(kTwoLink, "</robot>",
                                   "<disable_collisions link1=\"link2\" link2=\"bar\"/></robot>"),
                           "robot.urdf"),
                       "robot.urdf: disable_collisions refers to unknown link 'bar'");
  EXPECT_THROW_MESSAGE(
      RobotModel::FromUrdfString(
          Replace(kTwoLink, "lower=\"-3\" upper=\"3\"", "lower=\"1\" upper=\"0\""), "robot.urdf"),
      "robot.urdf: joint 'j1' has lower limit 1 > upper limit 0");
}

TEST(UrdfLoaderTest, ChimpHasASevenJointArmAndTwoFingers) {
  const RobotModel& chimp = test::Chimp();
  EXPECT_EQ(chimp.name(), "chimp");
  EXPECT_EQ(chimp.links()[0].name, "base_link");
  EXPECT_EQ(chimp.VariableNames(),
            (std::vector<std::string>{"arm_joint_1", "arm_joint_2", "arm_joint_3", "arm_joint_4",
                                      "arm_joint_5", "arm_joint_6", "arm_joint_7",
                                      "gripper_finger_left_joint", "gripper_finger_right_joint"}));
  const int tcp = chimp.RequireLink("gripper_tcp");
  EXPECT_EQ(chimp.ChainVariables(tcp), (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(chimp.ChainVariables(chimp.RequireLink("gripper_finger_left")),
            (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  for (int v = 0; v < 7; ++v) {
    const Joint& joint = chimp.joints()[chimp.VariableJoint(v)];
    EXPECT_EQ(joint.type, Joint::Type::kRevolute) << joint.name;
    EXPECT_LT(joint.lower, -2.0) << joint.name;
    EXPECT_GT(joint.upper, 2.0) << joint.name;
    EXPECT_GE(joint.velocity, 1.3) << joint.name;
    EXPECT_LE(joint.velocity, 2.5) << joint.name;
  }
  for (int v = 7; v < 9; ++v) {
    const Joint& joint = chimp.joints()[chimp.VariableJoint(v)];
    EXPECT_EQ(joint.type, Joint::Type::kPrismatic);
    EXPECT_EQ(joint.lower, 0);
    EXPECT_EQ(joint.upper, 0.05);
  }
  for (const Link& link : chimp.links()) {
    if (link.name != "gripper_tcp") {
      EXPECT_FALSE(link.collision.empty()) << link.name;
    }
  }
  EXPECT_THROW_MESSAGE(chimp.RequireLink("hand"), "unknown link 'hand' (robot 'chimp')");
}

TEST(UrdfLoaderTest, ChimpAllowedPairs) {
  const RobotModel& chimp = test::Chimp();
  const auto& allowed = chimp.AllowedCollisionPairs();
  auto has = [&](const std::string& a, const std::string& b) {
    const int i = chimp.RequireLink(a), j = chimp.RequireLink(b);
    return std::find(allowed.begin(), allowed.end(),
                     std::make_pair(std::min(i, j), std::max(i, j))) != allowed.end();
  };
  EXPECT_TRUE(has("base_link", "torso_link"));
  EXPECT_TRUE(has("torso_link", "arm_link_1"));  // across the fixed arm mount
  EXPECT_TRUE(has("arm_link_3", "arm_link_4"));
  EXPECT_TRUE(has("arm_link_6", "gripper_base"));  // across the fixed flange
  EXPECT_TRUE(has("arm_link_7", "gripper_finger_left"));
  EXPECT_TRUE(has("gripper_finger_left", "gripper_finger_right"));  // listed
  EXPECT_FALSE(has("arm_link_2", "arm_link_4"));
  EXPECT_FALSE(has("torso_link", "arm_link_2"));
  EXPECT_FALSE(has("arm_link_5", "gripper_base"));
  for (const auto& [a, b] : allowed) EXPECT_LT(a, b);
}

}  // namespace
}  // namespace jig::robot
