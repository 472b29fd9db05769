// Object geometry, voxelisation and OctoMap's binary encoding.
#include <fmt/format.h>
#include <jig/core/text.h>
#include <jig/world/scene.h>
#include <octomap/octomap.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace jig::world {
namespace {

// More voxel-centre tests than this is a mistake (a 50 m wall at 1 cm), not a scene.
constexpr double kMaxVoxelTests = 5e7;

Primitive MakeBox(const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  Primitive p;
  p.type = Primitive::Type::kBox;
  p.pose.position = centre;
  p.size = size;
  return p;
}

Primitive MakeCylinder(const core::Pose& pose, double radius, double length) {
  Primitive p;
  p.type = Primitive::Type::kCylinder;
  p.pose = pose;
  p.radius = radius;
  p.length = length;
  return p;
}

// A cylinder from a to b (optionally lengthened by `extra` at each end).
Primitive CylinderBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                          double extra = 0) {
  const Eigen::Vector3d d = b - a;
  core::Pose pose;
  pose.position = 0.5 * (a + b);
  pose.orientation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d.normalized());
  return MakeCylinder(pose, radius, d.norm() + 2 * extra);
}

Primitive MakeSphere(const Eigen::Vector3d& centre, double radius) {
  Primitive p;
  p.type = Primitive::Type::kSphere;
  p.pose.position = centre;
  p.radius = radius;
  return p;
}

// Valve: origin at the handle's centre of rotation, z into the mounting.
std::vector<Primitive> ValvePrimitives(const SceneObject& o) {
  std::vector<Primitive> out;
  const double hr = o.Number("handle_radius");
  const double stem = o.Number("stem_length");
  const Eigen::Vector3d body = o.Vector("body");
  const double stem_radius = std::max(1.5 * hr, 0.02);
  out.push_back(CylinderBetween(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, stem), stem_radius));
  out.push_back(MakeBox(Eigen::Vector3d(0, 0, stem + body.z() / 2), body));
  if (o.Text("kind") == "lever") {
    const double length = o.Number("handle_length");
    out.push_back(CylinderBetween(Eigen::Vector3d::Zero(), Eigen::Vector3d(length, 0, 0), hr));
  } else {
    // The rim, a torus, as a ring of cylinders lengthened to close the joints; three spokes.
    const double r = o.Number("radius");
    const int n = std::clamp(static_cast<int>(std::ceil(2 * M_PI * r / 0.04)), 12, 64);
    for (int i = 0; i < n; ++i) {
      const double a0 = 2 * M_PI * i / n;
      const double a1 = 2 * M_PI * (i + 1) / n;
      out.push_back(CylinderBetween(Eigen::Vector3d(r * std::cos(a0), r * std::sin(a0), 0),
                                    Eigen::Vector3d(r * std::cos(a1), r * std::sin(a1), 0), hr,
                                    0.5 * hr));
    }
    for (int i = 0; i < 3; ++i) {
      const double a = M_PI / 2 + 2 * M_PI * i / 3;
      out.push_back(CylinderBetween(Eigen::Vector3d::Zero(),
                                    Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0), hr));
    }
  }
  return out;
}

// Door: origin at the bottom centre of the panel, x the approach-side normal, z up.
std::vector<Primitive> DoorPrimitives(const SceneObject& o) {
  std::vector<Primitive> out;
  const Eigen::Vector3d size = o.Vector("size");
  const double t = size.x(), w = size.y(), h = size.z();
  out.push_back(MakeBox(Eigen::Vector3d(0, 0, h / 2), size));
  // Seen from the approach side (+x) the viewer's left is -y.
  const double latch_side = o.Text("hinge") == "left" ? 1.0 : -1.0;
  const double inset = std::min(0.07, w / 4);
  const double y = latch_side * (w / 2 - inset);
  const double z = o.Number("handle_height");
  const double length = o.Number("handle_length");
  const double hr = o.Number("handle_radius");
  constexpr double kStandoff = 0.06;
  for (double face : {1.0, -1.0}) {
    const Eigen::Vector3d root(face * t / 2, y, z);
    const Eigen::Vector3d grip(face * (t / 2 + kStandoff), y, z);
    out.push_back(CylinderBetween(root, grip, std::max(1.2 * hr, 0.01)));
    out.push_back(CylinderBetween(grip, grip - Eigen::Vector3d(0, latch_side * length, 0), hr));
  }
  return out;
}

std::vector<Primitive> DrillPrimitives(const SceneObject& o) {
  const Eigen::Vector3d size = o.Vector("size");
  const double hr = o.Number("handle_radius");
  const double hl = o.Number("handle_length");
  core::Pose handle;
  handle.position = Eigen::Vector3d(-size.x() / 4, 0, -size.z() / 2 - hl / 2);
  return {MakeBox(Eigen::Vector3d::Zero(), size), MakeCylinder(handle, hr, hl)};
}

// Hose end: the coupling centred on the origin along z, the nozzle behind it.
std::vector<Primitive> HosePrimitives(const SceneObject& o) {
  const double c = o.Number("coupling_length") / 2;
  const double nozzle = o.Number("nozzle_length");
  return {MakeCylinder(core::Pose::Identity(), o.Number("coupling_radius"), 2 * c),
          CylinderBetween(Eigen::Vector3d(0, 0, -c), Eigen::Vector3d(0, 0, -c - nozzle),
                          o.Number("radius"))};
}

// Wye: its body behind the inlet. The inlet's thread itself is not an obstacle:
// a coupling goes over it, and a hand turning the coupling holds it there.
std::vector<Primitive> WyePrimitives(const SceneObject& o) {
  const Eigen::Vector3d body = o.Vector("body");
  return {MakeBox(Eigen::Vector3d(0, 0, o.Number("inlet_length") + body.z() / 2), body)};
}

// World-frame axis-aligned half extents of a primitive.
Eigen::Vector3d HalfExtents(const Primitive& p) {
  const Eigen::Matrix3d r = p.pose.orientation.toRotationMatrix();
  switch (p.type) {
    case Primitive::Type::kBox:
      return r.cwiseAbs() * (0.5 * p.size);
    case Primitive::Type::kCylinder: {
      const Eigen::Vector3d axis = r.col(2);
      Eigen::Vector3d e;
      for (int i = 0; i < 3; ++i) {
        e[i] = p.radius * std::sqrt(std::max(0.0, 1 - axis[i] * axis[i])) +
               0.5 * p.length * std::abs(axis[i]);
      }
      return e;
    }
    case Primitive::Type::kSphere:
      return Eigen::Vector3d::Constant(p.radius);
  }
  return Eigen::Vector3d::Zero();
}

bool Inside(const Primitive& p, const Eigen::Vector3d& local) {
  switch (p.type) {
    case Primitive::Type::kBox:
      return std::abs(local.x()) <= 0.5 * p.size.x() && std::abs(local.y()) <= 0.5 * p.size.y() &&
             std::abs(local.z()) <= 0.5 * p.size.z();
    case Primitive::Type::kCylinder:
      return local.head<2>().squaredNorm() <= p.radius * p.radius &&
             std::abs(local.z()) <= 0.5 * p.length;
    case Primitive::Type::kSphere:
      return local.squaredNorm() <= p.radius * p.radius;
  }
  return false;
}

// Bits of a node's two child-bit bytes (OctoMap: 2 bits per child, 11 = has children).
bool HasChildrenBits(unsigned char lo, unsigned char hi, int child) {
  const unsigned char byte = child < 4 ? lo : hi;
  const int i = child % 4;
  return ((byte >> (2 * i)) & 1) && ((byte >> (2 * i + 1)) & 1);
}

// Walks OctoMap's binary node stream without building anything: OctoMap's own
// reader trusts its input (a truncated or corrupt stream makes it read
// uninitialised bytes and recurse without bound).
bool ValidNodeStream(const std::string& data, size_t* pos, unsigned depth, unsigned max_depth) {
  if (*pos + 2 > data.size()) return false;
  const auto lo = static_cast<unsigned char>(data[*pos]);
  const auto hi = static_cast<unsigned char>(data[*pos + 1]);
  *pos += 2;
  for (int child = 0; child < 8; ++child) {
    if (!HasChildrenBits(lo, hi, child)) continue;
    if (depth + 1 >= max_depth) return false;
    if (!ValidNodeStream(data, pos, depth + 1, max_depth)) return false;
  }
  return true;
}

}  // namespace

std::vector<Primitive> ObjectPrimitives(const SceneObject& object) {
  std::vector<Primitive> local;
  const std::string& t = object.type;
  if (t == "box" || t == "wall" || t == "debris") {
    local.push_back(MakeBox(Eigen::Vector3d::Zero(), object.Vector("size")));
  } else if (t == "cylinder") {
    local.push_back(
        MakeCylinder(core::Pose::Identity(), object.Number("radius"), object.Number("length")));
  } else if (t == "sphere") {
    local.push_back(MakeSphere(Eigen::Vector3d::Zero(), object.Number("radius")));
  } else if (t == "valve") {
    local = ValvePrimitives(object);
  } else if (t == "door") {
    local = DoorPrimitives(object);
  } else if (t == "drill") {
    local = DrillPrimitives(object);
  } else if (t == "hose") {
    local = HosePrimitives(object);
  } else if (t == "wye") {
    local = WyePrimitives(object);
  }
  // drop_zone, doorway, marker (and anything else that is not an obstacle): nothing.
  for (Primitive& p : local) p.pose = object.pose * p.pose;
  return local;
}

std::shared_ptr<octomap::OcTree> BuildOctree(const Scene& scene, double resolution) {
  const double res = resolution > 0 ? resolution : scene.resolution;
  if (!(res > 0) || !std::isfinite(res)) {
    throw std::invalid_argument("octree resolution must be a positive number (got " +
                                fmt::format("{:g}", res) + ")");
  }
  auto tree = std::make_shared<octomap::OcTree>(res);
  const float occupied = tree->getClampingThresMaxLog();

  struct Job {
    const SceneObject* object;
    Primitive primitive;
    octomap::OcTreeKey min, max;
  };
  std::vector<Job> jobs;
  double tests = 0;
  for (const SceneObject& object : scene.objects) {
    for (const Primitive& p : ObjectPrimitives(object)) {
      const Eigen::Vector3d e = HalfExtents(p);
      const Eigen::Vector3d lo = p.pose.position - e;
      const Eigen::Vector3d hi = p.pose.position + e;
      Job job{&object, p, {}, {}};
      if (!tree->coordToKeyChecked(lo.x(), lo.y(), lo.z(), job.min) ||
          !tree->coordToKeyChecked(hi.x(), hi.y(), hi.z(), job.max)) {
        throw std::invalid_argument(scene.source + ": " + object.type + " '" + object.name +
                                    "' lies outside the octree's range (+-" +
                                    fmt::format("{:g}", res * 32768) + " m at " +
                                    fmt::format("{:g}", res) + " m)");
      }
      double n = 1;
      for (int i = 0; i < 3; ++i) n *= job.max[i] - job.min[i] + 1.0;
      tests += n;
      jobs.push_back(job);
    }
  }
  if (tests > kMaxVoxelTests) {
    throw std::invalid_argument(scene.source + ": about " + fmt::format("{:g}", tests) +
                                " voxels to test at " + fmt::format("{:g}", res) +
                                " m (limit 5e+07): use a coarser resolution");
  }

  for (const Job& job : jobs) {
    const Eigen::Isometry3d to_local = job.primitive.pose.ToIsometry().inverse();
    octomap::OcTreeKey key;
    for (unsigned x = job.min[0]; x <= job.max[0]; ++x) {
      key[0] = static_cast<octomap::key_type>(x);
      for (unsigned y = job.min[1]; y <= job.max[1]; ++y) {
        key[1] = static_cast<octomap::key_type>(y);
        for (unsigned z = job.min[2]; z <= job.max[2]; ++z) {
          key[2] = static_cast<octomap::key_type>(z);
          const octomap::point3d c = tree->keyToCoord(key);
          const Eigen::Vector3d centre(c.x(), c.y(), c.z());
          if (!Inside(job.primitive, to_local * centre)) continue;
          tree->setNodeValue(key, occupied, /*lazy_eval=*/true);
        }
      }
    }
  }
  tree->updateInnerOccupancy();
  // Every occupied voxel has the same value, so solid interiors collapse into big leaves.
  tree->prune();
  return tree;
}

std::size_t CountOccupiedVoxels(const octomap::OcTree& tree) {
  std::size_t count = 0;
  const unsigned max_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    count += std::size_t{1} << (3 * (max_depth - it.getDepth()));
  }
  return count;
}

std::string EncodeOctree(const octomap::OcTree& tree) {
  // OcTree::writeBinaryConst's header and node stream, written here because the
  // library prints " done." on stderr after every write.
  std::ostringstream out(std::ios::out | std::ios::binary);
  out << "# Octomap OcTree binary file\n"
      << "# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
      << "id " << tree.getTreeType() << "\n"
      << "size " << tree.size() << "\n"
      << "res " << core::FormatNumber(tree.getResolution()) << "\n"
      << "data\n";
  tree.writeBinaryData(out);
  if (!out) throw std::runtime_error("OctoMap could not encode the tree");
  return out.str();
}

std::shared_ptr<octomap::OcTree> DecodeOctree(const std::string& bytes) {
  // Header of OctoMap's binary format, then the node stream.
  static const std::string kFirstLine = "# Octomap OcTree binary file";
  const auto bad = [](const std::string& why) {
    return std::invalid_argument("not an OctoMap binary octree: " + why);
  };
  if (bytes.compare(0, kFirstLine.size(), kFirstLine) != 0) throw bad("no OctoMap header");
  std::istringstream header(bytes);
  std::string line;
  std::getline(header, line);
  std::string id;
  double res = 0;
  bool data = false;
  while (std::getline(header, line)) {
    if (!line.empty() && line[0] == '#') continue;
    std::istringstream words(line);
    std::string token;
    words >> token;
    if (token == "id") {
      words >> id;
    } else if (token == "res") {
      std::string value;
      words >> value;
      if (!core::ParseNumberToken(value, false, &res)) res = 0;
    } else if (token == "data") {
      data = true;
      break;
    }
  }
  if (!data) throw bad("no data section");
  if (id != "OcTree") throw bad("tree type '" + id + "', expected OcTree");
  if (!(res > 0) || !std::isfinite(res)) throw bad("bad resolution");
  const auto pos = header.tellg();
  if (pos < 0) throw bad("truncated");
  const std::string nodes = bytes.substr(static_cast<size_t>(pos));
  auto tree = std::make_shared<octomap::OcTree>(res);
  if (nodes.empty()) return tree;  // an empty tree writes no nodes at all
  size_t end = 0;
  if (!ValidNodeStream(nodes, &end, 0, tree->getTreeDepth()) || end != nodes.size()) {
    throw bad("corrupt or truncated node data");
  }
  // The node stream only: OcTree::readBinary would print its progress on stderr.
  std::istringstream in(nodes, std::ios::in | std::ios::binary);
  if (!tree->readBinaryData(in)) throw bad("OctoMap refused the node data");
  return tree;
}

}  // namespace jig::world
