// Collision checking with FCL.
//
// What a call costs: forward kinematics, one transform and AABB per shape, an
// AABB test per candidate self pair (narrow phase only where AABBs overlap),
// and per shape an AABB test against the occupied bounds of the world before
// FCL's shape-vs-OcTree traversal. Shapes whose world transform is bitwise the
// same as at the previous call (the base and torso while a planner moves only
// the arm) reuse their world result: the world cannot have changed in between
// (SetWorld / SetWorldExclusions clear that cache).
//
// Motions: the states a motion is checked at are fixed by the sweep bound, but
// most of them need not be checked shape by shape. Over a range of states, each
// shape stays within its box at the middle state grown by how far its own chain
// lets it move (its sweep); a self pair whose grown boxes are apart, or a shape
// whose grown box touches no occupied voxel (one box-vs-OcTree query), cannot
// collide anywhere in the range. Ranges are halved until what is left is checked
// exactly: the first colliding state and its contact are those a check of every
// state would find, at a fraction of the cost where the robot is clear.
//
// Exclusions: a filtered copy of the OcTree in which the voxels whose centre
// lies in an exclusion box are free is built once when the world or the exclusions
// change (cost proportional to the excluded volume, ~ms), so checks themselves
// pay nothing for them and a contact with a voxel just outside a box still counts.
#include <fcl/fcl.h>
#include <fmt/format.h>
#include <jig/collision/collision_checker.h>
#include <jig/collision/fcl_geometry.h>
#include <octomap/octomap.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <set>
#include <stdexcept>

namespace jig::collision {
namespace {

using Geometry = fcl::CollisionGeometryd;

struct Shape {
  int link = -1;     // the robot link it moves with
  std::string name;  // link name, or the attached object's name
  bool attached = false;
  Eigen::Isometry3d in_link = Eigen::Isometry3d::Identity();
  std::shared_ptr<Geometry> geometry;
  std::unique_ptr<fcl::CollisionObjectd> object;
  // The world result for `cached_tf`, valid while `cached`.
  bool cached = false;
  bool cached_hit = false;
  Eigen::Matrix<double, 3, 4> cached_tf;
};

Shape MakeShape(int link, std::string name, bool attached, const Eigen::Isometry3d& in_link,
                std::shared_ptr<Geometry> geometry) {
  Shape s;
  s.link = link;
  s.name = std::move(name);
  s.attached = attached;
  s.in_link = in_link;
  s.geometry = std::move(geometry);
  s.object = std::make_unique<fcl::CollisionObjectd>(s.geometry, fcl::Transform3d::Identity());
  return s;
}

// A copy of `world` in which the voxels whose centre lies inside any of `boxes`
// are free (FCL skips free nodes; inner nodes hold the maximum of their children).
std::shared_ptr<const octomap::OcTree> Filter(const octomap::OcTree& world,
                                              const std::vector<OrientedBox>& boxes) {
  auto copy = std::make_shared<octomap::OcTree>(world);
  const double res = world.getResolution();
  const float free = copy->getClampingThresMinLog();
  for (const OrientedBox& box : boxes) {
    const Eigen::Isometry3d to_box = box.pose.ToIsometry().inverse();
    const Eigen::Matrix3d r = box.pose.orientation.toRotationMatrix();
    const Eigen::Vector3d half = 0.5 * box.size.cwiseAbs();
    const Eigen::Vector3d e = r.cwiseAbs() * half;
    const Eigen::Vector3d lo = box.pose.position - e, hi = box.pose.position + e;
    const octomap::point3d bb_lo(lo.x(), lo.y(), lo.z()), bb_hi(hi.x(), hi.y(), hi.z());
    for (auto it = world.begin_leafs_bbx(bb_lo, bb_hi), end = world.end_leafs_bbx(); it != end;
         ++it) {
      if (!world.isNodeOccupied(*it)) continue;
      // A pruned leaf stands for many voxels: visit those that overlap the box's bounds.
      const double size = it.getSize();
      const octomap::point3d c = it.getCoordinate();
      const Eigen::Vector3d corner(c.x() - size / 2, c.y() - size / 2, c.z() - size / 2);
      const int n = std::max(1, static_cast<int>(std::lround(size / res)));
      int first[3], last[3];
      for (int i = 0; i < 3; ++i) {
        first[i] = std::max(0, static_cast<int>(std::floor((lo[i] - corner[i]) / res)));
        last[i] = std::min(n - 1, static_cast<int>(std::floor((hi[i] - corner[i]) / res)));
      }
      for (int ix = first[0]; ix <= last[0]; ++ix) {
        for (int iy = first[1]; iy <= last[1]; ++iy) {
          for (int iz = first[2]; iz <= last[2]; ++iz) {
            const Eigen::Vector3d centre =
                corner + res * Eigen::Vector3d(ix + 0.5, iy + 0.5, iz + 0.5);
            const Eigen::Vector3d local = to_box * centre;
            if ((local.cwiseAbs() - half).maxCoeff() > 0) continue;
            // Marked free rather than deleted: OctoMap 1.9's deleteNode frees a node that
            // lost its last child with its (empty) child array still allocated.
            copy->setNodeValue(centre.x(), centre.y(), centre.z(), free, /*lazy_eval=*/true);
          }
        }
      }
    }
  }
  copy->updateInnerOccupancy();
  copy->prune();
  return copy;
}

}  // namespace

struct CollisionChecker::Impl {
  const robot::RobotModel& model;
  std::vector<Shape> shapes;
  size_t num_link_shapes = 0;
  // Per variable: the farthest any shape beyond its joint can be from the joint's
  // origin (m), over every configuration.
  std::vector<double> reach;
  // Per shape: the same for that shape alone, for each variable it moves with.
  std::vector<std::vector<std::pair<int, double>>> shape_reach;
  std::vector<std::pair<int, int>> self_pairs;  // indices into shapes
  std::set<std::pair<int, int>> allowed;        // link pairs, (min, max)
  std::set<std::pair<int, int>> adjacent;       // link pairs joined by a joint, (min, max)

  std::shared_ptr<const octomap::OcTree> world;
  std::vector<OrientedBox> exclusions;
  std::shared_ptr<const octomap::OcTree> filtered;  // world minus exclusions
  std::shared_ptr<fcl::OcTreed> fcl_tree;
  std::shared_ptr<fcl::CollisionObjectd> world_object;
  fcl::AABBd world_bounds;  // of the occupied voxels
  bool world_empty = true;

  // Filtered worlds already built for an exclusion set: a planner switches
  // between a few sets again and again (one per step, and back when it
  // backtracks), and filtering costs milliseconds.
  struct Filtered {
    std::shared_ptr<const octomap::OcTree> tree;
    std::shared_ptr<fcl::OcTreed> fcl_tree;
    std::shared_ptr<fcl::CollisionObjectd> object;
    fcl::AABBd bounds;
    bool empty = true;
  };
  std::map<std::string, Filtered> filtered_cache;
  static constexpr std::size_t kMaxCached = 16;

  static std::string ExclusionKey(const std::vector<OrientedBox>& boxes) {
    std::string key;
    for (const auto& b : boxes) {
      const auto& p = b.pose.position;
      const auto& q = b.pose.orientation;
      for (double v :
           {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z(), b.size.x(), b.size.y(), b.size.z()}) {
        fmt::format_to(std::back_inserter(key), "{:.17g},", v);
      }
      key += ';';
    }
    return key;
  }

  explicit Impl(const robot::RobotModel& m) : model(m) {
    for (const auto& [a, b] : model.AllowedCollisionPairs()) {
      allowed.insert({std::min(a, b), std::max(a, b)});
    }
    for (const robot::Joint& j : model.joints()) {
      adjacent.insert(
          {std::min(j.parent_link, j.child_link), std::max(j.parent_link, j.child_link)});
    }
    const auto& links = model.links();
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      for (const robot::CollisionShape& s : links[l].collision) {
        shapes.push_back(MakeShape(l, links[l].name, false, s.origin.ToIsometry(), FclGeometry(s)));
      }
    }
    num_link_shapes = shapes.size();
    RebuildPairs();
  }

  static std::pair<int, int> Key(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

  // Bounding radius of a shape about its link's origin.
  static double ShapeReach(const Shape& s) {
    double r = 0;
    switch (s.geometry->getNodeType()) {
      case fcl::GEOM_BOX:
        r = 0.5 * static_cast<const fcl::Boxd&>(*s.geometry).side.norm();
        break;
      case fcl::GEOM_CYLINDER: {
        const auto& c = static_cast<const fcl::Cylinderd&>(*s.geometry);
        r = std::hypot(c.radius, 0.5 * c.lz);
        break;
      }
      case fcl::GEOM_SPHERE:
        r = static_cast<const fcl::Sphered&>(*s.geometry).radius;
        break;
      default:
        r = s.geometry->aabb_radius;
        break;
    }
    return s.in_link.translation().norm() + r;
  }

  // Walks from each shape's link to the root: the distance from a joint's origin
  // to the shape is at most the shape's reach plus the joint offsets (and
  // prismatic travel) between them.
  void RebuildReach() {
    const auto& links = model.links();
    const auto& joints = model.joints();
    reach.assign(model.num_variables(), 0.0);
    shape_reach.assign(shapes.size(), {});
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      const Shape& s = shapes[i];
      double acc = ShapeReach(s);
      int link = s.link;
      while (links[link].parent_joint >= 0) {
        const robot::Joint& j = joints[links[link].parent_joint];
        if (j.variable >= 0) {
          reach[j.variable] = std::max(reach[j.variable], acc);
          // A prismatic joint moves everything beyond it by its travel.
          shape_reach[i].push_back(
              {j.variable, j.type == robot::Joint::Type::kPrismatic ? 1.0 : acc});
        }
        acc += j.origin.position.norm();
        if (j.type == robot::Joint::Type::kPrismatic) {
          acc += std::max(std::abs(j.lower), std::abs(j.upper));
        }
        link = j.parent_link;
      }
    }
    for (int v = 0; v < model.num_variables(); ++v) {
      // A prismatic joint moves everything beyond it by its travel.
      if (joints[model.VariableJoint(v)].type == robot::Joint::Type::kPrismatic) reach[v] = 1;
    }
  }

  void RebuildPairs() {
    RebuildReach();
    self_pairs.clear();
    for (size_t i = 0; i < shapes.size(); ++i) {
      for (size_t j = i + 1; j < shapes.size(); ++j) {
        const Shape& a = shapes[i];
        const Shape& b = shapes[j];
        if (a.link == b.link) continue;  // shapes of one link, or attached to it
        const auto key = Key(a.link, b.link);
        if (!a.attached && !b.attached) {
          if (allowed.count(key)) continue;
        } else if (a.attached != b.attached) {
          // An attached object touches its link's neighbours (the fingers around a tool).
          if (adjacent.count(key)) continue;
        }
        self_pairs.push_back({static_cast<int>(i), static_cast<int>(j)});
      }
    }
  }

  // How far (m) any point of shape `i` moves on the straight joint motion a -> b.
  double ShapeSweep(std::size_t i, const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    double sweep = 0;
    for (const auto& [v, r] : shape_reach[i]) sweep += r * std::abs(b[v] - a[v]);
    return sweep;
  }

  // Shapes' transforms and AABBs at q.
  void Place(const Eigen::VectorXd& q, const Eigen::Isometry3d& base) {
    const std::vector<Eigen::Isometry3d> link_tf = model.LinkPoses(q, base);
    for (Shape& s : shapes) {
      s.object->setTransform(link_tf[s.link] * s.in_link);
      s.object->computeAABB();
    }
  }

  static fcl::AABBd Grown(const fcl::AABBd& box, double by) {
    const Eigen::Vector3d d = Eigen::Vector3d::Constant(by);
    return fcl::AABBd(box.min_ - d, box.max_ + d);
  }

  // True if a box (axis-aligned, world frame) touches an occupied voxel.
  bool WorldTouches(const fcl::AABBd& box) const {
    if (!box.overlap(world_bounds)) return false;
    const Eigen::Vector3d side = box.max_ - box.min_;
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = box.center();
    fcl::CollisionObjectd object(std::make_shared<fcl::Boxd>(side.x(), side.y(), side.z()), tf);
    fcl::CollisionRequestd request(1, false);
    fcl::CollisionResultd result;
    return fcl::collide(&object, world_object.get(), request, result) > 0;
  }

  // The motion's checked states l..r (state i is a + d i / n) for the self pairs
  // and world shapes given (indices): the first that collides, or -1. At the
  // middle state each shape is grown by how far it can move within the range;
  // pairs and shapes whose grown boxes are apart (or off the voxels) cannot
  // collide at any state of the range and are dropped from its halves. What is
  // left is checked exactly at the middle state, then the halves in order, so
  // the state and contact found are those a check of every state would find.
  int FirstHit(const Eigen::VectorXd& a, const Eigen::VectorXd& d, int n, int l, int r,
               const Eigen::Isometry3d& base, const std::vector<double>& sweep,
               const std::vector<int>& pairs, const std::vector<int>& world_shapes,
               Contact* contact) {
    const int mid = (l + r) / 2;
    Place(a + d * (static_cast<double>(mid) / n), base);
    const double reach = static_cast<double>(std::max(mid - l, r - mid)) / n;
    std::vector<int> near_pairs, near_world;
    for (int k : pairs) {
      const auto& [i, j] = self_pairs[k];
      if (Grown(shapes[i].object->getAABB(), sweep[i] * reach)
              .overlap(Grown(shapes[j].object->getAABB(), sweep[j] * reach))) {
        near_pairs.push_back(k);
      }
    }
    for (int i : world_shapes) {
      const fcl::AABBd& box = shapes[i].object->getAABB();
      const bool near = reach > 0 && sweep[i] > 0 ? WorldTouches(Grown(box, sweep[i] * reach))
                                                  : box.overlap(world_bounds);
      if (near) near_world.push_back(i);
    }
    if (near_pairs.empty() && near_world.empty()) return -1;
    // The middle state, exactly.
    fcl::CollisionRequestd request(1, false);
    fcl::CollisionResultd result;
    bool hit = false;
    Contact here;
    for (int k : near_pairs) {
      const Shape& sa = shapes[self_pairs[k].first];
      const Shape& sb = shapes[self_pairs[k].second];
      if (!sa.object->getAABB().overlap(sb.object->getAABB())) continue;
      result.clear();
      if (fcl::collide(sa.object.get(), sb.object.get(), request, result) > 0) {
        hit = true;
        here = Contact{sa.name, sb.name};
        break;
      }
    }
    for (std::size_t x = 0; !hit && x < near_world.size(); ++x) {
      const Shape& sh = shapes[near_world[x]];
      if (!sh.object->getAABB().overlap(world_bounds)) continue;
      result.clear();
      if (fcl::collide(sh.object.get(), world_object.get(), request, result) > 0) {
        hit = true;
        here = Contact{sh.name, "world"};
      }
    }
    if (!hit) {
      // What does not move and was free here is free at every state of the range.
      auto still = [&sweep](int i) { return sweep[i] == 0; };
      near_pairs.erase(
          std::remove_if(
              near_pairs.begin(), near_pairs.end(),
              [&](int k) { return still(self_pairs[k].first) && still(self_pairs[k].second); }),
          near_pairs.end());
      near_world.erase(std::remove_if(near_world.begin(), near_world.end(), still),
                       near_world.end());
    }
    if (l < mid) {
      const int left = FirstHit(a, d, n, l, mid - 1, base, sweep, near_pairs, near_world, contact);
      if (left >= 0) return left;
    }
    if (hit) {
      if (contact != nullptr) *contact = here;
      return mid;
    }
    if (mid < r) return FirstHit(a, d, n, mid + 1, r, base, sweep, near_pairs, near_world, contact);
    return -1;
  }

  void InvalidateWorldCache() {
    for (Shape& s : shapes) s.cached = false;
  }

  void RebuildWorld() {
    InvalidateWorldCache();
    fcl_tree.reset();
    world_object.reset();
    filtered.reset();
    world_empty = true;
    if (!world) return;
    const std::string key = ExclusionKey(exclusions);
    if (auto it = filtered_cache.find(key); it != filtered_cache.end()) {
      filtered = it->second.tree;
      fcl_tree = it->second.fcl_tree;
      world_object = it->second.object;
      world_bounds = it->second.bounds;
      world_empty = it->second.empty;
      return;
    }
    BuildFiltered();
    if (filtered_cache.size() >= kMaxCached) filtered_cache.erase(filtered_cache.begin());
    filtered_cache[key] = Filtered{filtered, fcl_tree, world_object, world_bounds, world_empty};
  }

  void BuildFiltered() {
    filtered = exclusions.empty() ? world : Filter(*world, exclusions);
    bool any = false;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
    Eigen::Vector3d hi = -lo;
    for (auto it = filtered->begin_leafs(), end = filtered->end_leafs(); it != end; ++it) {
      if (!filtered->isNodeOccupied(*it)) continue;
      any = true;
      const octomap::point3d c = it.getCoordinate();
      const double h = it.getSize() / 2;
      lo = lo.cwiseMin(Eigen::Vector3d(c.x() - h, c.y() - h, c.z() - h));
      hi = hi.cwiseMax(Eigen::Vector3d(c.x() + h, c.y() + h, c.z() + h));
    }
    if (!any) return;
    world_empty = false;
    world_bounds = fcl::AABBd(lo, hi);
    fcl_tree = std::make_shared<fcl::OcTreed>(filtered);
    world_object = std::make_shared<fcl::CollisionObjectd>(fcl_tree, fcl::Transform3d::Identity());
  }
};

CollisionChecker::CollisionChecker(const robot::RobotModel& model)
    : impl_(std::make_unique<Impl>(model)) {}

CollisionChecker::~CollisionChecker() = default;

void CollisionChecker::SetWorld(std::shared_ptr<const octomap::OcTree> world) {
  impl_->world = std::move(world);
  impl_->filtered_cache.clear();
  impl_->RebuildWorld();
}

void CollisionChecker::SetWorldExclusions(std::vector<OrientedBox> boxes) {
  impl_->exclusions = std::move(boxes);
  impl_->RebuildWorld();
}

void CollisionChecker::AttachBox(const std::string& name, int link, const core::Pose& in_link,
                                 const Eigen::Vector3d& size) {
  const int num_links = static_cast<int>(impl_->model.links().size());
  if (link < 0 || link >= num_links) {
    throw std::invalid_argument("cannot attach '" + name + "': link index " + std::to_string(link) +
                                " out of range (robot '" + impl_->model.name() + "' has " +
                                std::to_string(num_links) + " links)");
  }
  if (!(size.array() > 0).all() || !size.allFinite()) {
    throw std::invalid_argument("cannot attach '" + name +
                                "': box size must be 3 positive numbers");
  }
  impl_->shapes.push_back(MakeShape(link, name, true, in_link.ToIsometry(),
                                    std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z())));
  impl_->RebuildPairs();
}

void CollisionChecker::ClearAttached() {
  impl_->shapes.resize(impl_->num_link_shapes);
  impl_->RebuildPairs();
}

bool CollisionChecker::InCollision(const Eigen::VectorXd& q, const core::Pose& base,
                                   Contact* contact) const {
  Impl& m = *impl_;
  const std::vector<Eigen::Isometry3d> link_tf = m.model.LinkPoses(q, base.ToIsometry());
  for (Shape& s : m.shapes) {
    const Eigen::Isometry3d tf = link_tf[s.link] * s.in_link;
    s.object->setTransform(tf);
    s.object->computeAABB();
  }
  const auto report = [contact](const std::string& first, const std::string& second) {
    if (contact != nullptr) *contact = Contact{first, second};
    return true;
  };

  fcl::CollisionRequestd request(1, false);
  fcl::CollisionResultd result;
  for (const auto& [i, j] : m.self_pairs) {
    const Shape& a = m.shapes[i];
    const Shape& b = m.shapes[j];
    if (!a.object->getAABB().overlap(b.object->getAABB())) continue;
    result.clear();
    if (fcl::collide(a.object.get(), b.object.get(), request, result) > 0) {
      return report(a.name, b.name);
    }
  }

  if (m.world_empty) return false;
  for (Shape& s : m.shapes) {
    const Eigen::Matrix<double, 3, 4> tf = s.object->getTransform().matrix().topRows<3>();
    bool hit = false;
    if (s.cached && s.cached_tf == tf) {
      hit = s.cached_hit;
    } else {
      if (s.object->getAABB().overlap(m.world_bounds)) {
        result.clear();
        hit = fcl::collide(s.object.get(), m.world_object.get(), request, result) > 0;
      }
      s.cached = true;
      s.cached_hit = hit;
      s.cached_tf = tf;
    }
    if (hit) return report(s.name, "world");
  }
  return false;
}

double CollisionChecker::SweepBound(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  double sweep = 0;
  for (int v = 0; v < static_cast<int>(impl_->reach.size()); ++v) {
    sweep += impl_->reach[v] * std::abs(b[v] - a[v]);
  }
  return sweep;
}

bool CollisionChecker::MotionInCollision(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                         const core::Pose& base, double max_step, Contact* contact,
                                         double* fraction) const {
  if (!(max_step > 0)) {
    throw std::invalid_argument(fmt::format("the step bound must be > 0 m (got {})", max_step));
  }
  const int n = std::max(1, static_cast<int>(std::ceil(SweepBound(a, b) / max_step)));
  Impl& m = *impl_;
  // The states i / n are the ones checked; which of them are checked exactly for
  // which shapes is decided by FirstHit's bounds on the shapes' sweeps.
  std::vector<double> sweep(m.shapes.size());
  std::vector<int> world_shapes;
  for (std::size_t i = 0; i < m.shapes.size(); ++i) {
    sweep[i] = m.ShapeSweep(i, a, b);
    if (!m.world_empty) world_shapes.push_back(static_cast<int>(i));
  }
  std::vector<int> pairs(m.self_pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) pairs[k] = static_cast<int>(k);
  const int hit =
      m.FirstHit(a, b - a, n, 1, n, base.ToIsometry(), sweep, pairs, world_shapes, contact);
  if (hit < 0) return false;
  if (fraction != nullptr) *fraction = static_cast<double>(hit) / n;
  return true;
}

bool CollisionChecker::has_world() const { return impl_->world != nullptr; }

std::shared_ptr<fcl::CollisionGeometryd> FclGeometry(const robot::CollisionShape& s) {
  switch (s.type) {
    case robot::CollisionShape::Type::kBox:
      return std::make_shared<fcl::Boxd>(s.box_size.x(), s.box_size.y(), s.box_size.z());
    case robot::CollisionShape::Type::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case robot::CollisionShape::Type::kSphere:
      return std::make_shared<fcl::Sphered>(s.radius);
  }
  return nullptr;
}

}  // namespace jig::collision
