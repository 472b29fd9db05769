#pragma once

#include <jig/core/pose.h>

#include <Eigen/Core>
#include <memory>

namespace jig::execution {

/** A wrench in the world frame: force (N) and torque (N m). */
struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

/** What the executor reads from the robot each control cycle. */
struct RobotState {
  double time = 0;     ///< s since the robot started
  Eigen::VectorXd q;   ///< full configuration (arm and fingers)
  Eigen::VectorXd qd;  ///< rad/s (m/s for fingers)
  core::Pose base;     ///< base link in the world
  core::Pose tcp;      ///< tip link in the world
  /** Wrench the environment exerts on the tcp (wrist force/torque sensor). */
  Wrench wrist;
  bool gripper_closed = false;  ///< last gripper command
  bool holding = false;         ///< the gripper holds an object
  bool brakes = false;          ///< brakes engaged (emergency stop)
};

/** The robot as the executor drives it: a simulator here, a real driver later.
 * One call of Step() is one control cycle (1 ms). */
class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  virtual RobotState ReadState() const = 0;
  /** Joint torques for the full configuration vector (finger entries ignored). */
  virtual void SendTorques(const Eigen::VectorXd& tau) = 0;
  virtual void SetGripper(bool closed) = 0;
  /** Base velocity: vx, vy (m/s, base frame), yaw rate (rad/s). */
  virtual void SetBaseVelocity(const Eigen::Vector3d& velocity) = 0;
  /** Brakes lock every joint and the base at once (emergency stop). */
  virtual void SetBrakes(bool engaged) = 0;
  /** Ends the cycle: a simulator integrates one step; a driver waits for the next. */
  virtual void Step() = 0;
  /** A full copy (a simulator's, with its world); nullptr if this robot cannot be copied
   * (a real one). */
  virtual std::unique_ptr<RobotInterface> Clone() const { return nullptr; }
  /** A model of the robot alone, at its sensed state (joints, base, gripper), with nothing
   * of the world's objects: what previews run on, as operators know no more than that,
   * their fixtures and the world map. nullptr if there is none. */
  virtual std::unique_ptr<RobotInterface> CloneRobotOnly() const { return nullptr; }
};

}  // namespace jig::execution
