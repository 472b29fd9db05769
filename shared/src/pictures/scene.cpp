#include <fmt/format.h>
#include <jig/pictures/scene.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "canvas.h"

namespace jig::pictures {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using internal::Text;
using internal::TextCentred;

constexpr View kViews[] = {View::kTop, View::kSide};
constexpr double kMinRegion = 0.2;  // m: a scene of one point still gets a sensible scale

void SetColour(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }
Rgb Darker(const Rgb& c) { return {c.r * 0.6, c.g * 0.6, c.b * 0.6}; }

void Extend(Eigen::AlignedBox3d& box, const Vector3d& p) { box.extend(p); }

// The points a glyph covers, for the default region.
std::vector<Vector3d> GlyphPoints(const FixtureGlyph& g) {
  std::vector<Vector3d> points{g.pose.translation()};
  switch (g.shape) {
    case GlyphShape::kCylinder:
      points.push_back(g.pose * Vector3d(0, 0, g.length / 2));
      points.push_back(g.pose * Vector3d(0, 0, -g.length / 2));
      break;
    case GlyphShape::kBox:
      for (int i = 0; i < 8; ++i) {
        points.push_back(g.pose * Vector3d((i & 1 ? 0.5 : -0.5) * g.extent.x(),
                                           (i & 2 ? 0.5 : -0.5) * g.extent.y(),
                                           (i & 4 ? 0.5 : -0.5) * g.extent.z()));
      }
      break;
    case GlyphShape::kAxis:
      for (int i = 0; i <= 16; ++i) {
        const double t = g.turn_rad * i / 16;
        points.push_back(g.pose * Vector3d(g.radius * std::cos(t), g.radius * std::sin(t), 0));
      }
      points.push_back(g.pose * Vector3d(0, 0, g.length / 2));
      points.push_back(g.pose * Vector3d(0, 0, -g.length / 2));
      break;
    case GlyphShape::kPath: {
      const std::vector<Vector3d> line = PathLine(g);
      points.insert(points.end(), line.begin(), line.end());
      break;
    }
    case GlyphShape::kPoint:
      break;
  }
  return points;
}

// The arc from a through m to b, sampled (b included, a not), or false when the three points
// are collinear (no circle passes through them).
bool SampleArc(const Vector3d& a, const Vector3d& m, const Vector3d& b,
               std::vector<Vector3d>& out) {
  // The circumcentre of the triangle a m b, as the Path kind's constraints have it.
  const Vector3d u = a - b, v = m - b, w = u.cross(v);
  if (w.squaredNorm() < 1e-18) return false;
  const Vector3d centre =
      b + (u.squaredNorm() * v - v.squaredNorm() * u).cross(w) / (2 * w.squaredNorm());
  const Vector3d normal = (m - a).cross(b - m).normalized();
  const double radius = (a - centre).norm();
  const Vector3d x = (a - centre) / radius;
  const Vector3d y = normal.cross(x);
  // Going round the normal (right-handed along a, m, b) meets m before b.
  double sweep = std::atan2(y.dot(b - centre), x.dot(b - centre));
  if (sweep <= 0) sweep += 2 * M_PI;
  const int steps = std::max(2, static_cast<int>(std::ceil(sweep / (M_PI / 36))));
  for (int i = 1; i <= steps; ++i) {
    const double t = sweep * i / steps;
    out.push_back(centre + radius * (std::cos(t) * x + std::sin(t) * y));
  }
  return true;
}

// The convex hull of 2-D points (Andrew's monotone chain), counterclockwise.
std::vector<Vector2d> Hull(std::vector<Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  const auto cross = [](const Vector2d& o, const Vector2d& a, const Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

void Polygon(cairo_t* cr, const std::vector<Vector2d>& points, bool closed) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i == 0) {
      cairo_move_to(cr, points[i].x(), points[i].y());
    } else {
      cairo_line_to(cr, points[i].x(), points[i].y());
    }
  }
  if (closed) cairo_close_path(cr);
}

void Disc(cairo_t* cr, const Vector2d& c, double radius) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, c.x(), c.y(), radius, 0, 2 * M_PI);
  cairo_fill(cr);
}

void Ring(cairo_t* cr, const Vector2d& c, double radius) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, c.x(), c.y(), radius, 0, 2 * M_PI);
  cairo_stroke(cr);
}

// An arrowhead at `tip`, pointing from `from`.
void ArrowHead(cairo_t* cr, const Vector2d& from, const Vector2d& tip, double size) {
  Vector2d d = tip - from;
  if (d.norm() < 1e-9) return;
  d.normalize();
  const Vector2d n(-d.y(), d.x());
  const Vector2d a = tip - d * size + n * size * 0.5, b = tip - d * size - n * size * 0.5;
  Polygon(cr, {tip, a, b}, true);
  cairo_fill(cr);
}

void DrawGlyph(cairo_t* cr, const SceneLayout& l, View view, const FixtureGlyph& g,
               const Rgb& colour) {
  const auto at = [&](const Vector3d& local) { return l.Project(view, g.pose * local); };
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  switch (g.shape) {
    case GlyphShape::kCylinder: {
      // The silhouette of a cylinder is the hull of its two end discs.
      std::vector<Vector2d> rim;
      for (int i = 0; i < 32; ++i) {
        const double a = 2 * M_PI * i / 32;
        for (const double z : {-g.length / 2, g.length / 2}) {
          rim.push_back(at(Vector3d(g.radius * std::cos(a), g.radius * std::sin(a), z)));
        }
      }
      const auto hull = Hull(rim);
      SetColour(cr, colour);
      Polygon(cr, hull, true);
      cairo_fill_preserve(cr);
      SetColour(cr, Darker(colour));
      cairo_set_line_width(cr, 1);
      cairo_stroke(cr);
      break;
    }
    case GlyphShape::kBox: {
      std::vector<Vector2d> corners;
      for (int i = 0; i < 8; ++i) {
        corners.push_back(
            at(Vector3d((i & 1 ? 0.5 : -0.5) * g.extent.x(), (i & 2 ? 0.5 : -0.5) * g.extent.y(),
                        (i & 4 ? 0.5 : -0.5) * g.extent.z())));
      }
      const auto hull = Hull(corners);
      // See-through, so that what is inside the box stays visible; the outline is solid.
      cairo_set_source_rgba(cr, colour.r, colour.g, colour.b, 0.3);
      Polygon(cr, hull, true);
      cairo_fill_preserve(cr);
      SetColour(cr, colour);
      cairo_set_line_width(cr, 2);
      cairo_stroke(cr);
      break;
    }
    case GlyphShape::kAxis: {
      SetColour(cr, colour);
      cairo_set_line_width(cr, 3);
      const Vector2d a = at(Vector3d(0, 0, -g.length / 2)), b = at(Vector3d(0, 0, g.length / 2));
      Polygon(cr, {a, b}, false);
      cairo_stroke(cr);
      ArrowHead(cr, a, b, 10);
      // The turn: an arc about the axis from the target (angle 0) to the goal.
      std::vector<Vector2d> arc;
      const int steps = std::max(8, static_cast<int>(std::abs(g.turn_rad) / 0.1));
      for (int i = 0; i <= steps; ++i) {
        const double t = g.turn_rad * i / steps;
        arc.push_back(at(Vector3d(g.radius * std::cos(t), g.radius * std::sin(t), 0)));
      }
      cairo_set_line_width(cr, 2);
      Polygon(cr, arc, false);
      cairo_stroke(cr);
      if (arc.size() >= 2) ArrowHead(cr, arc[arc.size() - 2], arc.back(), 9);
      Disc(cr, at(Vector3d::Zero()), 3);
      break;
    }
    case GlyphShape::kPath: {
      std::vector<Vector2d> line;
      for (const Vector3d& p : PathLine(g)) line.push_back(l.Project(view, p));
      SetColour(cr, colour);
      cairo_set_line_width(cr, 3);
      Polygon(cr, line, g.closed);
      cairo_stroke(cr);
      // A disc on each of the fixture's own points, arc midpoints included.
      for (const Vector3d& p : g.points) Disc(cr, l.Project(view, p), 3.5);
      break;
    }
    case GlyphShape::kPoint:
      SetColour(cr, colour);
      Disc(cr, at(Vector3d::Zero()), 5);
      SetColour(cr, Darker(colour));
      cairo_set_line_width(cr, 1);
      Ring(cr, at(Vector3d::Zero()), 5);
      break;
  }
}

void DrawLegend(cairo_t* cr, const SceneLayout& l, const SceneCounts& counts) {
  double x = SceneLayout::kMargin;
  const double y = l.PanelBottom() + 26;
  const auto swatch = [&](const Rgb& c, const std::string& label) {
    SetColour(cr, c);
    cairo_rectangle(cr, x, y - 10, 14, 12);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, x + 20, y, label, 11);
    cairo_text_extents_t e;
    cairo_text_extents(cr, label.c_str(), &e);
    x += 20 + e.x_advance + 24;
  };
  swatch(Rgb{0.62, 0.62, 0.62}, fmt::format("voxels ({})", counts.voxels));
  if (counts.robots > 0) {
    swatch(RobotColour(RobotPhase::kSegmentStart), "robot at a segment's start");
    swatch(RobotColour(RobotPhase::kSegmentEnd), "robot at a segment's end");
  }
  if (counts.path_points > 0) swatch(GripperPathColour(), "gripper path (o start, * end)");
}

}  // namespace

std::vector<Vector3d> PathLine(const FixtureGlyph& g) {
  std::vector<Vector3d> line;
  if (g.points.empty()) return line;
  const std::set<std::size_t> mids(g.arcs.begin(), g.arcs.end());
  line.push_back(g.points.front());
  std::size_t i = 0;
  while (i + 1 < g.points.size()) {
    if (mids.count(i + 1) > 0 && i + 2 < g.points.size() &&
        SampleArc(g.points[i], g.points[i + 1], g.points[i + 2], line)) {
      i += 2;
    } else {
      line.push_back(g.points[i + 1]);
      i += 1;
    }
  }
  return line;
}

Rgb RobotColour(RobotPhase phase) {
  return phase == RobotPhase::kSegmentStart ? Rgb{0.55, 0.40, 0.20} : Rgb{0.10, 0.15, 0.45};
}

Rgb GripperPathColour() { return {0.85, 0.0, 0.55}; }

SceneLayout::SceneLayout(const SceneModel& model) {
  if (model.region && !model.region->isEmpty()) {
    region_ = *model.region;
  } else {
    for (const Voxel& v : model.voxels) {
      Extend(region_, v.centre - Vector3d::Constant(v.size / 2));
      Extend(region_, v.centre + Vector3d::Constant(v.size / 2));
    }
    for (const FixtureGlyph& g : model.fixtures) {
      for (const Vector3d& p : GlyphPoints(g)) Extend(region_, p);
    }
    for (const RobotDrawing& r : model.robots) {
      for (const auto& [a, b] : r.bones) {
        Extend(region_, a);
        Extend(region_, b);
      }
    }
    for (const Vector3d& p : model.gripper_path) Extend(region_, p);
    if (region_.isEmpty()) region_ = Eigen::AlignedBox3d(Vector3d::Zero(), Vector3d::Zero());
    // Room around everything.
    const Vector3d centre = region_.center();
    const Vector3d half = region_.sizes() * 0.55;
    region_ = Eigen::AlignedBox3d(centre - half, centre + half);
  }
  // A least size, so that a single point is not a whole picture.
  const Vector3d centre = region_.center();
  const Vector3d half = (region_.sizes() / 2).cwiseMax(kMinRegion / 2);
  region_ = Eigen::AlignedBox3d(centre - half, centre + half);
  const Vector3d size = region_.sizes();
  scale_ = kPanel / std::max({size.x(), size.y(), size.z()});
  width_ = static_cast<int>(3 * kMargin + 2 * kPanel);
  height_ = static_cast<int>(kTitleHeight + kPanel + kLegendHeight);
}

double SceneLayout::PanelLeft(View view) const {
  return view == View::kTop ? kMargin : 2 * kMargin + kPanel;
}

Vector2d SceneLayout::Project(View view, const Vector3d& p) const {
  const Vector3d c = region_.center();
  const double u = PanelLeft(view) + kPanel / 2 + (p.x() - c.x()) * scale_;
  const double up = view == View::kTop ? p.y() - c.y() : p.z() - c.z();
  return {u, kTitleHeight + kPanel / 2 - up * scale_};
}

Rgb SceneLayout::VoxelColour(View view, const Vector3d& centre) const {
  // Top: the higher, the darker; side (seen from -y): the nearer, the darker.
  const double t = view == View::kTop
                       ? (centre.z() - region_.min().z()) / std::max(region_.sizes().z(), 1e-9)
                       : (region_.max().y() - centre.y()) / std::max(region_.sizes().y(), 1e-9);
  const double grey = 0.82 - 0.40 * std::clamp(t, 0.0, 1.0);
  return {grey, grey, grey};
}

SceneCounts DrawScene(const SceneModel& model, const std::string& path) {
  const SceneLayout l(model);
  internal::Canvas canvas(path, l.width(), l.height());
  cairo_t* cr = canvas.cr();
  SceneCounts counts;
  std::vector<const Voxel*> voxels;
  for (const Voxel& v : model.voxels) {
    if (l.region().contains(v.centre)) voxels.push_back(&v);
  }
  counts.voxels = static_cast<int>(voxels.size());
  counts.fixtures = static_cast<int>(model.fixtures.size());
  counts.robots = static_cast<int>(model.robots.size());
  counts.path_points = static_cast<int>(model.gripper_path.size());

  cairo_set_source_rgb(cr, 0, 0, 0);
  Text(cr, SceneLayout::kMargin, 22, model.title, 14);
  for (const View view : kViews) {
    const double left = l.PanelLeft(view), top = l.PanelTop();
    cairo_save(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, left, top - 6,
         view == View::kTop ? "top (x right, y up)" : "side, from -y (x right, z up)", 11);
    cairo_set_source_rgb(cr, 0.97, 0.97, 0.97);
    cairo_rectangle(cr, left, top, SceneLayout::kPanel, SceneLayout::kPanel);
    cairo_fill_preserve(cr);
    cairo_clip(cr);
    // Far voxels first, so that the near (or high) ones hide them.
    std::sort(voxels.begin(), voxels.end(), [view](const Voxel* a, const Voxel* b) {
      return view == View::kTop ? a->centre.z() < b->centre.z() : a->centre.y() > b->centre.y();
    });
    for (const Voxel* v : voxels) {
      const Vector2d c = l.Project(view, v->centre);
      const double side = std::max(1.0, v->size * l.scale());
      SetColour(cr, l.VoxelColour(view, v->centre));
      cairo_rectangle(cr, c.x() - side / 2, c.y() - side / 2, side, side);
      cairo_fill(cr);
    }
    for (std::size_t i = 0; i < model.fixtures.size(); ++i) {
      DrawGlyph(cr, l, view, model.fixtures[i], FixtureColour(static_cast<int>(i)));
    }
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (const RobotDrawing& r : model.robots) {
      SetColour(cr, RobotColour(r.phase));
      cairo_set_line_width(cr, 3);
      for (const auto& [a, b] : r.bones) {
        Polygon(cr, {l.Project(view, a), l.Project(view, b)}, false);
        cairo_stroke(cr);
      }
    }
    if (!model.gripper_path.empty()) {
      std::vector<Vector2d> points;
      for (const Vector3d& p : model.gripper_path) points.push_back(l.Project(view, p));
      SetColour(cr, GripperPathColour());
      cairo_set_line_width(cr, 2);
      Polygon(cr, points, false);
      cairo_stroke(cr);
      cairo_set_line_width(cr, 2);
      Ring(cr, points.front(), 5);
      Disc(cr, points.back(), 4);
    }
    if (view == View::kTop) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      for (const FixtureGlyph& g : model.fixtures) {
        const Vector2d c = l.Project(view, g.pose.translation());
        Text(cr, c.x() + 8, c.y() - 8, g.name, 10);
      }
    }
    // A scale bar of a round length (1, 2 or 5 times a power of ten), at most a fifth of the
    // panel.
    const double most = SceneLayout::kPanel / 5 / l.scale();
    const double decade = std::pow(10, std::floor(std::log10(most)));
    const double metres = most >= 5 * decade   ? 5 * decade
                          : most >= 2 * decade ? 2 * decade
                                               : decade;
    const double bar = metres * l.scale();
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_rectangle(cr, left + 10, top + SceneLayout::kPanel - 14, bar, 3);
    cairo_fill(cr);
    TextCentred(cr, left + 10 + bar / 2, top + SceneLayout::kPanel - 20,
                fmt::format("{} m", metres), 10);
    cairo_restore(cr);
    cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, left + 0.5, top + 0.5, SceneLayout::kPanel - 1, SceneLayout::kPanel - 1);
    cairo_stroke(cr);
  }
  DrawLegend(cr, l, counts);
  canvas.Finish();
  return counts;
}

}  // namespace jig::pictures
