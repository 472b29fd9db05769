#pragma once

#include <jig/core/pose.h>

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace jig::dds {

/** The robot's state as the executor publishes it (topic jig/robot_state): what the
 * robot senses (joints, wrench, gripper, base odometry), nothing of the objects around it. */
struct RobotStateView {
  bool valid = false;  ///< false until a state arrived
  std::string robot;
  std::int64_t stamp_ns = 0;  ///< wall clock when published
  double sim_time_s = 0;
  /** JointNamesId of the joint order of q and qd (the wire carries this, not the names). */
  std::uint32_t joint_names_id = 0;
  /** The names of q's entries, from the robot description (ExecutorClient fills them in);
   * empty until a description with this joint_names_id arrived. */
  std::vector<std::string> joint_names;
  Eigen::VectorXd q, qd;
  double base_x = 0, base_y = 0, base_yaw = 0;
  core::Pose tcp;
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
  double gripper_opening = 0;
  std::string grasped;
  std::string mode;
  core::Pose base() const;
};

/** The robot's joints, published once (topic jig/robot_description): the names of the
 * robot state's positions and velocities, in order. */
struct RobotDescriptionView {
  bool valid = false;  ///< false until one arrived
  std::string robot;
  std::uint32_t joint_names_id = 0;  ///< JointNamesId(joint_names)
  std::vector<std::string> joint_names;
};

/** One executor event (mode change, segment start/end, stop with its reason). */
struct ExecutorEventView {
  std::uint64_t index = 0;  ///< 0-based, in the order the executor recorded them
  std::int64_t stamp_ns = 0;
  double sim_time_s = 0;
  std::string type, segment, detail;  ///< detail is for people
  // type "command" only: the command as it arrived, and the link delay.
  std::string command, operator_name, plan_id;
  int step = -1;        ///< 0-based; -1: every step / none
  double delay_ms = 0;  ///< ms from sending to arrival (wall clocks)
};

/** The executor's status (topic jig/executor_status). */
struct ExecutorStatusView {
  bool valid = false;
  std::string robot;
  std::int64_t stamp_ns = 0;
  std::string mode, state, current_segment, last_stop_reason;
  std::vector<std::string> queue;
  std::uint64_t event_count = 0;
  /** The last events, ending with index event_count - 1. */
  std::vector<ExecutorEventView> recent_events;
};

/** An operator's command to the executor (topic jig/executor_commands). */
struct ExecutorCommand {
  std::string id;  ///< unique per command: operator-clock-sequence
  std::string operator_name;
  std::string command;  ///< execute, step, pause, resume, abort, clear, estop, release, teleop, ...
  std::string plan_id;
  int step = -1;               ///< -1: every step of the plan
  std::vector<double> values;  ///< teleop: dx dy dz [droll dpitch dyaw]; drive: dx dy dyaw; gripper
  std::int64_t stamp_ns = 0;   ///< the operator's wall clock when sent
};

}  // namespace jig::dds
