#include <fmt/format.h>
#include <jig/core/pose.h>
#include <jig/core/text.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace jig::core {
namespace {

constexpr double kMinQuaternionNorm = 1e-9;

void CheckFinite(const char* what, double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string("pose: ") + what + " is not a finite number (got " +
                                FormatNumber(value) + ")");
  }
}

[[noreturn]] void ThrowBadText(const std::string& text) {
  throw std::invalid_argument(
      "pose: expected \"x y z roll pitch yaw\" or \"x y z qw qx qy qz\", got \"" + text + "\"");
}

}  // namespace

Pose Pose::FromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw) {
  CheckFinite("x", x);
  CheckFinite("y", y);
  CheckFinite("z", z);
  CheckFinite("roll", roll);
  CheckFinite("pitch", pitch);
  CheckFinite("yaw", yaw);
  Pose pose;
  pose.position = Eigen::Vector3d(x, y, z);
  pose.orientation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  pose.orientation.normalize();
  return pose;
}

Pose Pose::FromQuaternion(const Eigen::Vector3d& position, double qw, double qx, double qy,
                          double qz) {
  CheckFinite("x", position.x());
  CheckFinite("y", position.y());
  CheckFinite("z", position.z());
  CheckFinite("qw", qw);
  CheckFinite("qx", qx);
  CheckFinite("qy", qy);
  CheckFinite("qz", qz);
  Eigen::Quaterniond q(qw, qx, qy, qz);
  const double norm = q.norm();
  if (!(norm >= kMinQuaternionNorm)) {
    throw std::invalid_argument("pose: quaternion (qw qx qy qz) = (" + FormatNumber(qw) + " " +
                                FormatNumber(qx) + " " + FormatNumber(qy) + " " + FormatNumber(qz) +
                                ") cannot be normalised (norm " + FormatNumber(norm) + " < 1e-09)");
  }
  // A quaternion that is already unit to rounding is kept bit for bit, so that the
  // 7-number form (ToExactString) reads back exactly; dividing by a norm of
  // 1 +- 1 ulp would change the last bits.
  if (std::abs(q.squaredNorm() - 1.0) > 4 * std::numeric_limits<double>::epsilon()) {
    q.normalize();
  }
  Pose pose;
  pose.position = position;
  pose.orientation = q;
  return pose;
}

Pose Pose::Parse(const std::string& text) {
  const std::vector<std::string> tokens = SplitWhitespace(text);
  if (tokens.size() != 6 && tokens.size() != 7) ThrowBadText(text);
  const bool rpy = tokens.size() == 6;
  double v[7];
  for (size_t i = 0; i < tokens.size(); ++i) {
    // Angles of the 6-number form may be written in degrees ("90deg").
    const bool allow_deg = rpy && i >= 3;
    if (!ParseNumberToken(tokens[i], allow_deg, &v[i])) ThrowBadText(text);
  }
  if (rpy) return FromXyzRpy(v[0], v[1], v[2], v[3], v[4], v[5]);
  return FromQuaternion(Eigen::Vector3d(v[0], v[1], v[2]), v[3], v[4], v[5], v[6]);
}

Eigen::Quaterniond Pose::RotationFromAxes(const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                                          const Eigen::Vector3d& z) {
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return Eigen::Quaterniond(r).normalized();
}

Eigen::Vector3d Pose::Rpy() const { return RpyOf(orientation.normalized().toRotationMatrix()); }

Eigen::Vector3d Pose::RpyOf(const Eigen::Matrix3d& r) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch), R(1,0)/R(0,0) = tan(yaw),
  // R(2,1)/R(2,2) = tan(roll).
  const double cos_pitch = std::hypot(r(0, 0), r(1, 0));
  const double pitch = std::atan2(-r(2, 0), cos_pitch);
  double roll = 0;
  double yaw = 0;
  if (cos_pitch > 1e-10) {
    roll = std::atan2(r(2, 1), r(2, 2));
    yaw = std::atan2(r(1, 0), r(0, 0));
  } else {
    // Gimbal lock: only roll -+ yaw is defined; put it all in yaw.
    roll = 0;
    yaw = std::atan2(-r(0, 1), r(1, 1));
  }
  return Eigen::Vector3d(roll, pitch, yaw);
}

std::string Pose::ToString() const {
  const Eigen::Vector3d rpy = Rpy();
  // Shortest digits that read back to the same doubles (%.17g would too, with
  // noise like 0.10000000000000001); + 0.0 turns -0 into 0.
  std::string out;
  for (double v : {position.x(), position.y(), position.z(), rpy.x(), rpy.y(), rpy.z()}) {
    if (!out.empty()) out += ' ';
    out += FormatNumber(v + 0.0);
  }
  return out;
}

std::string Pose::ToExactString() const {
  return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}", position.x(),
                     position.y(), position.z(), orientation.w(), orientation.x(), orientation.y(),
                     orientation.z());
}

std::string Pose::ToShortString() const {
  const Eigen::Vector3d rpy = Rpy();
  std::string out;
  for (double v : {position.x(), position.y(), position.z(), rpy.x(), rpy.y(), rpy.z()}) {
    // Rounding noise such as -1e-17 should not print as "-0.0000".
    if (std::abs(v) < 5e-5) v = 0;
    if (!out.empty()) out += ' ';
    out += FormatFixed(v, 4);
  }
  return out;
}

Eigen::Isometry3d Pose::ToIsometry() const {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = orientation.normalized().toRotationMatrix();
  iso.translation() = position;
  return iso;
}

Pose Pose::FromIsometry(const Eigen::Isometry3d& iso) {
  Pose pose;
  pose.position = iso.translation();
  // linear(), not rotation(): the latter is a polar decomposition (an SVD), and
  // the linear part of a rigid transform is already the rotation.
  pose.orientation = Eigen::Quaterniond(iso.linear()).normalized();
  return pose;
}

Pose Pose::operator*(const Pose& other) const {
  Pose result;
  result.position = position + orientation * other.position;
  // Renormalising keeps long chains of products from drifting off the unit sphere.
  result.orientation = (orientation * other.orientation).normalized();
  return result;
}

Pose Pose::Inverse() const {
  Pose result;
  result.orientation = orientation.conjugate().normalized();
  result.position = -(result.orientation * position);
  return result;
}

Eigen::Vector3d Pose::operator*(const Eigen::Vector3d& point) const {
  return position + orientation * point;
}

bool Pose::IsApprox(const Pose& other, double tolerance) const {
  return (position - other.position).norm() <= tolerance &&
         orientation.angularDistance(other.orientation) <= tolerance;
}

}  // namespace jig::core
