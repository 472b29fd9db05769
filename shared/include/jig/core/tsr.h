#pragma once

#include <jig/core/pose.h>

#include <Eigen/Core>

namespace jig::core {

/** A Task Space Region (Berenson et al.): the set of end-effector poses
 *   T_ee = T_origin * T_w * T_offset,  with T_w = (x y z roll pitch yaw)
 * inside `bounds` (row i = [min, max] of coordinate i; metres, radians).
 *
 * `origin` is the region frame relative to the frame the TSR is expressed in
 * (a fixture's frame, or the world once resolved); `offset` is the
 * end-effector frame relative to the region's sampled frame. */
struct Tsr {
  Pose origin;
  Pose offset;
  Eigen::Matrix<double, 6, 2> bounds = Eigen::Matrix<double, 6, 2>::Zero();

  /** The region expressed in `frame`'s parent: origin becomes frame * origin. */
  Tsr InFrame(const Pose& frame) const;

  /** Coordinates (x y z roll pitch yaw) of `ee` in the region frame,
   * after removing `offset`. */
  Eigen::Matrix<double, 6, 1> Coordinates(const Pose& ee) const;

  /** Distance of `ee` from the region: per coordinate, how far outside the bounds
   * (zero inside); angles are wrapped. */
  Eigen::Matrix<double, 6, 1> Displacement(const Pose& ee) const;

  /** True when every coordinate of Displacement(ee) is within `tolerance`. */
  bool Contains(const Pose& ee, double tolerance = 1e-6) const;

  /** A pose of the region: coordinates `w` (clamped to the bounds). */
  Pose PoseAt(const Eigen::Matrix<double, 6, 1>& w) const;
};

}  // namespace jig::core
