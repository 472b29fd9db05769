#include <gtest/gtest.h>
#include <jig/robot/kinematics.h>
#include <jig/robot/robot_model.h>
#include <support/expect_throw_message.h>
#include <support/urdf_text.h>

#include <cmath>
#include <limits>
#include <random>

#include "robot_test_util.h"

namespace jig::robot {
namespace {

using core::Pose;

const std::string kTwoLink =
    "<robot name=\"two_link\">\n"
    "  <link name=\"base\"/><link name=\"link1\"/><link name=\"link2\"/><link name=\"tip\"/>"
    "<link name=\"slider\"/>\n" +
    jig::test::JointXml("j1", "revolute", "base", "link1", "0 0 0.1", "0 0 1",
                        R"(lower="-3" upper="3" velocity="2" effort="10")") +
    jig::test::JointXml("j2", "revolute", "link1", "link2", "1 0 0", "0 0 1",
                        R"(lower="-2" upper="2" velocity="2" effort="10")") +
    jig::test::JointXml("j3", "fixed", "link2", "tip", "0.5 0 0") +
    jig::test::JointXml("j4", "prismatic", "tip", "slider", "0 0 0", "1 0 0",
                        R"(lower="0" upper="0.2" velocity="0.1" effort="10")",
                        "0 0 1.5707963267948966") +
    "</robot>";

Eigen::VectorXd Q(std::initializer_list<double> values) {
  Eigen::VectorXd q(values.size());
  int i = 0;
  for (double v : values) q[i++] = v;
  return q;
}

TEST(RobotModelTest, ForwardKinematicsOfTheTwoLinkArm) {
  const RobotModel model = RobotModel::FromUrdfString(kTwoLink, "two_link.urdf");
  const int tip = model.RequireLink("tip"), slider = model.RequireLink("slider");
  // q = 0: straight along x.
  EXPECT_TRUE(model.LinkPose(Q({0, 0, 0}), tip)
                  .isApprox(Pose::FromXyzRpy(1.5, 0, 0.1, 0, 0, 0).ToIsometry()));
  // j1 = 90 deg, j2 = -90 deg: link1 along y, link2 back along x.
  const Eigen::VectorXd q = Q({M_PI / 2, -M_PI / 2, 0.1});
  const std::vector<Eigen::Isometry3d> poses = model.LinkPoses(q);
  EXPECT_TRUE(poses[model.RequireLink("link1")].isApprox(
      Pose::FromXyzRpy(0, 0, 0.1, 0, 0, M_PI / 2).ToIsometry(), 1e-12));
  EXPECT_TRUE(poses[model.RequireLink("link2")].isApprox(
      Pose::FromXyzRpy(0, 1, 0.1, 0, 0, 0).ToIsometry(), 1e-12));
  EXPECT_TRUE(poses[tip].isApprox(Pose::FromXyzRpy(0.5, 1, 0.1, 0, 0, 0).ToIsometry(), 1e-12));
  // The slider moves along its joint frame's x, which is the tip's y.
  EXPECT_TRUE(
      poses[slider].isApprox(Pose::FromXyzRpy(0.5, 1.1, 0.1, 0, 0, M_PI / 2).ToIsometry(), 1e-12));
  // A base pose moves everything.
  const Pose base = Pose::FromXyzRpy(1, 2, 3, 0, 0, M_PI);
  EXPECT_TRUE(model.LinkPose(q, tip, base.ToIsometry())
                  .isApprox(Pose::FromXyzRpy(0.5, 1, 3.1, 0, 0, M_PI).ToIsometry(), 1e-12));
  for (size_t l = 0; l < poses.size(); ++l) {
    EXPECT_TRUE(model.LinkPose(q, static_cast<int>(l)).isApprox(poses[l], 1e-12)) << l;
  }
}

TEST(RobotModelTest, JacobianOfTheTwoLinkArm) {
  const RobotModel model = RobotModel::FromUrdfString(kTwoLink, "two_link.urdf");
  const auto j = model.Jacobian(Q({0, 0, 0}), model.RequireLink("tip"));
  ASSERT_EQ(j.cols(), 3);
  Eigen::Matrix<double, 6, 3> expected;
  expected << 0, 0, 0,  //
      1.5, 0.5, 0,      //
      0, 0, 0,          //
      0, 0, 0,          //
      0, 0, 0,          //
      1, 1, 0;
  EXPECT_TRUE(j.isApprox(expected, 1e-12)) << j;
  const auto js = model.Jacobian(Q({0, 0, 0}), model.RequireLink("slider"));
  EXPECT_TRUE(js.col(2).isApprox((Eigen::Matrix<double, 6, 1>() << 0, 1, 0, 0, 0, 0).finished()));
}

TEST(RobotModelTest, JacobianMatchesFiniteDifferencesOnChimp) {
  const RobotModel& chimp = test::Chimp();
  std::mt19937 rng(7);
  const Pose base = Pose::FromXyzRpy(0.3, -0.2, 0.05, 0.1, -0.05, 0.7);
  constexpr double kStep = 1e-6;
  for (const char* name : {"gripper_tcp", "gripper_finger_left", "arm_link_4"}) {
    const int link = chimp.RequireLink(name);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q = test::RandomArm(chimp, rng, 0.02);
      const auto jacobian = chimp.Jacobian(q, link, base.ToIsometry());
      ASSERT_EQ(jacobian.cols(), chimp.num_variables());
      for (int v = 0; v < chimp.num_variables(); ++v) {
        Eigen::VectorXd plus = q, minus = q;
        plus[v] += kStep;
        minus[v] -= kStep;
        const Eigen::Isometry3d a = chimp.LinkPose(plus, link, base.ToIsometry()),
                                b = chimp.LinkPose(minus, link, base.ToIsometry());
        Eigen::Matrix<double, 6, 1> numeric;
        numeric = PoseError(a, b) / (2 * kStep);
        EXPECT_LT((jacobian.col(v) - numeric).norm(), 1e-6)
            << name << " variable " << v << "\nanalytic " << jacobian.col(v).transpose()
            << "\nnumeric  " << numeric.transpose();
      }
    }
  }
}

TEST(RobotModelTest, ChimpKnownPoses) {
  const RobotModel& chimp = test::Chimp();
  const int tcp = chimp.RequireLink("gripper_tcp");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(chimp.num_variables());
  // Straight up from the arm mount (x 0.25, z 0.9): 1.29 m to the tool frame.
  EXPECT_TRUE(chimp.LinkPose(q, tcp).translation().isApprox(Eigen::Vector3d(0.25, 0, 2.19), 1e-12));
  EXPECT_NEAR(chimp.LinkPose(q, chimp.RequireLink("arm_link_2")).translation().z(), 1.1, 1e-12);
  // Shoulder at +90 deg: level and forward at the shoulder height, approach +x.
  q[1] = M_PI / 2;
  const Pose level = Pose::FromIsometry(chimp.LinkPose(q, tcp));
  EXPECT_TRUE(level.position.isApprox(Eigen::Vector3d(1.34, 0, 1.1), 1e-12)) << level.ToString();
  EXPECT_TRUE(
      (level.orientation * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
}

TEST(RobotModelTest, GripperTcpFollowsTheGraspConvention) {
  // z = approach, from the flange towards the fingertips; x = the finger closing
  // line; y perpendicular to it (a grasped cylinder's axis); origin between the
  // finger pads.
  const RobotModel& chimp = test::Chimp();
  const int tcp = chimp.RequireLink("gripper_tcp");
  const int flange = chimp.RequireLink("arm_link_7");
  const int left = chimp.RequireLink("gripper_finger_left");
  const int right = chimp.RequireLink("gripper_finger_right");
  const int left_joint = chimp.joints()[chimp.links()[left].parent_joint].variable;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = test::RandomArm(chimp, rng, 0.03);
    const std::vector<Eigen::Isometry3d> poses = chimp.LinkPoses(q);
    const Eigen::Matrix3d r = poses[tcp].linear();
    // Fingertips: the finger links' frames sit on the palm, the pads run 0.08 m along z.
    const Eigen::Vector3d tips = 0.5 * (poses[left] * Eigen::Vector3d(0, 0, 0.08) +
                                        poses[right] * Eigen::Vector3d(0, 0, 0.08));
    const Eigen::Vector3d approach = (tips - poses[flange].translation()).normalized();
    EXPECT_TRUE(r.col(2).isApprox(approach, 1e-9))
        << r.col(2).transpose() << " vs " << approach.transpose();
    // Origin on the line between the fingers, between the palm and the tips.
    const Eigen::Vector3d mid_left = poses[left].translation(),
                          mid_right = poses[right].translation();
    const Eigen::Vector3d closing = (mid_left - mid_right).normalized();
    EXPECT_NEAR(std::abs(r.col(0).dot(closing)), 1.0, 1e-9);
    EXPECT_NEAR(r.col(1).dot(closing), 0.0, 1e-9);
    // The finger joint's motion is along tcp x.
    const auto jacobian = chimp.Jacobian(q, left);
    EXPECT_NEAR(std::abs(jacobian.col(left_joint).head<3>().dot(r.col(0))), 1.0, 1e-9);
    const Eigen::Vector3d in_tcp = poses[tcp].inverse() * (0.5 * (mid_left + mid_right));
    EXPECT_NEAR(in_tcp.x(), 0.0, 1e-9);
    EXPECT_NEAR(in_tcp.y(), 0.0, 1e-9);
    EXPECT_LT(in_tcp.z(), 0.0);  // the palm is behind the tool frame
    const Eigen::Vector3d tips_in_tcp = poses[tcp].inverse() * tips;
    EXPECT_GT(tips_in_tcp.z(), 0.0);  // the fingertips are beyond it
  }
}

TEST(RobotModelTest, LimitsClampAndWithinLimits) {
  const RobotModel model = RobotModel::FromUrdfString(kTwoLink, "two_link.urdf");
  EXPECT_TRUE(model.LowerLimits().isApprox(Q({-3, -2, 0})));
  EXPECT_TRUE(model.UpperLimits().isApprox(Q({3, 2, 0.2})));
  EXPECT_TRUE(model.VelocityLimits().isApprox(Q({2, 2, 0.1})));
  EXPECT_TRUE(model.Clamp(Q({-4, 1, 0.5})).isApprox(Q({-3, 1, 0.2})));
  EXPECT_TRUE(model.WithinLimits(Q({3, -2, 0})));
  EXPECT_FALSE(model.WithinLimits(Q({3.001, 0, 0})));
  EXPECT_TRUE(model.WithinLimits(Q({3.001, 0, 0}), 0.01));
  EXPECT_FALSE(model.WithinLimits(Q({std::nan(""), 0, 0})));
  EXPECT_THROW_MESSAGE(model.Clamp(Q({0, 0})),
                       "configuration has 2 values, robot 'two_link' has 3 variables");
  EXPECT_THROW_MESSAGE(model.LinkPoses(Q({0})),
                       "configuration has 1 values, robot 'two_link' has 3 variables");
  EXPECT_THROW_MESSAGE(model.LinkPose(Q({0, 0, 0}), 9),
                       "link index 9 out of range (robot 'two_link' has 5 links)");
}

}  // namespace
}  // namespace jig::robot
