#include <jig/guidance/field.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace jig::guidance {

double Weight(double d, double k1, double k2) { return 1.0 / (1.0 + k1 * std::pow(d, k2)); }

double BlendOut(double x, double inner, double outer) {
  if (x <= inner) return 1;
  if (x >= outer) return 0;
  const double s = (x - inner) / (outer - inner);
  return 1 - s * s * (3 - 2 * s);
}

const char* PairingName(Pairing pairing) {
  switch (pairing) {
    case Pairing::kPointPoint:
      return "point-point";
    case Pairing::kPointLine:
      return "point-line";
    case Pairing::kPointPath:
      return "point-path";
    case Pairing::kPointSurface:
      return "point-surface";
    case Pairing::kSurfaceSurface:
      return "surface-surface";
    case Pairing::kClosestSurfaceSurface:
      return "closest-surface-surface";
  }
  return "?";
}

namespace {

Closest FromPoint(const Eigen::Vector3d& q, const Eigen::Vector3d& p) {
  Closest c;
  c.point = q;
  const Eigen::Vector3d v = p - q;
  c.distance = v.norm();
  if (c.distance > 1e-12) c.normal = v / c.distance;
  return c;
}

Eigen::Vector3d OnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

Eigen::Vector3d OnArc(const PathPiece& arc, const Eigen::Vector3d& p) {
  const Eigen::Vector3d v = p - arc.center;
  const double u = v.dot(arc.x), w = v.dot(arc.y);
  const Eigen::Vector3d start = arc.center + arc.radius * arc.x;
  const Eigen::Vector3d end =
      arc.center + arc.radius * (std::cos(arc.sweep) * arc.x + std::sin(arc.sweep) * arc.y);
  if (u * u + w * w < 1e-24) return start;  // on the axis: every point is as near
  double angle = std::atan2(w, u);
  if (angle < 0) angle += 2 * M_PI;
  if (angle <= arc.sweep) {
    return arc.center + arc.radius * (std::cos(angle) * arc.x + std::sin(angle) * arc.y);
  }
  return (p - start).squaredNorm() <= (p - end).squaredNorm() ? start : end;
}

Closest OnRectangle(const Feature& f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = f.rotation.transpose() * (p - f.a);
  const double x = std::clamp(local.x(), -f.half.x(), f.half.x());
  const double y = std::clamp(local.y(), -f.half.y(), f.half.y());
  Closest c = FromPoint(f.a + f.rotation * Eigen::Vector3d(x, y, 0), p);
  c.height = local.z();
  c.over = std::abs(local.x()) <= f.half.x() && std::abs(local.y()) <= f.half.y();
  if (c.over) c.normal = f.rotation.col(2);
  return c;
}

// The box spans x, y in [-half, half] and z in [-depth, 0] of its frame.
Closest OnBox(const Feature& f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = f.rotation.transpose() * (p - f.a);
  const Eigen::Vector3d lo(-f.half.x(), -f.half.y(), -f.half.z());
  const Eigen::Vector3d hi(f.half.x(), f.half.y(), 0);
  const Eigen::Vector3d clamped = local.cwiseMax(lo).cwiseMin(hi);
  Closest c;
  c.over = true;
  if ((clamped - local).squaredNorm() > 0) {
    c = FromPoint(f.a + f.rotation * clamped, p);
    c.over = true;
    c.height = c.distance;
    return c;
  }
  // Inside: out through the nearest face.
  const double gaps[6] = {local.x() - lo.x(), hi.x() - local.x(), local.y() - lo.y(),
                          hi.y() - local.y(), local.z() - lo.z(), hi.z() - local.z()};
  int face = 5;
  for (int i = 0; i < 6; ++i) {
    if (gaps[i] < gaps[face]) face = i;
  }
  Eigen::Vector3d on = local;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  const int axis = face / 2;
  const bool high = face % 2 == 1;
  on[axis] = high ? hi[axis] : lo[axis];
  n[axis] = high ? 1 : -1;
  c.point = f.a + f.rotation * on;
  c.distance = gaps[face];
  c.height = -gaps[face];
  c.normal = f.rotation * n;
  return c;
}

}  // namespace

Feature Transformed(const Feature& feature, const Eigen::Isometry3d& x) {
  Feature out = feature;
  const Eigen::Matrix3d r = x.linear();
  out.a = x * feature.a;
  out.b = x * feature.b;
  out.rotation = r * feature.rotation;
  for (PathPiece& piece : out.pieces) {
    piece.a = x * piece.a;
    piece.b = x * piece.b;
    piece.center = x * piece.center;
    piece.x = r * piece.x;
    piece.y = r * piece.y;
  }
  return out;
}

Closest ClosestOn(const Feature& f, const Eigen::Vector3d& p) {
  switch (f.shape) {
    case Feature::Shape::kPoint:
      return FromPoint(f.a, p);
    case Feature::Shape::kSegment:
      return FromPoint(OnSegment(f.a, f.b, p), p);
    case Feature::Shape::kPath: {
      Eigen::Vector3d best = f.a;
      double best_d2 = std::numeric_limits<double>::infinity();
      int best_piece = -1;
      for (std::size_t i = 0; i < f.pieces.size(); ++i) {
        const PathPiece& piece = f.pieces[i];
        const Eigen::Vector3d q = piece.arc ? OnArc(piece, p) : OnSegment(piece.a, piece.b, p);
        const double d2 = (p - q).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best = q;
          best_piece = static_cast<int>(i);
        }
      }
      Closest c = FromPoint(best, p);
      c.piece = best_piece;
      return c;
    }
    case Feature::Shape::kRectangle:
      return OnRectangle(f, p);
    case Feature::Shape::kBox:
      return f.half.z() > 0 ? OnBox(f, p) : OnRectangle(f, p);
  }
  return FromPoint(f.a, p);
}

Eigen::Vector3d FaceAlignmentTorque(const Eigen::Matrix3d& tool, const Eigen::Vector3d& normal) {
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d a = tool.col(i);
    const double c = a.dot(normal);
    tau += c * c * c * a.cross(normal);
  }
  return tau;
}

Eigen::Matrix3d ArcFrame(const PathPiece& arc, const Eigen::Vector3d& on) {
  const Eigen::Vector3d normal = arc.x.cross(arc.y);
  Eigen::Vector3d radial = on - arc.center;
  radial -= radial.dot(normal) * normal;
  radial = radial.norm() > 1e-12 ? Eigen::Vector3d(radial.normalized()) : arc.x;
  Eigen::Matrix3d r;
  r.col(0) = radial;
  r.col(1) = normal.cross(radial);
  r.col(2) = normal;
  return r;
}

Eigen::Vector3d OrientationTorque(const Eigen::Matrix3d& tool, const Eigen::Matrix3d& target) {
  const Eigen::AngleAxisd turn(target * tool.transpose());
  return turn.angle() * turn.axis();
}

Eigen::Matrix3d AlignNearestAxis(const Eigen::Matrix3d& tool, const Eigen::Vector3d& normal) {
  int best = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(tool.col(i).dot(normal)) > std::abs(tool.col(best).dot(normal))) best = i;
  }
  const Eigen::Vector3d axis = tool.col(best);
  const Eigen::Vector3d target = axis.dot(normal) >= 0 ? normal : Eigen::Vector3d(-normal);
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(axis, target);
  return turn.toRotationMatrix() * tool;
}

}  // namespace jig::guidance
