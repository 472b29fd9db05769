#pragma once

#include <jig/robot/robot_model.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

/** The kinematics toolkit of jig: every rigid-transform computation on a robot
 * (forward kinematics, geometric Jacobians, pose errors, damped least-squares
 * steps) goes through here, on Eigen::Isometry3d. core::Pose is the value the
 * rest of jig shows and sends; convert with core::Pose::ToIsometry/FromIsometry. */
namespace jig::robot {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/** The rotation vector (axis times angle, angle in [0, pi]) of `rotation`. */
Eigen::Vector3d RotationVector(const Eigen::Quaterniond& rotation);
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& rotation);

/** The rotation error from `from` to `to`: the rotation vector of to * from^-1,
 * in the frame both are expressed in (the world). Rotating `from` by it about
 * the world axes gives `to`. */
Eigen::Vector3d RotationError(const Eigen::Quaterniond& to, const Eigen::Quaterniond& from);
Eigen::Vector3d RotationError(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from);

/** `transform` turned by the rotation vector `rotation` about the world axes
 * (its translation kept), its rotation re-orthonormalised. */
Eigen::Isometry3d RotatedBy(const Eigen::Vector3d& rotation, const Eigen::Isometry3d& transform);

/** The 6-D pose error (target - current): the translation, then RotationError,
 * both in the world frame. */
Vector6d PoseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current);

/** The child link frame of `joint` in its parent link's frame at joint value `value`
 * (rad or m; ignored for fixed joints). */
Eigen::Isometry3d JointTransform(const Joint& joint, double value);

/** The joints from the root to `link`, root first (the parent-chain walk).
 * @throws std::invalid_argument if `link` is out of range. */
std::vector<int> ChainJoints(const RobotModel& model, int link);

/** Every link's pose for configuration `q` (size num_variables()), with the root
 * link at `base`.
 * @throws std::invalid_argument if `q` has the wrong size. */
std::vector<Eigen::Isometry3d> ForwardKinematics(const RobotModel& model, const Eigen::VectorXd& q,
                                                 const Eigen::Isometry3d& base);

/** The root-to-tip chain of one link, flattened for repeated forward kinematics
 * and geometric Jacobians (fixed joints folded into the next moving joint). */
class KinematicChain {
 public:
  /** `columns`: the variables whose Jacobian columns Evaluate fills, in that
   * order (variables not on the chain give zero columns); empty: the chain's own
   * variables, root first.
   * @throws std::invalid_argument if `tip` or a column is out of range. */
  KinematicChain(const RobotModel& model, int tip, const std::vector<int>& columns = {});

  int tip() const { return tip_; }
  /** The variables of the Jacobian's columns. */
  const std::vector<int>& columns() const { return columns_; }

  /** The tip's pose for the full configuration `q`, with the root link at `base`. */
  Eigen::Isometry3d TipPose(const Eigen::VectorXd& q, const Eigen::Isometry3d& base) const;

  /** The tip's pose, and in `jacobian` (sized 6 x columns().size() by the caller)
   * the geometric Jacobian of the tip's origin: rows linear velocity, then
   * angular velocity, world frame. */
  Eigen::Isometry3d Evaluate(const Eigen::VectorXd& q, const Eigen::Isometry3d& base,
                             Eigen::Ref<Matrix6Xd> jacobian) const;

 private:
  struct Element {
    Eigen::Isometry3d origin;  // the joint frame in the previous element's moved frame
    Eigen::Vector3d axis;      // in the joint frame
    int variable = -1;
    int column = -1;
    bool prismatic = false;
  };
  template <typename Visit>
  Eigen::Isometry3d Walk(const Eigen::VectorXd& q, const Eigen::Isometry3d& base,
                         const Visit& visit) const;

  int tip_ = 0;
  int num_variables_ = 0;
  std::vector<int> columns_;
  std::vector<Element> elements_;
  Eigen::Isometry3d tail_ = Eigen::Isometry3d::Identity();
};

/** The damped least-squares step dq = J^T (J J^T + damping I)^-1 e: the joint
 * motion that best achieves the task-space motion `e`, its size held down near
 * singularities. */
template <typename Derived>
Eigen::Matrix<double, Derived::ColsAtCompileTime, 1, 0, Derived::MaxColsAtCompileTime, 1>
DampedLeastSquaresStep(const Eigen::MatrixBase<Derived>& jacobian, const Vector6d& e,
                       double damping) {
  Eigen::Matrix<double, 6, 6> a = jacobian * jacobian.transpose();
  a.diagonal().array() += damping;
  return jacobian.transpose() * a.ldlt().solve(e);
}

/** `v` less its damped projection on the row space of `jacobian`: a joint motion
 * that moves the tip (to first order) as little as the damping allows,
 * v - J^T (J J^T + damping I)^-1 J v. */
template <typename Derived>
Eigen::Matrix<double, Derived::ColsAtCompileTime, 1, 0, Derived::MaxColsAtCompileTime, 1>
NullSpaceStep(const Eigen::MatrixBase<Derived>& jacobian, const Eigen::VectorXd& v,
              double damping) {
  return v - DampedLeastSquaresStep(jacobian, jacobian * v, damping);
}

}  // namespace jig::robot
