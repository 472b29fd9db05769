#include <jig/core/tsr.h>

#include <algorithm>
#include <cmath>

namespace jig::core {
namespace {

constexpr double kTwoPi = 2 * M_PI;

// Wraps to (-pi, pi].
double WrapAngle(double angle) {
  double wrapped = std::remainder(angle, kTwoPi);  // in [-pi, pi]
  if (wrapped <= -M_PI) wrapped += kTwoPi;
  return wrapped;
}

}  // namespace

Tsr Tsr::InFrame(const Pose& frame) const {
  Tsr result = *this;
  result.origin = frame * origin;
  return result;
}

Eigen::Matrix<double, 6, 1> Tsr::Coordinates(const Pose& ee) const {
  const Pose w = origin.Inverse() * ee * offset.Inverse();
  Eigen::Matrix<double, 6, 1> coordinates;
  coordinates.head<3>() = w.position;
  coordinates.tail<3>() = w.Rpy();
  return coordinates;
}

Eigen::Matrix<double, 6, 1> Tsr::Displacement(const Pose& ee) const {
  const Eigen::Matrix<double, 6, 1> c = Coordinates(ee);
  Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 0; i < 3; ++i) {
    if (c[i] < bounds(i, 0)) d[i] = c[i] - bounds(i, 0);
    if (c[i] > bounds(i, 1)) d[i] = c[i] - bounds(i, 1);
  }
  for (int i = 3; i < 6; ++i) {
    const double width = bounds(i, 1) - bounds(i, 0);
    // A full turn (or more) leaves the angle free.
    if (width >= kTwoPi) continue;
    // The angle's signed distance from the middle of the interval, the short way round.
    const double middle = 0.5 * (bounds(i, 0) + bounds(i, 1));
    const double half = 0.5 * width;
    const double from_middle = WrapAngle(c[i] - middle);
    if (from_middle > half) d[i] = from_middle - half;
    if (from_middle < -half) d[i] = from_middle + half;
  }
  return d;
}

bool Tsr::Contains(const Pose& ee, double tolerance) const {
  return Displacement(ee).cwiseAbs().maxCoeff() <= tolerance;
}

Pose Tsr::PoseAt(const Eigen::Matrix<double, 6, 1>& w) const {
  Eigen::Matrix<double, 6, 1> clamped;
  for (int i = 0; i < 6; ++i) {
    // Not std::clamp: reversed bounds (an empty region) must not be undefined behaviour.
    clamped[i] = std::min(std::max(w[i], bounds(i, 0)), bounds(i, 1));
  }
  return origin *
         Pose::FromXyzRpy(clamped[0], clamped[1], clamped[2], clamped[3], clamped[4], clamped[5]) *
         offset;
}

}  // namespace jig::core
