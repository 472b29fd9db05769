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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jig::collision
