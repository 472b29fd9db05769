#pragma once

#include <jig/core/pose.h>
#include <jig/robot/robot_model.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace octomap {
class OcTree;
}

namespace jig::collision {

/** An oriented box (world frame). */
struct OrientedBox {
  core::Pose pose;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< full extents (m)
};

/** What collided. */
struct Contact {
  std::string first;   ///< a link or attached object
  std::string second;  ///< a link, an attached object, or "world"
};

/** Collision checking of the robot (its links' primitives, plus boxes attached to
 * links such as a tool in the hand) against itself and against the voxel world,
 * with FCL. Self-collision skips the model's allowed pairs. Not thread-safe:
 * use one checker per thread. */
class CollisionChecker {
 public:
  explicit CollisionChecker(const robot::RobotModel& model);
  ~CollisionChecker();

  /** The voxel world (occupied cells collide); nullptr clears it. */
  void SetWorld(std::shared_ptr<const octomap::OcTree> world);

  /** Voxels inside these boxes are ignored (the object being grasped or turned). */
  void SetWorldExclusions(std::vector<OrientedBox> boxes);

  /** A box rigidly attached to `link` (pose in the link frame), checked as part of
   * the robot: against the world and every link except `link` and its neighbours. */
  void AttachBox(const std::string& name, int link, const core::Pose& in_link,
                 const Eigen::Vector3d& size);
  void ClearAttached();

  /** True if configuration q with the root link at `base` collides; `contact`
   * (optional) names the first pair found. */
  bool InCollision(const Eigen::VectorXd& q, const core::Pose& base,
                   Contact* contact = nullptr) const;

  /** An upper bound (m) on how far any point of the robot (its links' shapes and
   * the attached boxes) moves on the straight joint motion from `a` to `b`: the
   * sum over the joints of |b - a| times the farthest any shape beyond the joint
   * can be from it (arc length for revolute joints, travel for prismatic ones).
   * It holds for every configuration, so it needs no kinematics. */
  double SweepBound(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;

  /** Checks the straight joint motion from `a` to `b` (a itself is not checked) at
   * states close enough that no point of the robot moves more than `max_step` (m)
   * between two checked states (see SweepBound), so an obstacle at least
   * `max_step` thick cannot slip between them. True if one collides; `contact`
   * names the first pair found and `fraction` (optional) where, in (0, 1].
   * @throws std::invalid_argument if max_step is not > 0. */
  bool MotionInCollision(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const core::Pose& base,
                         double max_step, Contact* contact = nullptr,
                         double* fraction = nullptr) const;

  /** True once a world has been set (even an empty one); false after SetWorld(nullptr). */
  bool has_world() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jig::collision
