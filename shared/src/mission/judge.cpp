#include <jig/mission/judge.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace jig::mission {

namespace {

std::string Fixed(double v, int digits = 1) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

double Deg(double rad) { return rad * 180 / M_PI; }

// Distance from p to the segment ab (2-D, the wall's plane).
double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t =
      ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

Judge::Judge(const Scenario& scenario, const world::Scene& scene) : rules_(scenario.scores) {
  auto true_pose = [&](const world::SceneObject& o) {
    core::Pose p = o.pose;
    for (const auto& [name, error] : scenario.model_errors) {
      if (name == o.name) p = p * error;
    }
    return p;
  };
  for (ScoreRule& r : rules_) {
    if (r.kind == ScoreRule::Kind::kThrough) {
      const world::SceneObject* d = scene.Find(r.doorway);
      if (!d || (d->type != "doorway" && d->type != "door")) {
        throw std::invalid_argument("score '" + r.label + "': the scene has no doorway or door '" +
                                    r.doorway + "'");
      }
      if (d->type == "door") {
        // The door's opening: its frame is at the panel's bottom centre, the
        // opening's plane its x = 0 (the truth: the frame stands where the door does).
        const Eigen::Vector3d size = d->Vector("size");
        const core::Pose centre = true_pose(*d) * core::Pose{Eigen::Vector3d(0, 0, size.z() / 2),
                                                             Eigen::Quaterniond::Identity()};
        doorways_[r.doorway] = {centre, size, d->name};
      } else {
        if (r.min != 0) {
          throw std::invalid_argument("score '" + r.label + "': min= needs a door ('" + r.doorway +
                                      "' is a doorway, which has no leaf)");
        }
        doorways_[r.doorway] = {d->pose, d->Vector("size"), ""};
      }
      driven_through_[r.label] = false;
      open_at_crossing_[r.label] = -std::numeric_limits<double>::infinity();
      continue;
    }
    if (r.kind == ScoreRule::Kind::kPast || r.kind == ScoreRule::Kind::kTouch ||
        r.kind == ScoreRule::Kind::kThreaded) {
      const world::SceneObject* o = scene.Find(r.object);
      if (!o) {
        throw std::invalid_argument("score '" + r.label + "': the scene has no object '" +
                                    r.object + "'");
      }
      const world::SceneObject* t = scene.Find(r.target);
      if (r.kind == ScoreRule::Kind::kPast) {
        if (!t || t->type != "marker") {
          throw std::invalid_argument("score '" + r.label + "': the scene has no marker '" +
                                      r.target + "'");
        }
        markers_[r.target] = {t->pose, t->Vector("size"), ""};
        carried_past_[r.label] = false;
        continue;
      }
      if (o->type != "hose") {
        throw std::invalid_argument("score '" + r.label + "': '" + r.object + "' is a " + o->type +
                                    ", not a hose");
      }
      if (!t || t->type != "wye") {
        throw std::invalid_argument("score '" + r.label + "': the scene has no wye '" + r.target +
                                    "'");
      }
      wyes_[r.target] = true_pose(*t);
      coupling_half_lengths_[r.object] = o->Number("coupling_length") / 2;
      if (r.kind == ScoreRule::Kind::kTouch) {
        closest_[r.label] = std::numeric_limits<double>::infinity();
      }
      continue;
    }
    if (r.kind == ScoreRule::Kind::kInZone && r.objects.empty()) r.objects = {r.object};
    for (const std::string& name :
         r.kind == ScoreRule::Kind::kInZone ? r.objects : std::vector<std::string>{r.object}) {
      if (!scene.Find(name))
        throw std::invalid_argument("score '" + r.label + "': the scene has no object '" + name +
                                    "'");
    }
    const world::SceneObject* o =
        scene.Find(r.kind == ScoreRule::Kind::kInZone ? r.objects[0] : r.object);
    if (r.kind == ScoreRule::Kind::kInZone) {
      const world::SceneObject* z = scene.Find(r.zone);
      if (!z || z->type != "drop_zone") {
        throw std::invalid_argument("score '" + r.label + "': the scene has no drop_zone '" +
                                    r.zone + "'");
      }
      zones_[r.zone] = {z->pose, z->Vector("size")};
    }
    if (r.kind == ScoreRule::Kind::kCutEdge) {
      if (!o->Has("cut")) {
        throw std::invalid_argument("score '" + r.label + "': '" + r.object +
                                    "' has no cut= polygon");
      }
      if (!polygons_.count(r.object)) {
        const std::vector<Eigen::Vector3d>& poly = o->PointList("cut");
        if (poly.size() < 2) {
          throw std::invalid_argument("score '" + r.label + "': the cut polygon of '" + r.object +
                                      "' has " + std::to_string(poly.size()) + " vertices");
        }
        polygons_[r.object] = poly;
        wall_poses_[r.object] = true_pose(*o);
      }
      if (r.edge >= static_cast<int>(polygons_[r.object].size())) {
        throw std::invalid_argument("score '" + r.label + "': the cut polygon of '" + r.object +
                                    "' has " + std::to_string(polygons_[r.object].size()) +
                                    " edges (got edge=" + std::to_string(r.edge) + ")");
      }
    }
  }
}

void Judge::Observe(const std::vector<ObjectTruth>& objects) {
  auto hinge_angle = [&](const std::string& door) {
    for (const ObjectTruth& o : objects) {
      if (o.name == door && !o.angles.empty()) return o.angles[0];
    }
    return -std::numeric_limits<double>::infinity();
  };
  for (const ObjectTruth& o : objects) {
    if (o.name == "robot" && o.kind == "robot") {
      // Through a doorway: the base's centre crossed the opening's plane (its
      // x = 0) between two observations, within the opening's width and height.
      const Eigen::Vector3d now = o.pose.position;
      if (last_robot_) {
        for (const ScoreRule& r : rules_) {
          if (r.kind != ScoreRule::Kind::kThrough) continue;
          const Zone& d = doorways_.at(r.doorway);
          const Eigen::Vector3d a = d.pose.Inverse() * *last_robot_, b = d.pose.Inverse() * now;
          if ((a.x() < 0) == (b.x() < 0) || a.x() == b.x()) continue;
          const Eigen::Vector3d at = a + (b - a) * (-a.x() / (b.x() - a.x()));
          // The base's centre is at the floor: a door's opening starts there.
          if (std::abs(at.y()) <= d.size.y() / 2 && std::abs(at.z()) <= d.size.z() / 2 + 1e-6) {
            driven_through_[r.label] = true;
            if (!d.door.empty()) {
              double& open = open_at_crossing_[r.label];
              open = std::max(open, hinge_angle(d.door));
            }
          }
        }
      }
      last_robot_ = now;
      continue;
    }
    for (const ScoreRule& r : rules_) {
      if (r.object != o.name) continue;
      if (r.kind == ScoreRule::Kind::kTouch) {
        closest_[r.label] = std::min(closest_[r.label], FaceDistance(r, o));
      } else if (r.kind == ScoreRule::Kind::kPast) {
        // Past the marker: its position crossed the marker's plane (x = 0) between
        // two observations, within the marker's width.
        const auto last = last_positions_.find(o.name);
        if (last == last_positions_.end()) continue;
        const Zone& m = markers_.at(r.target);
        const Eigen::Vector3d a = m.pose.Inverse() * last->second;
        const Eigen::Vector3d b = m.pose.Inverse() * o.pose.position;
        if ((a.x() < 0) == (b.x() < 0) || a.x() == b.x()) continue;
        const Eigen::Vector3d at = a + (b - a) * (-a.x() / (b.x() - a.x()));
        if (std::abs(at.y()) <= m.size.y() / 2) carried_past_[r.label] = true;
      }
    }
    last_positions_[o.name] = o.pose.position;
    std::vector<double>& m = max_angles_[o.name];
    if (m.size() < o.angles.size())
      m.resize(o.angles.size(), -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < o.angles.size(); ++i) m[i] = std::max(m[i], o.angles[i]);
  }
}

ScoreSheet Judge::Score(const std::vector<ObjectTruth>& final) const {
  ScoreSheet sheet;
  for (const ScoreRule& r : rules_) {
    SubtaskScore s;
    if (r.kind == ScoreRule::Kind::kThrough) {
      s = Through(r);
    } else if (r.kind == ScoreRule::Kind::kInZone && r.objects.size() > 1) {
      s = Count(r, final);
    } else {
      const ObjectTruth* truth = nullptr;
      for (const ObjectTruth& o : final) {
        if (o.name == r.object) truth = &o;
      }
      s = ScoreOne(r, truth);
    }
    sheet.points += s.points;
    sheet.max_points += s.max_points;
    sheet.subtasks.push_back(std::move(s));
  }
  return sheet;
}

bool Judge::InZone(const ScoreRule& r, const ObjectTruth& truth) const {
  const Zone& z = zones_.at(r.zone);
  const Eigen::Vector3d local = z.pose.Inverse() * truth.pose.position;
  return std::abs(local.x()) <= z.size.x() / 2 && std::abs(local.y()) <= z.size.y() / 2 &&
         local.z() <= z.size.z() / 2 + 0.3;
}

SubtaskScore Judge::Count(const ScoreRule& r, const std::vector<ObjectTruth>& final) const {
  const int needed = r.count > 0 ? r.count : static_cast<int>(r.objects.size());
  SubtaskScore s{r.label, 0, r.points, ""};
  int inside = 0;
  std::vector<std::string> missing;
  for (const std::string& name : r.objects) {
    const ObjectTruth* truth = nullptr;
    for (const ObjectTruth& o : final) {
      if (o.name == name) truth = &o;
    }
    if (truth != nullptr && InZone(r, *truth)) {
      ++inside;
    } else if (truth != nullptr) {
      const Eigen::Vector3d& p = truth->pose.position;
      missing.push_back(name + " at " + Fixed(p.x(), 2) + " " + Fixed(p.y(), 2) + " " +
                        Fixed(p.z(), 2));
    } else {
      missing.push_back(name + " (not reported)");
    }
  }
  s.points = inside >= needed ? r.points : 0;
  s.detail = std::to_string(inside) + " of " + std::to_string(r.objects.size()) + " inside '" +
             r.zone + "' (needs " + std::to_string(needed) + ")";
  if (!missing.empty() && inside < needed) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    s.detail += "; not in it: " + list;
  }
  return s;
}

SubtaskScore Judge::Through(const ScoreRule& r) const {
  SubtaskScore s{r.label, 0, r.points, ""};
  const bool crossed = driven_through_.at(r.label);
  const Zone& d = doorways_.at(r.doorway);
  if (d.door.empty() || !crossed) {
    s.points = crossed ? r.points : 0;
    s.detail =
        std::string(crossed ? "drove through '" : "did not drive through '") + r.doorway + "'";
    if (!crossed && !last_robot_) s.detail += " (no robot position was seen)";
    return s;
  }
  // Through a door: it must have been open as far as the rule says when the base crossed.
  const double open = open_at_crossing_.at(r.label);
  const bool passed = open >= r.min - 1e-9;
  s.points = passed ? r.points : 0;
  s.detail = "drove through '" + r.doorway + "' with it open " +
             (std::isfinite(open) ? Fixed(Deg(open)) : std::string("?")) + " deg (needs " +
             Fixed(Deg(r.min)) + ")";
  return s;
}

double Judge::FaceDistance(const ScoreRule& r, const ObjectTruth& hose) const {
  const double c = coupling_half_lengths_.at(r.object);
  const Eigen::Vector3d face =
      wyes_.at(r.target).Inverse() * (hose.pose * Eigen::Vector3d(0, 0, c));
  // On the inlet is from its face (z = 0) to a coupling's length over it.
  const double axial = std::max(0.0, -face.z()) + std::max(0.0, face.z() - 2 * c);
  return std::hypot(face.head<2>().norm(), axial);
}

SubtaskScore Judge::ScoreOne(const ScoreRule& r, const ObjectTruth* truth) const {
  SubtaskScore s{r.label, 0, r.points, ""};
  if (!truth) {
    s.detail = "the simulator reported no object '" + r.object + "'";
    return s;
  }
  switch (r.kind) {
    case ScoreRule::Kind::kAngle: {
      double angle = std::numeric_limits<double>::quiet_NaN();
      if (r.at_max) {
        auto it = max_angles_.find(r.object);
        if (it != max_angles_.end() && r.joint < static_cast<int>(it->second.size()))
          angle = it->second[r.joint];
      } else if (r.joint < static_cast<int>(truth->angles.size())) {
        angle = truth->angles[r.joint];
      }
      if (std::isnan(angle)) {
        s.detail = "'" + r.object + "' has no joint " + std::to_string(r.joint);
        return s;
      }
      const bool ok = angle >= r.min - 1e-9;
      s.points = ok ? r.points : 0;
      s.detail = std::string(r.at_max ? "turned at most " : "turned ") + Fixed(Deg(angle)) +
                 " deg (needs " + Fixed(Deg(r.min)) + ")";
      return s;
    }
    case ScoreRule::Kind::kInZone: {
      const bool inside = InZone(r, *truth);
      s.points = inside ? r.points : 0;
      s.detail = "at " + Fixed(truth->pose.position.x(), 2) + " " +
                 Fixed(truth->pose.position.y(), 2) + " " + Fixed(truth->pose.position.z(), 2) +
                 (inside ? ", inside '" : ", outside '") + r.zone + "'";
      return s;
    }
    case ScoreRule::Kind::kCutEdge: {
      const std::vector<Eigen::Vector3d>& poly = polygons_.at(r.object);
      const core::Pose wall = wall_poses_.at(r.object);
      // The wall's plane is its local y-z; the cut depth (x) does not matter here.
      auto plane = [](const Eigen::Vector3d& p) { return Eigen::Vector2d(p.y(), p.z()); };
      std::vector<Eigen::Vector2d> trace;
      for (const Eigen::Vector3d& p : truth->trace) trace.push_back(plane(wall.Inverse() * p));
      const std::size_t n = poly.size();
      const Eigen::Vector2d a = plane(poly[r.edge]), b = plane(poly[(r.edge + 1) % n]);
      // Coverage: samples every 5 mm along the edge with a trace point within tolerance.
      const int samples = std::max(2, static_cast<int>(std::ceil((b - a).norm() / 0.005)) + 1);
      int covered = 0;
      double worst = 0;
      for (int i = 0; i < samples; ++i) {
        const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(i) / (samples - 1));
        double best = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector2d& p : trace) best = std::min(best, (p - q).norm());
        worst = std::max(worst, best);
        if (best <= r.tolerance) ++covered;
      }
      // Damage: trace points nearest this edge but farther than twice the
      // tolerance from the outline ("without damaging the wall outside the lines").
      int damage = 0;
      for (const Eigen::Vector2d& p : trace) {
        double nearest = std::numeric_limits<double>::infinity();
        std::size_t nearest_edge = 0;
        for (std::size_t e = 0; e < n; ++e) {
          const double d = SegmentDistance(p, plane(poly[e]), plane(poly[(e + 1) % n]));
          if (d < nearest) {
            nearest = d;
            nearest_edge = e;
          }
        }
        if (nearest_edge == static_cast<std::size_t>(r.edge) && nearest > 2 * r.tolerance) ++damage;
      }
      const double coverage = static_cast<double>(covered) / samples;
      const bool ok = coverage >= 0.95 && damage == 0;
      s.points = ok ? r.points : 0;
      s.detail = Fixed(100 * coverage, 0) + "% of the edge cut within " +
                 Fixed(r.tolerance * 100, 1) + " cm (farthest " +
                 (trace.empty() ? std::string("-") : Fixed(worst * 100, 1) + " cm") + "), " +
                 (damage == 0 ? std::string("no damage beside it")
                              : std::to_string(damage) + " cut points beside it (damage)");
      return s;
    }
    case ScoreRule::Kind::kThrough:
      return Through(r);
    case ScoreRule::Kind::kPast: {
      const bool past = carried_past_.at(r.label);
      s.points = past ? r.points : 0;
      s.detail =
          "'" + r.object + "' " + (past ? "carried past '" : "never crossed '") + r.target + "'";
      return s;
    }
    case ScoreRule::Kind::kTouch: {
      const double closest = std::min(closest_.at(r.label), FaceDistance(r, *truth));
      const bool touched = closest <= r.tolerance + 1e-9;
      s.points = touched ? r.points : 0;
      s.detail = "the coupling came within " + Fixed(closest * 100, 1) + " cm of '" + r.target +
                 "' (needs " + Fixed(r.tolerance * 100, 1) + ")";
      return s;
    }
    case ScoreRule::Kind::kThreaded: {
      // Seated: the simulator reports the thread's angle; it sits on this wye's inlet.
      const bool seated = !truth->angles.empty() && FaceDistance(r, *truth) <= 0.03;
      if (!seated) {
        s.detail = "'" + r.object + "' is not threaded onto '" + r.target + "'";
        return s;
      }
      const double angle = truth->angles[0];
      s.points = angle >= r.min - 1e-9 ? r.points : 0;
      s.detail = "turned " + Fixed(Deg(angle)) + " deg onto '" + r.target + "' (needs " +
                 Fixed(Deg(r.min)) + ")";
      return s;
    }
  }
  return s;
}

}  // namespace jig::mission
