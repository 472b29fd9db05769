#include <gtest/gtest.h>
#include <jig/robot/robot_model.h>
#include <support/expect_throw_message.h>
#include <support/kind_test_util.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "robot_test_util.h"

namespace jig::robot {
namespace {

using core::Pose;
using core::Tsr;

Tsr FixedAt(const Pose& pose) {
  Tsr tsr;
  tsr.origin = pose;
  return tsr;
}

class IkTest : public ::testing::Test {
 protected:
  const RobotModel& chimp_ = test::Chimp();
  const int tcp_ = chimp_.RequireLink("gripper_tcp");
  const Eigen::VectorXd zero_ = Eigen::VectorXd::Zero(chimp_.num_variables());
  // A comfortable start: arm forward and bent, gripper pointing forward-down.
  Eigen::VectorXd Ready() const {
    Eigen::VectorXd q = zero_;
    q.head<7>() << 0, 0.8, 0, -1.2, 0, 0.9, 0;
    return q;
  }
  // The tcp's pose at `q`, the base at `base`.
  Pose TcpAt(const Eigen::VectorXd& q, const Pose& base = Pose::Identity()) const {
    return Pose::FromIsometry(chimp_.LinkPose(q, tcp_, base.ToIsometry()));
  }
};

TEST_F(IkTest, SolvesRandomReachablePosesWithinLimits) {
  std::mt19937 rng(42);
  int solved = 0, attempts = 0;
  double seconds = 0;
  constexpr int kTrials = 200;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::VectorXd goal = test::RandomArm(chimp_, rng);
    const Pose target = TcpAt(goal);
    const auto start = std::chrono::steady_clock::now();
    const IkResult result =
        SolveIk(chimp_, FixedAt(target), tcp_, Ready(), Eigen::Isometry3d::Identity(), rng);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    attempts += result.attempts;
    ASSERT_EQ(result.status, IkResult::Status::kSolved) << result.reason;
    ++solved;
    EXPECT_TRUE(chimp_.WithinLimits(result.q));
    const Pose reached = TcpAt(result.q);
    EXPECT_LT((reached.position - target.position).norm(), 1e-4);
    EXPECT_LT(test::AngleBetween(reached, target), 1e-4);
    EXPECT_LT(result.residual, 2e-4);
    EXPECT_EQ(result.q.tail<2>(), Eigen::Vector2d::Zero());  // fingers untouched
  }
  std::printf(
      "[ IK timing ] random reachable poses from a fixed seed: %d/%d solved, %.2f attempts "
      "and %.1f us per solve\n",
      solved, kTrials, double(attempts) / kTrials, 1e6 * seconds / kTrials);
}

TEST_F(IkTest, NearbySeedIsFast) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.1);
  constexpr int kTrials = 2000;
  int solved = 0;
  double seconds = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::VectorXd goal = test::RandomArm(chimp_, rng);
    const Pose target = TcpAt(goal);
    Eigen::VectorXd seed = goal;
    for (int v = 0; v < 7; ++v) seed[v] += noise(rng);
    const auto start = std::chrono::steady_clock::now();
    const IkResult result =
        SolveIk(chimp_, FixedAt(target), tcp_, seed, Eigen::Isometry3d::Identity(), rng);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (result.status == IkResult::Status::kSolved && result.attempts == 1) ++solved;
  }
  std::printf(
      "[ IK timing ] nearby seed (0.1 rad noise): %d/%d solved on the first attempt, "
      "%.1f us per solve\n",
      solved, kTrials, 1e6 * seconds / kTrials);
  EXPECT_GT(solved, kTrials * 9 / 10);
}

TEST_F(IkTest, FarPoseIsUnreachableWithTheBestResidual) {
  std::mt19937 rng(1);
  const Pose far = Pose::FromXyzRpy(3.5, 0, 1.1, 0, M_PI / 2, 0);
  const IkResult result =
      SolveIk(chimp_, FixedAt(far), tcp_, Ready(), Eigen::Isometry3d::Identity(), rng);
  EXPECT_EQ(result.status, IkResult::Status::kUnreachable);
  EXPECT_EQ(result.attempts, 21);
  // About 3.5 - 1.34 (the reach forward at shoulder height) = 2.16 m short.
  EXPECT_EQ(result.reason.rfind("unreachable: best residual 2.", 0), 0u) << result.reason;
  EXPECT_NE(result.reason.find(" m / "), std::string::npos) << result.reason;
  EXPECT_NE(result.reason.find(" rad after 21 attempts"), std::string::npos) << result.reason;
  EXPECT_GT(result.residual, 2.0);
  EXPECT_TRUE(chimp_.WithinLimits(result.q));
  std::printf("[ IK ] %s\n", result.reason.c_str());
}

TEST_F(IkTest, FreeYawSolutionLiesInTheRegion) {
  std::mt19937 rng(9);
  // A point in front at table height, gripper pointing down, any yaw within
  // +-90 deg, and 5 cm of slack in x.
  Tsr region;
  region.origin = Pose::FromXyzRpy(0.8, 0.1, 0.9, M_PI, 0, 0);  // z down
  region.bounds.row(0) << -0.05, 0.05;
  region.bounds.row(5) << -M_PI / 2, M_PI / 2;
  const IkResult result =
      SolveIk(chimp_, region, tcp_, Ready(), Eigen::Isometry3d::Identity(), rng);
  ASSERT_EQ(result.status, IkResult::Status::kSolved) << result.reason;
  EXPECT_TRUE(region.Contains(TcpAt(result.q), 2e-4))
      << region.Displacement(TcpAt(result.q)).transpose();
  EXPECT_TRUE(chimp_.WithinLimits(result.q));
}

TEST_F(IkTest, AcceptRejectingEverySolutionIsUnreachable) {
  std::mt19937 rng(2);
  // A region holding every pose: each attempt converges at once, and is refused.
  Tsr anywhere;
  anywhere.bounds.topRows<3>() << -10, 10, -10, 10, -10, 10;
  anywhere.bounds.bottomRows<3>() << -M_PI, M_PI, -M_PI, M_PI, -M_PI, M_PI;
  int calls = 0;
  const IkResult result = SolveIk(chimp_, anywhere, tcp_, Ready(), Eigen::Isometry3d::Identity(),
                                  rng, {}, [&](const Eigen::VectorXd&) {
                                    ++calls;
                                    return false;
                                  });
  EXPECT_EQ(result.status, IkResult::Status::kUnreachable);
  EXPECT_EQ(result.reason, "all 21 solutions rejected (e.g. in collision)");
  EXPECT_EQ(result.attempts, 21);
  EXPECT_EQ(calls, 21);
  EXPECT_EQ(result.q.size(), chimp_.num_variables());
}

TEST_F(IkTest, SomeRejectedSomeNotConvergedSaysBoth) {
  std::mt19937 rng(2);
  const Pose target = TcpAt(Ready());
  int calls = 0;
  const IkResult result =
      SolveIk(chimp_, FixedAt(target), tcp_, Ready(), Eigen::Isometry3d::Identity(), rng, {},
              [&](const Eigen::VectorXd&) {
                ++calls;
                return false;
              });
  EXPECT_EQ(result.status, IkResult::Status::kUnreachable);
  EXPECT_EQ(result.attempts, 21);
  ASSERT_GT(calls, 0);
  if (calls < 21) {  // random restarts that stall at joint limits do not converge
    const std::string prefix = "unreachable: " + std::to_string(calls) +
                               " of 21 solutions rejected (e.g. in collision), best residual of "
                               "the others ";
    EXPECT_EQ(result.reason.rfind(prefix, 0), 0u) << result.reason;
    EXPECT_NE(result.reason.find(" m / "), std::string::npos) << result.reason;
  }
}

TEST_F(IkTest, AcceptCanRejectSomeSolutions) {
  std::mt19937 rng(4);
  const Pose target = TcpAt(Ready());
  int calls = 0;
  // Refuses elbow-down solutions of the kind the seed gives (q4 < 0).
  const IkResult result =
      SolveIk(chimp_, FixedAt(target), tcp_, Ready(), Eigen::Isometry3d::Identity(), rng, {},
              [&](const Eigen::VectorXd& q) {
                ++calls;
                return q[3] > 0;
              });
  ASSERT_EQ(result.status, IkResult::Status::kSolved) << result.reason;
  EXPECT_GT(result.q[3], 0);
  EXPECT_GE(result.attempts, 2);
  EXPECT_GE(calls, 2);  // the seed's own solution was refused
  EXPECT_LE(calls, result.attempts);
  EXPECT_LT((TcpAt(result.q).position - target.position).norm(), 1e-4);
}

TEST_F(IkTest, MovesOnlyTheGivenVariables) {
  std::mt19937 rng(6);
  Eigen::VectorXd seed = Ready();
  seed[7] = 0.03;  // fingers: not on the tcp chain, kept
  seed[0] = 0.4;   // arm_joint_1 held by restricting the variables
  const Pose target =
      TcpAt((Eigen::VectorXd(9) << 0.4, 0.6, 0.2, -1.0, 0.1, 1.0, 0.3, 0, 0).finished());
  IkOptions options;
  options.variables = {1, 2, 3, 4, 5, 6};
  const IkResult result =
      SolveIk(chimp_, FixedAt(target), tcp_, seed, Eigen::Isometry3d::Identity(), rng, options);
  ASSERT_EQ(result.status, IkResult::Status::kSolved) << result.reason;
  EXPECT_EQ(result.q[0], 0.4);
  EXPECT_EQ(result.q[7], 0.03);
  EXPECT_EQ(result.q[8], 0.0);
}

TEST_F(IkTest, WorksWithABasePose) {
  std::mt19937 rng(8);
  const Pose base = Pose::FromXyzRpy(2, -1, 0, 0, 0, 2.5);
  std::mt19937 qrng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose target = TcpAt(test::RandomArm(chimp_, qrng), base);
    const IkResult result = SolveIk(chimp_, FixedAt(target), tcp_, Ready(), base.ToIsometry(), rng);
    ASSERT_EQ(result.status, IkResult::Status::kSolved) << result.reason;
    EXPECT_LT((TcpAt(result.q, base).position - target.position).norm(), 1e-4);
  }
}

TEST_F(IkTest, ReachesAGraspCylinderOnATable) {
  // The GraspCylinder fixture's grasp TSR, with the gripper_tcp convention: a
  // vertical cylinder in front of the robot at table height, any angle about it.
  const Pose cylinder = Pose::FromXyzRpy(0.85, -0.1, 0.95, 0, 0, 0);
  const core::Fixture fixture = core::test::MakeFixture(
      "GraspCylinder", "bottle", {{"roll_range", "6.283185307179586"}, {"slide_range", "0.5"}},
      cylinder);
  const auto constraints = core::KindRegistry::Builtin()
                               .Get("GraspCylinder")
                               .Constraints(fixture, core::test::ContextAt(cylinder));
  std::mt19937 rng(12);
  for (const char* name : {"pregrasp", "grasp"}) {
    const Tsr tsr = core::test::Find(constraints, name).tsr;
    const IkResult result = SolveIk(chimp_, tsr, tcp_, Ready(), Eigen::Isometry3d::Identity(), rng);
    ASSERT_EQ(result.status, IkResult::Status::kSolved) << name << ": " << result.reason;
    const Pose tcp = TcpAt(result.q);
    EXPECT_TRUE(tsr.Contains(tcp, 2e-4)) << name;
    // y along the cylinder axis (world z), z pointing at the axis (horizontal).
    const Eigen::Matrix3d r = tcp.orientation.toRotationMatrix();
    EXPECT_NEAR(r.col(1).z(), 1.0, 1e-3) << name;
    EXPECT_NEAR(r.col(2).z(), 0.0, 1e-3) << name;
    Eigen::Vector3d to_axis = cylinder.position - tcp.position;
    to_axis.z() = 0;
    if (to_axis.norm() > 1e-3) {
      EXPECT_NEAR(to_axis.normalized().dot(r.col(2)), 1.0, 1e-3) << name;
    }
  }
}

TEST_F(IkTest, RefusesBadArguments) {
  std::mt19937 rng(0);
  const Tsr tsr = FixedAt(Pose::Identity());
  EXPECT_THROW_MESSAGE(SolveIk(chimp_, tsr, 99, zero_, Eigen::Isometry3d::Identity(), rng),
                       "SolveIk: tip link index 99 out of range (robot 'chimp' has 14 links)");
  EXPECT_THROW_MESSAGE(
      SolveIk(chimp_, tsr, tcp_, Eigen::VectorXd::Zero(3), Eigen::Isometry3d::Identity(), rng),
      "SolveIk: seed has 3 values, robot 'chimp' has 9 variables");
  IkOptions options;
  options.variables = {12};
  EXPECT_THROW_MESSAGE(
      SolveIk(chimp_, tsr, tcp_, zero_, Eigen::Isometry3d::Identity(), rng, options),
      "SolveIk: variable 12 out of range (robot 'chimp' has 9 variables)");
}

}  // namespace
}  // namespace jig::robot
