#pragma once

#include <jig/robot/robot_model.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace jig::execution {

/** The simulator's contact model: a penalty (spring-damper) model on contact
 * points that FCL finds between primitive shapes.
 *
 * For every contact point with penetration depth d >= 0 and unit normal n, and
 * the relative velocity v of the two bodies at the point:
 *
 *   normal force      f_n = max(0, stiffness d - damping (v . n))
 *   tangential force  f_t = -tangential_stiffness s - tangential_damping v_t,
 *                     |f_t| <= friction f_n (Coulomb; beyond it the contact slips)
 *
 * where s is the tangential displacement of the point since the two bodies came
 * into contact (or last slipped): static friction holds a body on a slope without
 * creeping. A contact with the robot (its gripper or a held body) has no such
 * memory: its friction is viscous up to the Coulomb limit. */
struct ContactOptions {
  bool enabled = true;
  double stiffness = 20000;             ///< N/m per contact point
  double damping = 100;                 ///< N s/m per contact point, along the normal
  double friction = 0.6;                ///< Coulomb coefficient (wood on wood, wood on concrete)
  double tangential_stiffness = 20000;  ///< N/m per contact point (static friction)
  double tangential_damping = 100;      ///< N s/m per contact point
  int max_points = 4;                   ///< contact points per pair of shapes
  /** The robot's links that touch task objects (their URDF collision shapes): the
   * gripper's palm. Not the fingers: the grasp closes them to a fixed width
   * (SimulatorOptions::grasp_distance, TaskObject::grip_half_width), not onto the
   * object's faces, so as shapes they would hold up what they have let go of. */
  std::vector<std::string> robot_links = {"gripper_base"};
  /** The robot's links that push door leaves only (their URDF collision shapes): the
   * mobile base, driven as commanded whatever pushes back (its drives are far
   * stronger than a door), so the contact's reaction does not act on the robot.
   * A person walking through a door holds it open with the body the same way. */
  std::vector<std::string> base_links = {"base_link"};
};

/** One point where two shapes overlap. */
struct ContactPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< world
  Eigen::Vector3d normal =
      Eigen::Vector3d::UnitZ();  ///< unit, world, from the first shape to the second
  double depth = 0;              ///< m, >= 0
};

/** The contact points (at most `max_points`) of shape `a` at world pose `a_pose`
 * (the shape's own frame: its origin is already applied) and shape `b`, with
 * FCL. Box against box gives up to four points of the overlap's face (FCL's
 * box-box), other pairs one. Empty when the shapes are apart. */
std::vector<ContactPoint> ShapeContacts(const robot::CollisionShape& a,
                                        const Eigen::Isometry3d& a_pose,
                                        const robot::CollisionShape& b,
                                        const Eigen::Isometry3d& b_pose, int max_points);

/** A box shape of full extents `size`. */
robot::CollisionShape BoxShape(const Eigen::Vector3d& size);

/** The radius of the smallest sphere about the shape's origin that holds it. */
double BoundingRadius(const robot::CollisionShape& shape);

}  // namespace jig::execution
