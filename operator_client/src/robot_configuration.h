// The robot model's configuration in a robot state sample, joint by joint by name.
#pragma once

#include <jig/dds/executor_types.h>
#include <jig/robot/robot_model.h>

#include <Eigen/Core>
#include <optional>

namespace jig::client {

// Joints the sample does not name keep the model's clamped zero. Nothing without a valid
// sample, or while the joint names (the robot description) have not arrived.
inline std::optional<Eigen::VectorXd> ConfigurationOf(const dds::RobotStateView& r,
                                                      const robot::RobotModel& model) {
  if (!r.valid || (r.joint_names.empty() && r.q.size() > 0)) return std::nullopt;
  Eigen::VectorXd q = model.Clamp(Eigen::VectorXd::Zero(model.num_variables()));
  for (std::size_t i = 0; i < r.joint_names.size() && static_cast<Eigen::Index>(i) < r.q.size();
       ++i) {
    const int v = model.VariableIndex(r.joint_names[i]);
    if (v >= 0) q[v] = r.q[static_cast<Eigen::Index>(i)];
  }
  return q;
}

}  // namespace jig::client
