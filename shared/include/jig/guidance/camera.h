#pragma once

#include <jig/core/pose.h>

#include <Eigen/Geometry>

namespace jig::guidance {

/** The view the operator works through (Sayers & Paul, section 4): the hand's
 * motion is mapped through it so that "left" on the device is left on the screen,
 * and motion and clue forces scale with the zoom.
 *
 * Device and screen frame: x to the right of the screen, y up, z out of the
 * screen towards the operator. The camera's pose in the world has the same axes
 * (it looks along its -z). At zoom Z, a device motion of 1 cm moves the tool 1/Z
 * cm in the world, and a clue force F in the world is felt as Z F. */
class CameraView {
 public:
  /** Looking straight down on the world (screen x = world x, y = world y), zoom 1. */
  CameraView() = default;
  /** @throws std::invalid_argument "zoom must be a number > 0 (got Z)"; unchanged then. */
  CameraView(const core::Pose& camera_in_world, double zoom);

  const core::Pose& pose() const { return pose_; }
  double zoom() const { return zoom_; }

  /** A device translation (m) as a world translation (m). */
  Eigen::Vector3d MotionToWorld(const Eigen::Vector3d& device) const;
  /** A world translation as the device translation that makes it. */
  Eigen::Vector3d MotionToDevice(const Eigen::Vector3d& world) const;
  /** A device rotation vector (rad) as a world rotation vector (rotations do not scale). */
  Eigen::Vector3d RotationToWorld(const Eigen::Vector3d& device) const;
  Eigen::Vector3d RotationToDevice(const Eigen::Vector3d& world) const;
  /** A world clue force (N) as the device renders it: rotated into the screen, times the zoom. */
  Eigen::Vector3d ForceToDevice(const Eigen::Vector3d& world) const;
  Eigen::Vector3d ForceToWorld(const Eigen::Vector3d& device) const;
  /** A world torque (N m) in the device frame (rotated; not scaled). */
  Eigen::Vector3d TorqueToDevice(const Eigen::Vector3d& world) const;

 private:
  core::Pose pose_;
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  double zoom_ = 1;
};

}  // namespace jig::guidance
