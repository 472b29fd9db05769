// The fields' geometry: every pairing's closest point against a brute-force
// reference, the weighting W(d), the blend and the orientation clue.

#include <gtest/gtest.h>
#include <jig/guidance/field.h>

#include <cmath>
#include <random>
#include <vector>

namespace jig::guidance {
namespace {

// The nearest of `samples` to `p`.
Eigen::Vector3d Nearest(const std::vector<Eigen::Vector3d>& samples, const Eigen::Vector3d& p) {
  Eigen::Vector3d best = samples.front();
  for (const auto& s : samples) {
    if ((s - p).squaredNorm() < (best - p).squaredNorm()) best = s;
  }
  return best;
}

// Checks ClosestOn against the densest sampling of the feature, for random
// queries around it: the distance within the sampling step, the point on the
// feature no farther than the sampled one.
void ExpectMatchesBruteForce(const Feature& f, const std::vector<Eigen::Vector3d>& samples,
                             double step, const char* what) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const Closest c = ClosestOn(f, p);
    const Eigen::Vector3d ref = Nearest(samples, p);
    const double ref_d = (ref - p).norm();
    EXPECT_NEAR(c.distance, ref_d, step) << what << " at " << p.transpose();
    EXPECT_LE(c.distance, ref_d + 1e-12) << what;
    EXPECT_NEAR(c.distance, (c.point - p).norm(), 1e-12) << what;
    // The closest point is on the feature: near some sample.
    EXPECT_LT((Nearest(samples, c.point) - c.point).norm(), step) << what;
  }
}

TEST(FieldTest, PointPointClosestIsThePoint) {
  Feature f;
  f.shape = Feature::Shape::kPoint;
  f.a = Eigen::Vector3d(0.1, -0.05, 0.02);
  ExpectMatchesBruteForce(f, {f.a}, 1e-12, "point");
}

TEST(FieldTest, PointLineMatchesBruteForce) {
  Feature f;
  f.shape = Feature::Shape::kSegment;
  f.a = Eigen::Vector3d(-0.1, 0.05, 0);
  f.b = Eigen::Vector3d(0.2, -0.1, 0.15);
  std::vector<Eigen::Vector3d> samples;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) samples.push_back(f.a + (f.b - f.a) * (double(i) / n));
  ExpectMatchesBruteForce(f, samples, (f.b - f.a).norm() / n, "line");
}

TEST(FieldTest, PointPathOfLinesAndArcsMatchesBruteForce) {
  Feature f;
  f.shape = Feature::Shape::kPath;
  PathPiece line;
  line.a = Eigen::Vector3d(-0.2, 0, 0);
  line.b = Eigen::Vector3d(0, 0, 0);
  // A 270 degree arc of radius 0.1 about (0, 0.1, 0) in a tilted plane.
  PathPiece arc;
  arc.arc = true;
  arc.center = Eigen::Vector3d(0, 0.1, 0);
  arc.x = Eigen::Vector3d(0, -1, 0);
  arc.y = Eigen::Vector3d(1, 0, 1).normalized();
  arc.radius = 0.1;
  arc.sweep = 1.5 * M_PI;
  f.pieces = {line, arc};
  std::vector<Eigen::Vector3d> samples;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {
    const double s = double(i) / n;
    samples.push_back(line.a + (line.b - line.a) * s);
    const double a = arc.sweep * s;
    samples.push_back(arc.center + arc.radius * (std::cos(a) * arc.x + std::sin(a) * arc.y));
  }
  ExpectMatchesBruteForce(f, samples, 0.2 / n + arc.sweep * arc.radius / n, "path");
}

TEST(FieldTest, PointSurfaceMatchesBruteForce) {
  Feature f;
  f.shape = Feature::Shape::kRectangle;
  f.a = Eigen::Vector3d(0.05, 0, -0.02);
  f.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 0).normalized()).toRotationMatrix();
  f.half = Eigen::Vector3d(0.1, 0.05, 0);
  std::vector<Eigen::Vector3d> samples;
  const int n = 300;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const Eigen::Vector3d local(-0.1 + 0.2 * i / n, -0.05 + 0.1 * j / n, 0);
      samples.push_back(f.a + f.rotation * local);
    }
  }
  ExpectMatchesBruteForce(f, samples, 0.2 / n, "surface");
}

std::vector<Eigen::Vector3d> BoxSurfaceSamples(const Feature& f, int n) {
  std::vector<Eigen::Vector3d> samples;
  const Eigen::Vector3d lo(-f.half.x(), -f.half.y(), -f.half.z());
  const Eigen::Vector3d hi(f.half.x(), f.half.y(), 0);
  for (int axis = 0; axis < 3; ++axis) {
    for (double side : {lo[axis], hi[axis]}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          Eigen::Vector3d local;
          local[axis] = side;
          local[u] = lo[u] + (hi[u] - lo[u]) * i / n;
          local[v] = lo[v] + (hi[v] - lo[v]) * j / n;
          samples.push_back(f.a + f.rotation * local);
        }
      }
    }
  }
  return samples;
}

TEST(FieldTest, ClosestSurfaceOfABoxMatchesBruteForceInsideAndOut) {
  Feature f;
  f.shape = Feature::Shape::kBox;
  f.a = Eigen::Vector3d(0, 0, 0.05);
  f.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  f.half = Eigen::Vector3d(0.15, 0.1, 0.2);  // top face 0.3 x 0.2, 0.2 deep
  const int n = 150;
  ExpectMatchesBruteForce(f, BoxSurfaceSamples(f, n), 0.3 / n, "box");
}

TEST(FieldTest, ClosestSurfaceSwitchesFacesWithoutAJump) {
  Feature f;
  f.shape = Feature::Shape::kBox;
  f.half = Eigen::Vector3d(0.1, 0.1, 0.1);
  // Round the box's top edge at x = 0.1 from above the top face to beside the
  // side face, 2 cm out: the closest point and the normal move continuously.
  Closest last = ClosestOn(f, Eigen::Vector3d(0.05, 0, 0.02));
  const int steps = 2000;
  for (int i = 1; i <= steps; ++i) {
    const double s = double(i) / steps;
    Eigen::Vector3d p;
    if (s < 0.25) {
      p = Eigen::Vector3d(0.05 + 0.2 * s, 0, 0.02);
    } else if (s < 0.75) {
      const double a = (s - 0.25) / 0.5 * M_PI / 2;
      p = Eigen::Vector3d(0.1 + 0.02 * std::sin(a), 0, 0.02 * std::cos(a));
    } else {
      p = Eigen::Vector3d(0.12, 0, -0.2 * (s - 0.75));
    }
    const Closest c = ClosestOn(f, p);
    EXPECT_LT((c.point - last.point).norm(), 1e-3) << s;
    EXPECT_LT((c.normal - last.normal).norm(), 0.01) << s;
    EXPECT_NEAR(c.distance, 0.02, 1e-9) << s;
    last = c;
  }
  EXPECT_TRUE(last.normal.isApprox(Eigen::Vector3d::UnitX(), 1e-9));
}

TEST(FieldTest, WeightAtKnownDistances) {
  EXPECT_DOUBLE_EQ(Weight(0, 1e4, 2), 1.0);
  EXPECT_DOUBLE_EQ(Weight(0.01, 1e4, 2), 0.5);  // 1/(1 + 1e4 * 1e-4)
  EXPECT_DOUBLE_EQ(Weight(0.1, 1e4, 2), 1.0 / 101);
  EXPECT_DOUBLE_EQ(Weight(0.01, 100, 1), 0.5);
  EXPECT_DOUBLE_EQ(Weight(0.02, 1e6, 3), 1.0 / 9);  // 1e6 * 8e-6 = 8
}

TEST(FieldTest, BlendOutIsSmoothFromOneToZero) {
  EXPECT_EQ(BlendOut(0.01, 0.04, 0.05), 1);
  EXPECT_EQ(BlendOut(0.05, 0.04, 0.05), 0);
  EXPECT_DOUBLE_EQ(BlendOut(0.045, 0.04, 0.05), 0.5);
  // C1: flat at both ends.
  EXPECT_NEAR(BlendOut(0.04 + 1e-7, 0.04, 0.05), 1, 1e-8);
  EXPECT_NEAR(BlendOut(0.05 - 1e-7, 0.04, 0.05), 0, 1e-8);
}

TEST(FieldTest, FaceAlignmentTurnsTheNearestFaceOntoTheSurfaceAndIsSmooth) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  // Tilted 0.2 rad about x: the clue turns it back (negative about x).
  const Eigen::Matrix3d tilted =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d tau = FaceAlignmentTorque(tilted, n);
  EXPECT_LT(tau.x(), 0);
  EXPECT_NEAR(tau.y(), 0, 1e-12);
  // Aligned (either face): no torque.
  EXPECT_LT(FaceAlignmentTorque(Eigen::Matrix3d::Identity(), n).norm(), 1e-12);
  const Eigen::Matrix3d side =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT(FaceAlignmentTorque(side, n).norm(), 1e-12);
  // Half way between two faces (45 degrees) it is zero, and continuous through.
  Eigen::Vector3d last = FaceAlignmentTorque(tilted, n);
  for (double a = 0.2; a < 1.4; a += 0.001) {
    const Eigen::Vector3d t =
        FaceAlignmentTorque(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(), n);
    EXPECT_LT((t - last).norm(), 0.01) << a;
    last = t;
  }
  EXPECT_LT(FaceAlignmentTorque(
                Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX()).toRotationMatrix(), n)
                .norm(),
            1e-12);
  const Eigen::Matrix3d aligned = AlignNearestAxis(tilted, n);
  EXPECT_TRUE(aligned.col(2).isApprox(n, 1e-12));
}

}  // namespace
}  // namespace jig::guidance
