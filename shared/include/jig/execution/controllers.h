#pragma once

#include <jig/execution/robot_interface.h>
#include <jig/plan/plan_result.h>
#include <jig/robot/kinematics.h>
#include <jig/robot/robot_model.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace jig::execution {

/** A segment's joint trajectory sampled by time: linear interpolation between
 * waypoints, the velocity of the interval (zero before the start and after
 * the end), clamped into the joint limits. */
class TrajectorySampler {
 public:
  /** @throws std::invalid_argument for a segment without waypoints, or times and
   *         waypoints of different sizes. */
  TrajectorySampler(const robot::RobotModel& model, const plan::Segment& segment);
  void Sample(double t, Eigen::VectorXd* q, Eigen::VectorXd* qd) const;
  double duration() const { return segment_.duration(); }
  const plan::Segment& segment() const { return segment_; }

 private:
  plan::Segment segment_;
  Eigen::VectorXd lower_, upper_;
  mutable std::size_t hint_ = 0;
};

/** Joint-space PD with velocity feed-forward, per arm joint:
 *   tau = kp (q_d - q) + kd (qd_d - qd). */
struct JointGains {
  /** N m/rad, root first (chimp's 7 arm joints; shorter vectors repeat the last). */
  std::vector<double> kp = {20000, 20000, 10000, 10000, 5000, 2000, 2000};
  std::vector<double> kd = {220, 220, 110, 110, 50, 18, 18};  ///< N m s/rad
};

/** Cartesian impedance at the tcp:
 *   F = K_t (p_d - p) + D_t (v_d - v),  M = K_r e_R + D_r (w_d - w)
 *   K_t = k_free t t^T + k_compliant (I - t t^T)
 * with t the direction the planned tcp moves (the turn tangent, the line of an
 * Axis or Vector), and likewise for rotations about the planned angular velocity;
 *   tau = J^T [F; M] + (I - J^T J^+^T) (k_posture (q_d - q) - d_posture qd) - d_joint qd. */
struct ImpedanceGains {
  double k_free = 4000;        ///< N/m along the planned motion
  double d_free = 80;          ///< N s/m
  double k_compliant = 150;    ///< N/m across it (the overconstrained directions)
  double d_compliant = 25;     ///< N s/m
  double k_rot_free = 100;     ///< N m/rad about the planned angular velocity
  double k_rot_compliant = 3;  ///< N m/rad about the other axes
  double d_rot = 1.0;          ///< N m s/rad
  double k_posture = 30;       ///< N m/rad, joint posture in the null space
  double d_posture = 3;        ///< N m s/rad
  double d_joint = 2;          ///< N m s/rad on every joint
};

/** Limits the supervisor checks every cycle. */
struct SafetyLimits {
  double max_force = 300;       ///< N at the wrist; above it the robot stops
  double max_torque = 40;       ///< N m at the wrist
  double velocity_scale = 1.0;  ///< of the URDF velocity limits a segment may use
};

/** "" when `segment` stays within the joint and velocity limits; else the reason,
 * e.g. "segment 3 moves arm_joint_4 at 1.90 rad/s (limit 1.31 rad/s)". */
std::string CheckSegmentLimits(const robot::RobotModel& model, const plan::Segment& segment,
                               const std::vector<int>& variables, const SafetyLimits& limits);

/** "" when the measured wrench is within limits; else
 * "wrench limit: 412 N / 3.1 N m at the wrist (limits 300 N / 40 N m)". */
std::string CheckWrench(const Wrench& wrench, const SafetyLimits& limits);

/** Computes joint torques (full configuration size; zero for non-arm variables). */
class Controller {
 public:
  virtual ~Controller() = default;
  /** `frozen`: hold the reference of time t still (zero reference velocity), for pauses. */
  virtual Eigen::VectorXd Compute(const RobotState& state, double t, bool frozen = false) = 0;
  /** The segment is over: past its end and settled (or out of settle time). */
  virtual bool Done(const RobotState& state, double t) const = 0;
  virtual const char* name() const = 0;
};

class JointTrackingController final : public Controller {
 public:
  /** `segment` may be a single waypoint (hold). */
  JointTrackingController(const robot::RobotModel& model, const std::vector<int>& arm,
                          const plan::Segment& segment, JointGains gains = {});
  Eigen::VectorXd Compute(const RobotState& state, double t, bool frozen = false) override;
  bool Done(const RobotState& state, double t) const override;
  const char* name() const override { return "joint"; }
  /** The PD law towards (q_d, qd_d), for other modes (hold, teleoperation). */
  Eigen::VectorXd Torque(const RobotState& state, const Eigen::VectorXd& q_d,
                         const Eigen::VectorXd& qd_d) const;

 private:
  const robot::RobotModel& model_;
  std::vector<int> arm_;
  TrajectorySampler sampler_;
  Eigen::VectorXd kp_, kd_;
};

class WorkspaceForceController final : public Controller {
 public:
  /** @throws std::invalid_argument if `tip_link` is unknown. */
  WorkspaceForceController(const robot::RobotModel& model, const std::vector<int>& arm,
                           const plan::Segment& segment, const std::string& tip_link,
                           ImpedanceGains gains = {});
  Eigen::VectorXd Compute(const RobotState& state, double t, bool frozen = false) override;
  bool Done(const RobotState& state, double t) const override;
  const char* name() const override { return "workspace_force"; }

 private:
  const robot::RobotModel& model_;
  std::vector<int> arm_;
  TrajectorySampler sampler_;
  int tip_;
  robot::KinematicChain chain_;  // root to tip, Jacobian columns of the arm
  ImpedanceGains gains_;
  Eigen::Vector3d free_ = Eigen::Vector3d::Zero();      // last planned motion direction
  Eigen::Vector3d free_rot_ = Eigen::Vector3d::Zero();  // last planned rotation axis
};

/** Seconds a segment's controller may take past its end to settle. */
constexpr double kSettleTime = 0.3;

}  // namespace jig::execution
