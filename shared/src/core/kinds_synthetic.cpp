// The synthetic fixtures of Sayers & Paul's teleprogramming master station
// (seeds/000_*). Only their geometry (as constraints) and the parameters of their
// fields live here; the fields themselves (W(d) = 1/(1 + k1 d^k2), activation,
// snapping) are jig::guidance's.

#include <jig/core/text.h>
#include <jig/core/tools.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include "kinds_internal.h"

namespace jig::core::internal {
namespace {

std::string N(double value) { return FormatNumber(value); }

const std::vector<std::string>& Modes() {
  static const std::vector<std::string> modes{"attractive", "repulsive", "command"};
  return modes;
}

// The parameters every synthetic fixture has, after its own geometry.
std::vector<ParamSpec> WithFieldSpecs(std::vector<ParamSpec> geometry) {
  geometry.push_back(TextSpec("mode", "attractive",
                              "attractive (pulls the subject on), repulsive (pushes it away) or "
                              "command (a push-button firing action when pressed through)"));
  geometry.push_back(NumberSpec("activation_distance", 0.05,
                                "the fixture acts within this distance of the subject (m, > 0)"));
  geometry.push_back(
      NumberSpec("k1", 10000, "weighting W(d) = 1/(1 + k1 d^k2): scale (1/m^k2, > 0)"));
  geometry.push_back(NumberSpec("k2", 2, "weighting W(d) = 1/(1 + k1 d^k2): exponent (> 0)"));
  geometry.push_back(
      TextSpec("action", "", "command mode: the command fired when pressed through (required)"));
  geometry.push_back(
      NumberSpec("k", 200, "clue stiffness k in F = W(d) k (p_feature - p_tool) (N/m, > 0)"));
  geometry.push_back(NumberSpec("snap_distance", 0.005,
                                "a hand resting this near the feature commands exactly the "
                                "feature (m, >= 0, below activation_distance; 0: no snapping)"));
  geometry.push_back(NumberSpec("travel", 0.01,
                                "command mode: the button's travel below its surface before the "
                                "repulsive detent (m, > 0)"));
  geometry.push_back(TextSpec("tool", "",
                              "activation: the tool that must be in the hand (one of " +
                                  Join(ToolNames()) + "; empty: any tool)"));
  geometry.push_back(TextSpec("context", "",
                              "activation: the world-model fact that must hold (e.g. "
                              "hole_has_bolt; !fact: must not hold; empty: always)"));
  geometry.push_back(SubjectSpec());
  return geometry;
}

bool IsFactName(const std::string& text) {
  const std::size_t start = !text.empty() && text[0] == '!' ? 1 : 0;
  if (text.size() <= start) return false;
  for (std::size_t i = start; i < text.size(); ++i) {
    const char c = text[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

void ValidateField(const Fixture& f) {
  const std::string& mode = Text(f, "mode");
  bool known = false;
  for (const std::string& m : Modes()) known = known || m == mode;
  if (!known) {
    Fail(f, "mode must be one of " + Join(Modes()) + " (got \"" + mode + "\")");
  }
  RequirePositive(f, "activation_distance");
  RequirePositive(f, "k1");
  RequirePositive(f, "k2");
  // W(d) must be computable at every distance where the fixture acts.
  const double reach =
      Number(f, "k1") * std::pow(Number(f, "activation_distance"), Number(f, "k2"));
  if (!std::isfinite(reach)) {
    Fail(f,
         "k1 d^k2 overflows within activation_distance, W(d) = 1/(1 + k1 d^k2) is undefined "
         "(got k1 " +
             N(Number(f, "k1")) + ", k2 " + N(Number(f, "k2")) + ")");
  }
  RequirePositive(f, "k");
  RequireNonNegative(f, "snap_distance");
  if (!(Number(f, "snap_distance") < Number(f, "activation_distance"))) {
    Fail(f, "snap_distance must be below activation_distance " +
                N(Number(f, "activation_distance")) + " (got " + N(Number(f, "snap_distance")) +
                ")");
  }
  RequirePositive(f, "travel");
  const std::string& tool = Text(f, "tool");
  if (!tool.empty() && FindTool(tool) == nullptr) {
    Fail(f, "tool must be one of " + Join(ToolNames()) + " or empty for any tool (got \"" + tool +
                "\")");
  }
  const std::string& context = Text(f, "context");
  if (!context.empty() && !IsFactName(context)) {
    Fail(f, "context must be a fact name (letters, digits, _ . -), optionally after ! (got \"" +
                context + "\")");
  }
  if (mode == "command" && Trim(Text(f, "action")).empty()) {
    Fail(f, "action must not be empty when mode is command (got \"" + Text(f, "action") + "\")");
  }
  CheckSubject(f);
}

// The subject's origin on the segment from `a` to `b`, any orientation.
Tsr LineTsr(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Pose frame;
  frame.position = a;
  frame.orientation = RotationWithXAlong((b - a).normalized());
  Tsr tsr = FixedTsr(frame);
  tsr.bounds.row(0) << 0, (b - a).norm();
  FreeRotation(&tsr);
  return tsr;
}

Tsr PointTsr(const Eigen::Vector3d& p) {
  Pose frame;
  frame.position = p;
  Tsr tsr = FixedTsr(frame);
  FreeRotation(&tsr);
  return tsr;
}

// The subject on the plane of finite extent, pressed face to face: its z into
// the surface, free to turn about it and slide on it.
Tsr SurfaceTsr(const Fixture& f) {
  Tsr tsr = FixedTsr(Pose::Identity(), IntoSurface());
  const double half_x = 0.5 * Number(f, "size_x");
  const double half_y = 0.5 * Number(f, "size_y");
  tsr.bounds.row(0) << -half_x, half_x;
  tsr.bounds.row(1) << -half_y, half_y;
  FreeAngle(&tsr, 5);
  return tsr;
}

// ---------------------------------------------------------------------------

class Point final : public KindBase {
 public:
  Point()
      : KindBase("Point", "point fixture: brings the subject's origin to the fixture origin",
                 WithFieldSpecs({})) {}
  std::vector<std::string> ConstraintNames(const Fixture&) const override { return {"at"}; }
  void Validate(const Fixture& f) const override { ValidateField(f); }
  std::vector<Constraint> Constraints(const Fixture& f,
                                      const ConstraintContext& context) const override {
    return {MakeConstraint("at", "subject's origin at the fixture origin, any orientation",
                           PointTsr(Eigen::Vector3d::Zero()), context, Text(f, "subject"))};
  }
};

class Line final : public KindBase {
 public:
  Line()
      : KindBase(
            "Line",
            "line fixture: brings the subject's origin onto a segment from the fixture origin",
            WithFieldSpecs(
                {VectorSpec("direction", Eigen::Vector3d::UnitZ(),
                            "direction of the line in the fixture frame (normalised; not zero)"),
                 NumberSpec("length", 0.1, "length of the segment from the origin (m, > 0)")})) {}
  std::vector<std::string> ConstraintNames(const Fixture&) const override { return {"on"}; }
  void Validate(const Fixture& f) const override {
    RequireDirection(f, "direction");
    RequirePositive(f, "length");
    ValidateField(f);
  }
  std::vector<Constraint> Constraints(const Fixture& f,
                                      const ConstraintContext& context) const override {
    const Eigen::Vector3d end = Number(f, "length") * RequireDirection(f, "direction");
    return {MakeConstraint("on", "subject's origin on the segment, any orientation",
                           LineTsr(Eigen::Vector3d::Zero(), end), context, Text(f, "subject"),
                           /*usable_along=*/true)};
  }
};

// A path segment: a line between two points, or an arc through three.
struct PathSegment {
  size_t first = 0;  // index of its first point
  bool arc = false;  // then points first, first+1 (mid), first+2
};

class Path final : public KindBase {
 public:
  Path()
      : KindBase(
            "Path",
            "path fixture: brings the subject's origin onto a path of line segments and arcs",
            WithFieldSpecs(
                {PointsSpec("points",
                            {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0),
                             Eigen::Vector3d(0.1, 0.1, 0)},
                            ">= 2 points in the fixture frame (m); consecutive points are joined "
                            "by lines, or by arcs (see arcs)"),
                 ParamSpec{"arcs", ParamType::kNumbers, ParamValue(std::vector<double>{}),
                           "indices of points that are arc midpoints: point i makes an arc from "
                           "point i-1 through i to i+1 (1 <= i <= n-2, two apart at least)"}})) {}

  std::vector<std::string> ConstraintNames(const Fixture& f) const override {
    std::vector<std::string> names{"start"};
    for (size_t k = 0; k < Segments(f).size(); ++k)
      names.push_back("on_segment" + std::to_string(k));
    names.push_back("end");
    return names;
  }

  void Validate(const Fixture& f) const override {
    const Points& points = PointList(f, "points");
    const size_t n = points.size();
    if (n < 2) Fail(f, "points must have at least 2 points (got " + std::to_string(n) + ")");
    std::set<long> mids;
    for (double a : NumberList(f, "arcs")) {
      if (a != std::floor(a) || a < 1 || a > static_cast<double>(n) - 2) {
        Fail(f, "arcs must hold point indices from 1 to " + std::to_string(n) +
                    " - 2, midpoints of arcs (got " + N(a) + ")");
      }
      const long i = static_cast<long>(a);
      if (mids.count(i) > 0) Fail(f, "arcs lists point " + std::to_string(i) + " twice");
      if (mids.count(i - 1) > 0 || mids.count(i + 1) > 0) {
        Fail(f, "arcs at points " + std::to_string(mids.count(i - 1) > 0 ? i - 1 : i) + " and " +
                    std::to_string(mids.count(i - 1) > 0 ? i : i + 1) +
                    " overlap (an arc uses points i-1, i and i+1)");
      }
      mids.insert(i);
    }
    for (size_t i = 0; i + 1 < n; ++i) {
      if ((points[i + 1] - points[i]).norm() < 1e-9) {
        Fail(f, "points " + std::to_string(i) + " and " + std::to_string(i + 1) + " coincide");
      }
    }
    for (const PathSegment& s : Segments(f)) {
      if (!s.arc) continue;
      const Eigen::Vector3d& a = points[s.first];
      const Eigen::Vector3d& m = points[s.first + 1];
      const Eigen::Vector3d& b = points[s.first + 2];
      const double scale = std::max((m - a).norm(), (b - m).norm());
      if ((m - a).cross(b - m).norm() < 1e-9 * scale) {
        Fail(f, "arc at point " + std::to_string(s.first + 1) + " is degenerate (points " +
                    std::to_string(s.first) + ", " + std::to_string(s.first + 1) + ", " +
                    std::to_string(s.first + 2) + " are collinear)");
      }
    }
    ValidateField(f);
  }

  std::vector<Constraint> Constraints(const Fixture& f,
                                      const ConstraintContext& context) const override {
    const Points& points = PointList(f, "points");
    const std::string& subject = Text(f, "subject");
    std::vector<Constraint> constraints;
    constraints.push_back(MakeConstraint("start", "subject's origin at the first point",
                                         PointTsr(points.front()), context, subject));
    const std::vector<PathSegment> segments = Segments(f);
    for (size_t k = 0; k < segments.size(); ++k) {
      const PathSegment& s = segments[k];
      const std::string name = "on_segment" + std::to_string(k);
      if (!s.arc) {
        constraints.push_back(
            MakeConstraint(name,
                           "subject's origin on the line from point " + std::to_string(s.first) +
                               " to " + std::to_string(s.first + 1) + ", any orientation",
                           LineTsr(points[s.first], points[s.first + 1]), context, subject, true));
      } else {
        constraints.push_back(
            MakeConstraint(name,
                           "subject on the arc through points " + std::to_string(s.first) + ", " +
                               std::to_string(s.first + 1) + ", " + std::to_string(s.first + 2) +
                               " (x radial outwards, z along the arc normal)",
                           ArcTsr(points[s.first], points[s.first + 1], points[s.first + 2]),
                           context, subject, true));
      }
    }
    constraints.push_back(MakeConstraint("end", "subject's origin at the last point",
                                         PointTsr(points.back()), context, subject));
    return constraints;
  }

 private:
  static std::vector<PathSegment> Segments(const Fixture& f) {
    const size_t n = PointList(f, "points").size();
    std::set<long> mids;
    for (double a : NumberList(f, "arcs")) mids.insert(static_cast<long>(a));
    std::vector<PathSegment> segments;
    size_t i = 0;
    while (i + 1 < n) {
      if (mids.count(static_cast<long>(i + 1)) > 0 && i + 2 < n) {
        segments.push_back(PathSegment{i, true});
        i += 2;
      } else {
        segments.push_back(PathSegment{i, false});
        i += 1;
      }
    }
    return segments;
  }

  // The arc from a through m to b: a TSR cannot keep a point on a circle with a
  // free orientation (it translates before it rotates), so the subject turns with
  // the arc: region yaw = angle about the arc normal, offset = radius along x.
  static Tsr ArcTsr(const Eigen::Vector3d& a, const Eigen::Vector3d& m, const Eigen::Vector3d& b) {
    // Circumcentre of the triangle a m b.
    const Eigen::Vector3d u = a - b;
    const Eigen::Vector3d v = m - b;
    const Eigen::Vector3d w = u.cross(v);
    const Eigen::Vector3d center =
        b + (u.squaredNorm() * v - v.squaredNorm() * u).cross(w) / (2 * w.squaredNorm());
    const Eigen::Vector3d normal = (m - a).cross(b - m).normalized();
    const double radius = (a - center).norm();
    const Eigen::Vector3d x = (a - center) / radius;
    const Eigen::Vector3d y = normal.cross(x);
    Eigen::Matrix3d r;
    r.col(0) = x;
    r.col(1) = y;
    r.col(2) = normal;
    Pose frame;
    frame.position = center;
    frame.orientation = Eigen::Quaterniond(r).normalized();
    // Going round the normal (right-handed along a, m, b) meets m before b.
    double sweep = std::atan2(y.dot(b - center), x.dot(b - center));
    if (sweep <= 0) sweep += 2 * M_PI;
    Pose offset;
    offset.position = Eigen::Vector3d(radius, 0, 0);
    Tsr tsr = FixedTsr(frame, offset);
    tsr.bounds.row(5) << 0, sweep;
    return tsr;
  }
};

std::vector<ParamSpec> SurfaceSpecs(bool closest) {
  std::vector<ParamSpec> specs{NumberSpec("size_x", 0.2, "extent along the fixture x (m, > 0)"),
                               NumberSpec("size_y", 0.2, "extent along the fixture y (m, > 0)")};
  if (closest) {
    specs.push_back(NumberSpec("size_z", 0,
                               "depth of the box below the surface (fixture -z) whose closest "
                               "face guides (m, >= 0; 0: the surface alone)"));
  }
  return WithFieldSpecs(std::move(specs));
}

class Surface final : public KindBase {
 public:
  Surface(std::string name, std::string summary, bool closest)
      : KindBase(std::move(name), std::move(summary), SurfaceSpecs(closest)), closest_(closest) {}
  std::vector<std::string> ConstraintNames(const Fixture&) const override { return {"on"}; }
  void Validate(const Fixture& f) const override {
    RequirePositive(f, "size_x");
    RequirePositive(f, "size_y");
    if (closest_) RequireNonNegative(f, "size_z");
    ValidateField(f);
  }
  std::vector<Constraint> Constraints(const Fixture& f,
                                      const ConstraintContext& context) const override {
    return {MakeConstraint("on",
                           "subject in face contact with the surface (its z into it), sliding "
                           "and turning on it",
                           SurfaceTsr(f), context, Text(f, "subject"), /*usable_along=*/true)};
  }

 private:
  bool closest_;
};

}  // namespace

void AddSyntheticKinds(KindRegistry* registry) {
  registry->Add(std::make_unique<Point>());
  registry->Add(std::make_unique<Line>());
  registry->Add(std::make_unique<Path>());
  registry->Add(std::make_unique<Surface>(
      "Surface",
      "surface fixture: a plane of finite extent (the fixture's xy, centred, normal = z) for the "
      "subject's face",
      /*closest=*/false));
  registry->Add(std::make_unique<Surface>(
      "ClosestSurface",
      "closest-surface fixture: brings the subject's closest face onto a plane of finite extent "
      "(fixture xy, normal = z), or onto the closest face of a box below it (size_z); the subject "
      "frame is that face's, z out of it",
      /*closest=*/true));
}

}  // namespace jig::core::internal
