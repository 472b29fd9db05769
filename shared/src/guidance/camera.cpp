#include <jig/core/text.h>
#include <jig/guidance/camera.h>

#include <cmath>
#include <stdexcept>

namespace jig::guidance {

CameraView::CameraView(const core::Pose& camera_in_world, double zoom) {
  if (!(std::isfinite(zoom) && zoom > 0)) {
    throw std::invalid_argument("zoom must be a number > 0 (got " + core::FormatNumber(zoom) + ")");
  }
  pose_ = camera_in_world;
  pose_.orientation.normalize();
  rotation_ = pose_.orientation.toRotationMatrix();
  zoom_ = zoom;
}

Eigen::Vector3d CameraView::MotionToWorld(const Eigen::Vector3d& d) const {
  return rotation_ * d / zoom_;
}
Eigen::Vector3d CameraView::MotionToDevice(const Eigen::Vector3d& w) const {
  return zoom_ * (rotation_.transpose() * w);
}
Eigen::Vector3d CameraView::RotationToWorld(const Eigen::Vector3d& d) const {
  return rotation_ * d;
}
Eigen::Vector3d CameraView::RotationToDevice(const Eigen::Vector3d& w) const {
  return rotation_.transpose() * w;
}
Eigen::Vector3d CameraView::ForceToDevice(const Eigen::Vector3d& w) const {
  return zoom_ * (rotation_.transpose() * w);
}
Eigen::Vector3d CameraView::ForceToWorld(const Eigen::Vector3d& d) const {
  return rotation_ * d / zoom_;
}
Eigen::Vector3d CameraView::TorqueToDevice(const Eigen::Vector3d& w) const {
  return rotation_.transpose() * w;
}

}  // namespace jig::guidance
