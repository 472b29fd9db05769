#pragma once

#include <jig/robot/robot_model.h>
#include <support/chimp.h>

#include <Eigen/Geometry>
#include <string>

namespace jig::robot::test {

using jig::test::Chimp;
using jig::test::ChimpPath;

// Rotation angle between two orientations (rad).
inline double AngleBetween(const core::Pose& a, const core::Pose& b) {
  return a.orientation.angularDistance(b.orientation);
}

// A configuration with the arm drawn uniformly within limits and the rest at `fill`.
template <typename Rng>
Eigen::VectorXd RandomArm(const RobotModel& model, Rng& rng, double fill = 0.0) {
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.num_variables(), fill);
  const Eigen::VectorXd lo = model.LowerLimits(), hi = model.UpperLimits();
  for (int i = 1; i <= 7; ++i) {
    const int v = model.VariableIndex("arm_joint_" + std::to_string(i));
    q[v] = std::uniform_real_distribution<double>(lo[v], hi[v])(rng);
  }
  return q;
}

}  // namespace jig::robot::test
