#include <gtest/gtest.h>
#include <jig/core/tsr.h>

#include <cmath>

namespace jig::core {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

Vector6d V(double x, double y, double z, double r, double p, double yaw) {
  Vector6d v;
  v << x, y, z, r, p, yaw;
  return v;
}

// A region 1 m along x of a turned origin, with yaw in [-0.5, 0.5] and x in [0, 2].
Tsr SampleTsr() {
  Tsr tsr;
  tsr.origin = Pose::FromXyzRpy(1, 0, 0, 0, 0, M_PI / 2);
  tsr.offset = Pose::FromXyzRpy(0, 0, 0.1, 0, 0, 0);
  tsr.bounds.row(0) << 0, 2;
  tsr.bounds.row(5) << -0.5, 0.5;
  return tsr;
}

TEST(TsrTest, CoordinatesUndoOriginAndOffset) {
  const Tsr tsr = SampleTsr();
  const Vector6d w = V(1.5, 0.2, -0.3, 0.1, -0.2, 0.4);
  const Pose ee = tsr.origin * Pose::FromXyzRpy(1.5, 0.2, -0.3, 0.1, -0.2, 0.4) * tsr.offset;
  EXPECT_TRUE(tsr.Coordinates(ee).isApprox(w, 1e-12));
}

TEST(TsrTest, ContainsWhatIsInsideOnly) {
  const Tsr tsr = SampleTsr();
  EXPECT_TRUE(tsr.Contains(tsr.PoseAt(V(1, 0, 0, 0, 0, 0.3))));
  EXPECT_TRUE(tsr.Contains(tsr.PoseAt(V(2, 0, 0, 0, 0, -0.5))));
  // origin * (x=1) is world (1, 1, 0); its offset puts the ee 0.1 above.
  EXPECT_TRUE(
      tsr.PoseAt(V(1, 0, 0, 0, 0, 0)).IsApprox(Pose::FromXyzRpy(1, 1, 0.1, 0, 0, M_PI / 2)));
  EXPECT_FALSE(tsr.Contains(tsr.origin * Pose::FromXyzRpy(2.1, 0, 0, 0, 0, 0) * tsr.offset));
  EXPECT_FALSE(tsr.Contains(tsr.origin * Pose::FromXyzRpy(1, 0.01, 0, 0, 0, 0) * tsr.offset));
  EXPECT_FALSE(tsr.Contains(tsr.origin * Pose::FromXyzRpy(1, 0, 0, 0, 0, 0.6) * tsr.offset));
  EXPECT_FALSE(tsr.Contains(tsr.origin * Pose::FromXyzRpy(1, 0, 0, 0.01, 0, 0) * tsr.offset));
}

TEST(TsrTest, DisplacementIsHowFarOutside) {
  const Tsr tsr = SampleTsr();
  const Vector6d d =
      tsr.Displacement(tsr.origin * Pose::FromXyzRpy(-0.5, 0.25, 0, 0, 0, 0.7) * tsr.offset);
  EXPECT_TRUE(d.isApprox(V(-0.5, 0.25, 0, 0, 0, 0.2), 1e-12)) << d.transpose();
  EXPECT_TRUE(tsr.Displacement(tsr.PoseAt(V(1, 0, 0, 0, 0, 0))).isZero(1e-12));
}

TEST(TsrTest, AnglesWrap) {
  Tsr tsr;
  tsr.bounds.row(5) << 3.0, 3.3;  // across +-pi
  EXPECT_TRUE(tsr.Contains(Pose::FromXyzRpy(0, 0, 0, 0, 0, -3.1)));
  EXPECT_TRUE(tsr.Contains(Pose::FromXyzRpy(0, 0, 0, 0, 0, 3.1)));
  EXPECT_FALSE(tsr.Contains(Pose::FromXyzRpy(0, 0, 0, 0, 0, -2.9)));
  // The short way round: 2.9 is 0.1 below the interval.
  EXPECT_NEAR(tsr.Displacement(Pose::FromXyzRpy(0, 0, 0, 0, 0, 2.9))[5], -0.1, 1e-12);
  // -2.9 is 3.3 + 0.0832: just above it.
  EXPECT_NEAR(tsr.Displacement(Pose::FromXyzRpy(0, 0, 0, 0, 0, -2.9))[5], -2.9 + 2 * M_PI - 3.3,
              1e-12);
  // A full turn is free.
  tsr.bounds.row(5) << -M_PI, M_PI;
  EXPECT_TRUE(tsr.Contains(Pose::FromXyzRpy(0, 0, 0, 0, 0, M_PI)));
  EXPECT_TRUE(tsr.Contains(Pose::FromXyzRpy(0, 0, 0, 0, 0, -M_PI + 1e-9)));
  // Displacements are within (-pi, pi].
  tsr.bounds.row(5) << 0, 0;
  EXPECT_NEAR(tsr.Displacement(Pose::FromXyzRpy(0, 0, 0, 0, 0, 3))[5], 3, 1e-12);
  EXPECT_NEAR(tsr.Displacement(Pose::FromXyzRpy(0, 0, 0, 0, 0, -3))[5], -3, 1e-12);
}

TEST(TsrTest, PoseAtClampsToTheBounds) {
  const Tsr tsr = SampleTsr();
  EXPECT_TRUE(tsr.PoseAt(V(5, 1, 1, 1, 1, 1)).IsApprox(tsr.PoseAt(V(2, 0, 0, 0, 0, 0.5))));
}

TEST(TsrTest, InFrameMovesTheOriginOnly) {
  const Tsr tsr = SampleTsr();
  const Pose frame = Pose::FromXyzRpy(0, 0, 2, 0.3, 0, 0);
  const Tsr moved = tsr.InFrame(frame);
  EXPECT_TRUE(moved.origin.IsApprox(frame * tsr.origin));
  EXPECT_TRUE(moved.offset.IsApprox(tsr.offset));
  EXPECT_EQ(moved.bounds, tsr.bounds);
  const Pose inside = tsr.PoseAt(V(1.2, 0, 0, 0, 0, 0.1));
  EXPECT_TRUE(moved.Contains(frame * inside));
  EXPECT_FALSE(moved.Contains(inside));
}

TEST(TsrTest, DefaultIsTheSinglePoseAtTheOrigin) {
  const Tsr tsr;
  EXPECT_TRUE(tsr.Contains(Pose::Identity()));
  EXPECT_FALSE(tsr.Contains(Pose::FromXyzRpy(1e-3, 0, 0, 0, 0, 0)));
  EXPECT_TRUE(tsr.Contains(Pose::FromXyzRpy(1e-7, 0, 0, 0, 0, 0)));  // default tolerance 1e-6
  EXPECT_FALSE(tsr.Contains(Pose::FromXyzRpy(1e-7, 0, 0, 0, 0, 0), 1e-8));
}

}  // namespace
}  // namespace jig::core
