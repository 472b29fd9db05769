#pragma once

#include <jig/core/pose.h>
#include <jig/core/tsr.h>

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace jig::robot {

/** A collision primitive of a link, in the link frame. */
struct CollisionShape {
  enum class Type { kBox, kCylinder, kSphere };
  Type type = Type::kBox;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< full extents (m), kBox
  double radius = 0;                                   ///< m, kCylinder and kSphere
  double length = 0;                                   ///< m, kCylinder (along its z)
  core::Pose origin;                                   ///< shape frame in the link frame
};

struct Link {
  std::string name;
  std::vector<CollisionShape> collision;
  int parent_joint = -1;  ///< index into joints(); -1 for the root link
};

struct Joint {
  enum class Type { kRevolute, kContinuous, kPrismatic, kFixed };
  std::string name;
  Type type = Type::kFixed;
  int parent_link = -1;
  int child_link = -1;
  core::Pose origin;  ///< child joint frame in the parent link frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, in the joint frame
  double lower = 0, upper = 0;                      ///< rad or m (continuous: -inf, inf)
  double velocity = 0;                              ///< rad/s or m/s (URDF limit)
  double effort = 0;
  int variable = -1;  ///< index into the full configuration vector; -1 for fixed joints
};

/** A robot read from URDF: links, joints, limits and collision primitives, with
 * forward kinematics and Jacobians. Configuration vectors ("q") hold one value
 * per non-fixed joint, in the order of VariableNames(). Poses are expressed in
 * the robot's root link frame unless a base pose is given (then in the world).
 * Links are numbered depth-first from the root (link 0), children in document
 * order; joints and variables follow the same order, so a chain's variables are
 * contiguous and root-first (chimp.urdf: arm_joint_1..7, then the two fingers).
 * LinkPose(s) and Jacobian are the kinematics toolkit (<jig/robot/kinematics.h>)
 * for one call, on Eigen::Isometry3d like it. */
class RobotModel {
 public:
  /** @throws std::invalid_argument naming the file and the element for a missing
   *         file, malformed XML, an unknown link referenced by a joint, a mesh
   *         collision geometry (primitives only), or missing limits. */
  static RobotModel FromUrdfFile(const std::string& path);
  /** `source` names the text in error messages. */
  static RobotModel FromUrdfString(const std::string& xml, const std::string& source);

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  /** Index of a link; -1 if unknown. */
  int LinkIndex(const std::string& link) const;
  /** @throws std::invalid_argument "unknown link 'x' (robot 'y')". */
  int RequireLink(const std::string& link) const;
  /** Index of a joint; -1 if unknown. */
  int JointIndex(const std::string& joint) const;
  /** Variable of a non-fixed joint; -1 if the joint is unknown or fixed. */
  int VariableIndex(const std::string& joint) const;

  int num_variables() const { return static_cast<int>(variable_joints_.size()); }
  std::vector<std::string> VariableNames() const;
  /** Joint index of variable i. */
  int VariableJoint(int variable) const { return variable_joints_[variable]; }
  Eigen::VectorXd LowerLimits() const;
  Eigen::VectorXd UpperLimits() const;
  Eigen::VectorXd VelocityLimits() const;
  /** Clamps `q` into the joint limits. */
  Eigen::VectorXd Clamp(const Eigen::VectorXd& q) const;
  bool WithinLimits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;

  /** Every link's pose for configuration `q` (size num_variables()), in the frame of
   * `base` (the root link's pose in the world). */
  std::vector<Eigen::Isometry3d> LinkPoses(
      const Eigen::VectorXd& q,
      const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity()) const;
  Eigen::Isometry3d LinkPose(const Eigen::VectorXd& q, int link,
                             const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity()) const;

  /** The 6 x num_variables() geometric Jacobian of the point `link` origin (rows:
   * linear velocity, then angular velocity, world frame) w.r.t. q. Columns of
   * variables not on the root-to-link chain are zero. */
  Eigen::Matrix<double, 6, Eigen::Dynamic> Jacobian(
      const Eigen::VectorXd& q, int link,
      const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity()) const;

  /** Variables that move `link` (root-to-link chain), in order from the root. */
  std::vector<int> ChainVariables(int link) const;

  /** Pairs of links whose collision must not be checked: adjacent links (joined by
   * one joint, also across fixed joints) and pairs listed in the URDF as
   * <disable_collisions link1= link2=/> (an extension element). */
  const std::vector<std::pair<int, int>>& AllowedCollisionPairs() const { return allowed_; }

 private:
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> variable_joints_;
  std::vector<std::pair<int, int>> allowed_;
};

/** Options of inverse kinematics into a TSR. */
struct IkOptions {
  int restarts = 20;         ///< random restarts after the seed
  int max_iterations = 200;  ///< per attempt
  double tolerance = 1e-4;   ///< m and rad (TSR displacement)
  double damping = 1e-3;     ///< damped least squares lambda
  /** Variables IK may move (e.g. the arm); empty = the tip's whole chain. */
  std::vector<int> variables;
};

struct IkResult {
  enum class Status { kSolved, kUnreachable };
  Status status = Status::kUnreachable;
  Eigen::VectorXd q;    ///< full configuration (seed values for variables not moved)
  std::string reason;   ///< for kUnreachable: best residual and why
  double residual = 0;  ///< norm of the TSR displacement of the best attempt
  int attempts = 0;
};

/** Finds q such that the pose of `tip` (with the TSR's own end-effector offset)
 * lies in `region` (a TSR in the world), within joint limits, starting from
 * `seed` and then from random configurations drawn with `rng`. The TSR's free
 * coordinates are chosen by the solver (nearest point of the region).
 * `accept` may reject solutions (e.g. in collision), which counts as a failed attempt. */
IkResult SolveIk(const RobotModel& model, const core::Tsr& region, int tip,
                 const Eigen::VectorXd& seed, const Eigen::Isometry3d& base, std::mt19937& rng,
                 const IkOptions& options = {},
                 const std::function<bool(const Eigen::VectorXd&)>& accept = {});

}  // namespace jig::robot
