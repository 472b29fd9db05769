#include <gtest/gtest.h>
#include <jig/robot/kinematics.h>
#include <support/expect_throw_message.h>

#include <cmath>
#include <random>

#include "robot_test_util.h"

namespace jig::robot {
namespace {

Eigen::Isometry3d Transform(const Eigen::Vector3d& translation, double angle,
                            const Eigen::Vector3d& axis) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  t.translation() = translation;
  return t;
}

TEST(KinematicsTest, RotationErrorIsTheWorldRotationVectorFromOneToTheOther) {
  const Eigen::Quaterniond from(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d turn(0.1, -0.2, 0.4);
  const Eigen::Quaterniond to =
      Eigen::Quaterniond(Eigen::AngleAxisd(turn.norm(), turn.normalized())) * from;
  EXPECT_TRUE(RotationError(to, from).isApprox(turn, 1e-12));
  EXPECT_TRUE(RotationError(to.toRotationMatrix(), from.toRotationMatrix()).isApprox(turn, 1e-12));
  EXPECT_TRUE(RotationError(from, to).isApprox(-turn, 1e-12));
  EXPECT_EQ(RotationError(from, from), Eigen::Vector3d::Zero());
}

TEST(KinematicsTest, RotationVectorTakesTheShortWayRound) {
  // 270 deg about z is -90 deg about z; the quaternion's sign does not matter.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(1.5 * M_PI, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(RotationVector(q).isApprox(Eigen::Vector3d(0, 0, -M_PI / 2), 1e-12));
  EXPECT_TRUE(RotationVector(Eigen::Quaterniond(-q.coeffs()))
                  .isApprox(Eigen::Vector3d(0, 0, -M_PI / 2), 1e-12));
  // A half turn keeps its full angle.
  EXPECT_NEAR(
      RotationVector(Eigen::Matrix3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()))).norm(),
      M_PI, 1e-12);
}

TEST(KinematicsTest, PoseErrorIsTranslationThenRotationInTheWorld) {
  const Eigen::Isometry3d current = Transform({1, 2, 3}, 0.2, {0, 0, 1});
  const Eigen::Isometry3d target = Transform({1.5, 2, 2}, 0.5, {0, 0, 1});
  const Vector6d e = PoseError(target, current);
  EXPECT_TRUE(e.head<3>().isApprox(Eigen::Vector3d(0.5, 0, -1), 1e-12));
  EXPECT_TRUE(e.tail<3>().isApprox(Eigen::Vector3d(0, 0, 0.3), 1e-12));
}

TEST(KinematicsTest, ChainJointsWalkFromTheRootToTheLink) {
  const RobotModel& chimp = test::Chimp();
  const int tcp = chimp.RequireLink("gripper_tcp");
  const std::vector<int> joints = ChainJoints(chimp, tcp);
  ASSERT_FALSE(joints.empty());
  EXPECT_EQ(chimp.joints()[joints.back()].child_link, tcp);
  EXPECT_EQ(chimp.joints()[joints.front()].parent_link, 0);
  for (std::size_t i = 1; i < joints.size(); ++i) {
    EXPECT_EQ(chimp.joints()[joints[i]].parent_link, chimp.joints()[joints[i - 1]].child_link);
  }
  EXPECT_TRUE(ChainJoints(chimp, 0).empty());
  EXPECT_THROW_MESSAGE(ChainJoints(chimp, -1), "link index -1 out of range (robot 'chimp' has " +
                                                   std::to_string(chimp.links().size()) +
                                                   " links)");
}

TEST(KinematicsTest, ChainAndForwardKinematicsAgree) {
  const RobotModel& chimp = test::Chimp();
  const Eigen::Isometry3d base = Transform({0.3, -1, 0.2}, 0.7, {0, 0, 1});
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::RandomArm(chimp, rng, 0.01);
    const std::vector<Eigen::Isometry3d> frames = ForwardKinematics(chimp, q, base);
    ASSERT_EQ(frames.size(), chimp.links().size());
    for (int link = 0; link < static_cast<int>(frames.size()); ++link) {
      const Eigen::Isometry3d tip = KinematicChain(chimp, link).TipPose(q, base);
      EXPECT_TRUE(tip.matrix().isApprox(frames[link].matrix(), 1e-12)) << link;
    }
  }
}

TEST(KinematicsTest, JacobianMatchesFiniteDifferencesInTheChosenColumns) {
  const RobotModel& chimp = test::Chimp();
  const int tcp = chimp.RequireLink("gripper_tcp");
  const std::vector<int> arm = chimp.ChainVariables(tcp);
  // Columns in a different order, and one variable off the chain (a zero column).
  std::vector<int> columns(arm.rbegin(), arm.rend());
  int off_chain = -1;
  for (int v = 0; v < chimp.num_variables(); ++v) {
    if (std::find(arm.begin(), arm.end(), v) == arm.end()) off_chain = v;
  }
  ASSERT_GE(off_chain, 0);
  columns.push_back(off_chain);
  const KinematicChain chain(chimp, tcp, columns);
  EXPECT_EQ(chain.columns(), columns);
  const Eigen::Isometry3d base = Transform({1, 0, 0}, -0.4, {0, 0, 1});
  std::mt19937 rng(3);
  const Eigen::VectorXd q = test::RandomArm(chimp, rng, 0.02);
  Matrix6Xd jacobian(6, columns.size());
  const Eigen::Isometry3d tip = chain.Evaluate(q, base, jacobian);
  EXPECT_TRUE(tip.matrix().isApprox(chain.TipPose(q, base).matrix(), 1e-14));
  const double h = 1e-6;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    Eigen::VectorXd plus = q, minus = q;
    plus[columns[c]] += h;
    minus[columns[c]] -= h;
    const Eigen::Isometry3d a = chain.TipPose(plus, base), b = chain.TipPose(minus, base);
    Vector6d numeric;
    numeric.head<3>() = (a.translation() - b.translation()) / (2 * h);
    numeric.tail<3>() = RotationError(a.linear(), b.linear()) / (2 * h);
    EXPECT_TRUE(jacobian.col(c).isApprox(numeric, 1e-6) ||
                (jacobian.col(c) - numeric).norm() < 1e-8)
        << "column " << c << ": " << jacobian.col(c).transpose() << " vs " << numeric.transpose();
  }
  EXPECT_EQ(jacobian.col(columns.size() - 1), Vector6d::Zero());
}

TEST(KinematicsTest, ChainRefusesAColumnOutOfRange) {
  const RobotModel& chimp = test::Chimp();
  EXPECT_THROW_MESSAGE(KinematicChain(chimp, 0, {99}),
                       "variable 99 out of range (robot 'chimp' has " +
                           std::to_string(chimp.num_variables()) + " variables)");
}

TEST(KinematicsTest, DampedLeastSquaresStepSolvesAWellConditionedTask) {
  // A 6 x 7 Jacobian of full row rank: with little damping J dq = e.
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  Matrix6Xd j(6, 7);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 7; ++c) j(r, c) = normal(rng);
  }
  Vector6d e;
  e << 0.1, -0.2, 0.05, 0.01, 0.0, -0.03;
  const Eigen::VectorXd dq = DampedLeastSquaresStep(j, e, 1e-12);
  EXPECT_TRUE((j * dq).isApprox(e, 1e-8));
  // Damping shortens the step.
  EXPECT_LT(DampedLeastSquaresStep(j, e, 10.0).norm(), dq.norm());
  // A null-space step leaves the task where it is.
  Eigen::VectorXd v(7);
  v << 1, 2, 3, 4, 5, 6, 7;
  EXPECT_LT((j * NullSpaceStep(j, v, 1e-12)).norm(), 1e-8);
}

TEST(KinematicsTest, JointTransformsTurnAndSlideAboutTheJointAxis) {
  Joint revolute;
  revolute.type = Joint::Type::kRevolute;
  revolute.origin = core::Pose::FromXyzRpy(1, 0, 0, 0, 0, 0);
  revolute.axis = Eigen::Vector3d::UnitZ();
  const Eigen::Isometry3d r = JointTransform(revolute, M_PI / 2);
  EXPECT_TRUE(r.translation().isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE((r.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  Joint prismatic = revolute;
  prismatic.type = Joint::Type::kPrismatic;
  prismatic.axis = Eigen::Vector3d::UnitY();
  EXPECT_TRUE(JointTransform(prismatic, 0.25).translation().isApprox(Eigen::Vector3d(1, 0.25, 0)));
  Joint fixed = revolute;
  fixed.type = Joint::Type::kFixed;
  EXPECT_TRUE(JointTransform(fixed, 3.0).isApprox(revolute.origin.ToIsometry()));
}

}  // namespace
}  // namespace jig::robot
