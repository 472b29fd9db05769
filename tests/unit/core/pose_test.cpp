#include <gtest/gtest.h>
#include <jig/core/pose.h>
#include <support/expect_throw_message.h>

#include <cmath>
#include <limits>
#include <random>

namespace jig::core {
namespace {

Eigen::Quaterniond RpyByAngleAxis(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

TEST(PoseTest, RpyIsZThenYThenX) {
  const Pose pose = Pose::FromXyzRpy(1, 2, 3, 0.3, -0.2, 1.1);
  EXPECT_TRUE(pose.orientation.isApprox(RpyByAngleAxis(0.3, -0.2, 1.1), 1e-14));
  EXPECT_EQ(pose.position, Eigen::Vector3d(1, 2, 3));
  // Yaw alone turns x onto y.
  const Pose yaw = Pose::FromXyzRpy(0, 0, 0, 0, 0, M_PI / 2);
  EXPECT_TRUE((yaw.orientation * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
}

TEST(PoseTest, RpyRecoversTheAnglesItWasBuiltFrom) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI + 1e-3, M_PI - 1e-3);
  std::uniform_real_distribution<double> pitch(-M_PI / 2 + 1e-3, M_PI / 2 - 1e-3);
  for (int i = 0; i < 200; ++i) {
    const double r = angle(rng), p = pitch(rng), y = angle(rng);
    const Eigen::Vector3d rpy = Pose::FromXyzRpy(0, 0, 0, r, p, y).Rpy();
    EXPECT_NEAR(rpy.x(), r, 1e-9);
    EXPECT_NEAR(rpy.y(), p, 1e-9);
    EXPECT_NEAR(rpy.z(), y, 1e-9);
  }
}

TEST(PoseTest, RpyAtGimbalLockStillGivesTheSameRotation) {
  for (double pitch : {M_PI / 2, -M_PI / 2}) {
    const Pose pose = Pose::FromXyzRpy(0, 0, 0, 0.4, pitch, -0.7);
    const Eigen::Vector3d rpy = pose.Rpy();
    EXPECT_TRUE(RpyByAngleAxis(rpy.x(), rpy.y(), rpy.z()).isApprox(pose.orientation, 1e-9) ||
                RpyByAngleAxis(rpy.x(), rpy.y(), rpy.z())
                    .coeffs()
                    .isApprox(-pose.orientation.coeffs(), 1e-9));
  }
}

TEST(PoseTest, RpyOfARotationMatrixIsThePosesRpy) {
  const Pose p = Pose::FromXyzRpy(0, 0, 0, 0.3, -0.7, 2.0);
  EXPECT_TRUE(Pose::RpyOf(p.orientation.toRotationMatrix()).isApprox(p.Rpy(), 1e-14));
  EXPECT_TRUE(
      Pose::RpyOf(p.ToIsometry().linear()).isApprox(Eigen::Vector3d(0.3, -0.7, 2.0), 1e-12));
}

TEST(PoseTest, ParsesSixAndSevenNumbers) {
  const Pose rpy = Pose::Parse("1 2 3 0.1 0.2 0.3");
  EXPECT_TRUE(rpy.IsApprox(Pose::FromXyzRpy(1, 2, 3, 0.1, 0.2, 0.3)));
  const Pose quaternion = Pose::Parse("  1 2 3\t0 0 0 2 ");
  EXPECT_EQ(quaternion.position, Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(quaternion.orientation.isApprox(Eigen::Quaterniond(0, 0, 0, 1)));
  const Pose degrees = Pose::Parse("0 0 0 0 0 90deg");
  EXPECT_TRUE(degrees.IsApprox(Pose::FromXyzRpy(0, 0, 0, 0, 0, M_PI / 2)));
}

TEST(PoseTest, ToStringReadsBackToTheSamePose) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 100; ++i) {
    const Pose pose = Pose::FromXyzRpy(u(rng), u(rng), u(rng), u(rng), u(rng) / 2, u(rng));
    const Pose back = Pose::Parse(pose.ToString());
    EXPECT_EQ(back.position, pose.position);  // positions are exact
    EXPECT_TRUE(back.IsApprox(pose, 1e-14));
    const Pose exact = Pose::Parse(pose.ToExactString());
    EXPECT_EQ(exact.position, pose.position);
    EXPECT_EQ(exact.orientation.coeffs(), pose.orientation.coeffs());
  }
  EXPECT_EQ(Pose::FromXyzRpy(0.1, 0, -2, 0, 0, 0).ToString(), "0.1 0 -2 0 0 0");
  EXPECT_EQ(Pose::FromXyzRpy(1, 2, 3, 0, 0, M_PI).ToString(), "1 2 3 0 0 3.141592653589793");
  EXPECT_EQ(Pose::FromXyzRpy(1, 2, 3, 0, 0, 0).ToShortString(),
            "1.0000 2.0000 3.0000 0.0000 0.0000 0.0000");
}

TEST(PoseTest, RefusesTextThatIsNotAPose) {
  const char* kExpected = "pose: expected \"x y z roll pitch yaw\" or \"x y z qw qx qy qz\", got ";
  EXPECT_THROW_MESSAGE(Pose::Parse("1 2"), std::string(kExpected) + "\"1 2\"");
  EXPECT_THROW_MESSAGE(Pose::Parse("1 2 3 4 5 x"), std::string(kExpected) + "\"1 2 3 4 5 x\"");
  EXPECT_THROW_MESSAGE(Pose::Parse(""), std::string(kExpected) + "\"\"");
  EXPECT_THROW_MESSAGE(Pose::Parse("1 2 3 4 5 6 7 8"),
                       std::string(kExpected) + "\"1 2 3 4 5 6 7 8\"");
  // Degrees only for the angles of the 6-number form.
  EXPECT_THROW_MESSAGE(Pose::Parse("1deg 2 3 4 5 6"),
                       std::string(kExpected) + "\"1deg 2 3 4 5 6\"");
}

TEST(PoseTest, RefusesNonFiniteValues) {
  EXPECT_THROW_MESSAGE(Pose::Parse("0 0 0 0 0 nan"), "pose: yaw is not a finite number (got nan)");
  EXPECT_THROW_MESSAGE(Pose::Parse("inf 0 0 0 0 0"), "pose: x is not a finite number (got inf)");
  EXPECT_THROW_MESSAGE(Pose::FromXyzRpy(0, 0, 0, 0, -std::numeric_limits<double>::infinity(), 0),
                       "pose: pitch is not a finite number (got -inf)");
  EXPECT_THROW_MESSAGE(Pose::Parse("0 0 0 1 0 nan 0"), "pose: qy is not a finite number (got nan)");
}

TEST(PoseTest, RefusesAQuaternionThatCannotBeNormalised) {
  EXPECT_THROW_MESSAGE(Pose::Parse("0 0 0 0 0 0 0"),
                       "pose: quaternion (qw qx qy qz) = (0 0 0 0) cannot be normalised (norm 0 < "
                       "1e-09)");
  EXPECT_THROW_MESSAGE(
      Pose::FromQuaternion(Eigen::Vector3d::Zero(), 1e-10, 0, 0, 0),
      "pose: quaternion (qw qx qy qz) = (1e-10 0 0 0) cannot be normalised (norm 1e-10 < 1e-09)");
}

TEST(PoseTest, ComposesAndInverts) {
  const Pose a = Pose::FromXyzRpy(1, 0, 0, 0, 0, M_PI / 2);
  const Pose b = Pose::FromXyzRpy(1, 0, 0, 0, 0, 0);
  // b expressed in a's frame: one metre along a's x, which is world y.
  EXPECT_TRUE((a * b).IsApprox(Pose::FromXyzRpy(1, 1, 0, 0, 0, M_PI / 2)));
  EXPECT_TRUE((a * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(1, 1, 0)));
  EXPECT_TRUE((a * a.Inverse()).IsApprox(Pose::Identity()));
  EXPECT_TRUE((a.Inverse() * a).IsApprox(Pose::Identity()));
  const Pose c = Pose::FromXyzRpy(0.3, -1, 2, 0.2, 0.4, -1);
  EXPECT_TRUE(Pose::FromIsometry(c.ToIsometry()).IsApprox(c, 1e-12));
  EXPECT_TRUE(((a * c).ToIsometry()).isApprox(a.ToIsometry() * c.ToIsometry()));
  // q and -q are the same rotation.
  Pose flipped = c;
  flipped.orientation.coeffs() = -c.orientation.coeffs();
  EXPECT_TRUE(flipped.IsApprox(c));
  EXPECT_FALSE(Pose::FromXyzRpy(0, 0, 0, 0, 0, 1e-6).IsApprox(Pose::Identity()));
}

}  // namespace
}  // namespace jig::core
