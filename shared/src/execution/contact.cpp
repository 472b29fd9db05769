// Contact geometry with FCL: the narrow phase of the simulator's penalty model.
// A bounding-sphere test comes first, so pairs that are apart (nearly all of
// them, nearly always) cost a vector difference, not an FCL call.
#include <fcl/fcl.h>
#include <jig/collision/fcl_geometry.h>
#include <jig/execution/contact.h>

#include <memory>

namespace jig::execution {

robot::CollisionShape BoxShape(const Eigen::Vector3d& size) {
  robot::CollisionShape s;
  s.type = robot::CollisionShape::Type::kBox;
  s.box_size = size;
  return s;
}

double BoundingRadius(const robot::CollisionShape& s) {
  switch (s.type) {
    case robot::CollisionShape::Type::kBox:
      return s.box_size.norm() / 2;
    case robot::CollisionShape::Type::kCylinder:
      return std::hypot(s.radius, s.length / 2);
    case robot::CollisionShape::Type::kSphere:
      return s.radius;
  }
  return 0;
}

std::vector<ContactPoint> ShapeContacts(const robot::CollisionShape& a,
                                        const Eigen::Isometry3d& a_pose,
                                        const robot::CollisionShape& b,
                                        const Eigen::Isometry3d& b_pose, int max_points) {
  std::vector<ContactPoint> out;
  const double reach = BoundingRadius(a) + BoundingRadius(b);
  if ((a_pose.translation() - b_pose.translation()).squaredNorm() > reach * reach) return out;
  const fcl::CollisionObjectd oa(collision::FclGeometry(a), a_pose.linear(), a_pose.translation());
  const fcl::CollisionObjectd ob(collision::FclGeometry(b), b_pose.linear(), b_pose.translation());
  fcl::CollisionRequestd request(static_cast<std::size_t>(std::max(1, max_points)),
                                 /*enable_contact=*/true);
  fcl::CollisionResultd result;
  fcl::collide(&oa, &ob, request, result);
  for (std::size_t i = 0; i < result.numContacts(); ++i) {
    const fcl::Contactd& c = result.getContact(i);
    const double n = c.normal.norm();
    // A touching pair without a direction exerts nothing.
    if (n < 1e-12 || !(c.penetration_depth >= 0)) continue;
    out.push_back({c.pos, c.normal / n, c.penetration_depth});
  }
  return out;
}

}  // namespace jig::execution
