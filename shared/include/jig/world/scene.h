#pragma once

#include <jig/core/param.h>
#include <jig/core/pose.h>

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace octomap {
class OcTree;
}

namespace jig::world {

/** One object of a scene file. Static geometry (box, cylinder, wall) and the DRC
 * task objects (valve, door, debris, drill) whose geometry the voxel world holds
 * and whose joints the simulator (a later component) models. */
struct SceneObject {
  std::string type;  ///< box | cylinder | sphere | valve | door | debris | drill | ...
  std::string name;
  core::Pose pose;  ///< in the world
  /** Type-specific parameters, typed and validated, defaults filled in (angles in
   * radians, lengths in m). An optional parameter without a default is absent. */
  core::ParamMap params;
  int line = 0;  ///< line of the scene file it was read from

  bool Has(const std::string& key) const { return params.count(key) > 0; }
  /** The typed value of parameter `key`.
   * @throws std::invalid_argument "TYPE 'NAME': no number parameter 'KEY'" when it
   *         is absent or of another type. */
  double Number(const std::string& key) const;
  const std::vector<double>& Numbers(const std::string& key) const;
  const Eigen::Vector3d& Vector(const std::string& key) const;
  const core::Points& PointList(const std::string& key) const;
  const std::string& Text(const std::string& key) const;
};

/** A scene read from a text file, one object a line: `TYPE NAME key=value ...`,
 * values with spaces double-quoted, `#` starts a comment, blank lines ignored.
 *   `resolution 0.02`
 *   `box table pose="1 0 0.4 0 0 0" size="0.8 1.2 0.05"`
 *   `cylinder post pose="..." radius=0.05 length=1.0`
 *   `valve lever_valve pose="..." kind=lever handle_length=0.25 stops="0 90deg"`
 * Every object takes `pose` ("x y z roll pitch yaw" or "x y z qw qx qy qz",
 * default identity). Values are read as core's typed parameters (core/param.h):
 * lengths in m; angles in radians, or in degrees with the unit (`90deg`), as
 * everywhere in jig.
 *
 *  type       required                    optional (default)
 *  box        size                        -
 *  cylinder   radius length               -                          (axis = z)
 *  sphere     radius                      -
 *  wall       size                        cut (points "x y z; ..." in the wall frame, >= 3)
 *  valve      kind=lever|wheel,           handle_radius(0.015) stem_length(0.1)
 *             handle_length (lever),      body("0.15 0.15 0.1") friction_coulomb(2 N m)
 *             radius (wheel)              friction_viscous(0.5 N m s/rad)
 *                                         stops (lever "0 90deg"; wheel none: unlimited)
 *  door       size ("thickness width      handle_height(0.95) handle_length(0.12)
 *             height"), hinge=left|right  handle_radius(0.012) spring(0 N m/rad)
 *                                         latch_turn(45deg, at most 90deg)
 *                                         opens=pull|push(pull)
 *  debris     size                        mass(2 kg)
 *  drill      size (body)                 handle_radius(0.02) handle_length(0.12) mass(1.5 kg)
 *                                         bit_length(0.05; 0 = no bit)
 *  hose       -                           radius(0.02) coupling_radius(0.055)
 *                                         coupling_length(0.04) nozzle_length(0.16)
 *                                         mass(1.5 kg) pitch(0.0034 m a turn)
 *                                         thread_length(0.02) friction_coulomb(1 N m)
 *                                         friction_viscous(0.3 N m s/rad)
 *  wye        -                           inlet_radius(0.025) inlet_length(0.08)
 *                                         body("0.12 0.2 0.12") seat_tolerance(0.01)
 *                                         seat_angle(8deg, at most 90deg)
 *  drop_zone  size                        -                          (not voxelised)
 *  doorway    size (depth width height)   -                          (not voxelised: the
 *                                         opening between walls the robot drives through)
 *  marker     size (depth width height)   -                          (not voxelised: a line
 *                                         on the floor that something is carried past)
 *
 * Frames: box/wall/debris/drop_zone/doorway/sphere/cylinder centred on the pose
 * (a doorway's x is the direction of passage).
 * valve: origin at the handle's centre of rotation, z = rotation axis pointing into
 * the mounting (the handle lies in z = 0, the stem from z = 0 to stem_length, the
 * body box behind it); the lever points along +x at angle 0, stops about +z.
 * door: origin at the bottom centre of the panel, x = the panel normal on the
 * approach side, z up; `hinge` as seen from the approach side (left = -y); lever
 * handles on both faces, near the latch edge, pointing towards the hinge.
 * drill: body box centred on the pose, handle a cylinder along z under its rear half,
 * the bit from the centre of the +x face along +x.
 * hose: the hose's end as it hangs off its reel: origin at the centre of the
 * coupling (a cylinder along z, its front face at z = coupling_length / 2), the
 * nozzle (the hose, graspable) behind it along -z.
 * wye: origin at the centre of the inlet's face, z along the inlet's axis into the
 * wye (the threaded inlet from z = 0 to inlet_length, the body box behind it); a
 * hose's coupling is threaded onto it turning about +z.
 * marker: like a doorway, its plane is its x = 0, `size` its depth, width, height.
 * Defaults are written into SceneObject::params, so a simulator sees every value. */
struct Scene {
  std::string source;
  double resolution = 0.02;  ///< voxel edge (m)
  std::vector<SceneObject> objects;

  /** @throws std::invalid_argument "FILE:LINE: what is wrong" for an unknown
   *         object type, a bad or missing parameter, a duplicate name. */
  static Scene FromFile(const std::string& path);
  static Scene FromString(const std::string& text, const std::string& source);

  const SceneObject* Find(const std::string& name) const;
};

/** A solid of an object's geometry, in the world frame. Boxes and spheres are
 * centred on `pose`; cylinders too, with their axis along the pose's z. */
struct Primitive {
  enum class Type { kBox, kCylinder, kSphere };
  Type type = Type::kBox;
  core::Pose pose;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< full extents (m), kBox
  double radius = 0;                               ///< m, kCylinder and kSphere
  double length = 0;                               ///< m, kCylinder
};

/** The solids of one object (what BuildOctree voxelises): empty for objects that
 * are not obstacles (drop_zone). Valve rims are approximated by cylinders. */
std::vector<Primitive> ObjectPrimitives(const SceneObject& object);

/** Object types a scene file knows, in the order of the format reference. */
const std::vector<std::string>& ObjectTypes();

/** The voxel world of a scene: every object's collision geometry voxelised.
 * Only occupied voxels are stored (free space stays unknown); inner nodes hold
 * the maximum of their children and identical children are pruned.
 * @param resolution voxel edge (m); <= 0 uses scene.resolution.
 * @throws std::invalid_argument if an object lies outside the tree's range or the
 *         scene would need more than 50 million voxel tests at this resolution. */
std::shared_ptr<octomap::OcTree> BuildOctree(const Scene& scene, double resolution = 0);

/** Occupied voxels at the tree's finest resolution (a pruned leaf of edge 2^k
 * voxels counts 8^k). */
std::size_t CountOccupiedVoxels(const octomap::OcTree& tree);

/** OctoMap's compact binary encoding, and back.
 * @throws std::invalid_argument if `bytes` is not an OctoMap binary stream. */
std::string EncodeOctree(const octomap::OcTree& tree);
std::shared_ptr<octomap::OcTree> DecodeOctree(const std::string& bytes);

}  // namespace jig::world
