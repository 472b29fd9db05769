#pragma once

#include <Eigen/Geometry>
#include <string>

namespace jig::core {

/** A rigid transform: a position (metres) and a unit quaternion orientation.
 *
 * Written and read as `x y z roll pitch yaw` (metres, radians; roll about x,
 * then pitch about y, then yaw about z, i.e. R = Rz(yaw) Ry(pitch) Rx(roll)),
 * or as `x y z qw qx qy qz`. Every constructor that takes numbers refuses
 * non-finite values. */
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  static Pose Identity() { return Pose{}; }

  /** @throws std::invalid_argument naming the bad value if any is NaN or inf. */
  static Pose FromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw);

  /** Normalises the quaternion.
   * @throws std::invalid_argument if any value is non-finite or the quaternion
   *         norm is below 1e-9 (cannot be normalised). */
  static Pose FromQuaternion(const Eigen::Vector3d& position, double qw, double qx, double qy,
                             double qz);

  /** Parses `x y z roll pitch yaw` (6 numbers) or `x y z qw qx qy qz` (7 numbers).
   * @throws std::invalid_argument quoting the text if it is neither. */
  static Pose Parse(const std::string& text);

  /** The rotation whose columns are `x`, `y`, `z` (a frame's axes in its parent's),
   * normalised. @pre the axes are orthonormal and right-handed. */
  static Eigen::Quaterniond RotationFromAxes(const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                                             const Eigen::Vector3d& z);
  /** Roll, pitch, yaw in radians (see the class comment for the convention). */
  Eigen::Vector3d Rpy() const;
  /** Roll, pitch, yaw of a rotation matrix; at gimbal lock (pitch = +-pi/2) the
   * whole turn about z is put in yaw. */
  static Eigen::Vector3d RpyOf(const Eigen::Matrix3d& rotation);

  /** `x y z roll pitch yaw` with enough digits to read back the same doubles. */
  std::string ToString() const;

  /** `x y z qw qx qy qz` with 17 significant digits: Parse reads back exactly
   * the same doubles (the RPY form can differ in the last bits of the
   * quaternion once converted back). */
  std::string ToExactString() const;

  /** Short human form, 4 decimals. */
  std::string ToShortString() const;

  /** The one conversion to the rigid-transform type of jig's kinematics. */
  Eigen::Isometry3d ToIsometry() const;
  /** @pre `iso` is a rigid transform (its linear part a rotation). */
  static Pose FromIsometry(const Eigen::Isometry3d& iso);

  /** this * other: `other` expressed in this pose's frame, returned in the parent frame. */
  Pose operator*(const Pose& other) const;
  Pose Inverse() const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const;

  bool IsApprox(const Pose& other, double tolerance = 1e-9) const;
};

}  // namespace jig::core
