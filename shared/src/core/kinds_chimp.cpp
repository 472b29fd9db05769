// The fixture kinds of the CMU CHIMP DRC Trials system (seeds/001_*).

#include <jig/core/frame_ref.h>
#include <jig/core/text.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kinds_internal.h"

namespace jig::core::internal {
namespace {

constexpr double kTwoPi = 2 * M_PI;
// Lets "360deg" (which may round a hair above 2 pi) count as a full turn.
constexpr double kAngleSlack = 1e-9;
constexpr double kOnPlaneTolerance = 1e-6;  // m

std::string N(double value) { return FormatNumber(value); }

// ---------------------------------------------------------------------------
// GraspCylinder

// The gripper frame at angle 0 about the cylinder axis: on the fixture's +x side,
// z (approach) pointing at the axis (-x), y along the axis (+z), x = y cross z (-y).
Pose GripperAt(double standoff) {
  Eigen::Matrix3d r;
  r.col(0) = -Eigen::Vector3d::UnitY();
  r.col(1) = Eigen::Vector3d::UnitZ();
  r.col(2) = -Eigen::Vector3d::UnitX();
  Pose pose;
  pose.position = Eigen::Vector3d(standoff, 0, 0);
  pose.orientation = Eigen::Quaterniond(r).normalized();
  return pose;
}

class GraspCylinder final : public KindBase {
 public:
  GraspCylinder()
      : KindBase(
            "GraspCylinder",
            "a graspable cylinder (axis = fixture z, centred on the origin) and how a gripper "
            "grasps it",
            {TextSpec("gripper", "right", "the gripper that grasps (subject gripper:<gripper>)"),
             NumberSpec("radius", 0.02, "cylinder radius (m, > 0)"),
             NumberSpec("length", 0.2, "cylinder length along the fixture z axis (m, > 0)"),
             NumberSpec("grasp_offset", 0.0,
                        "distance of the gripper frame from the cylinder axis at grasp (m, >= 0)"),
             NumberSpec("pregrasp_offset", 0.15,
                        "distance of the gripper frame from the cylinder axis at pregrasp (m, > "
                        "grasp_offset and > radius)"),
             NumberSpec("roll_range", 0.0,
                        "allowed rotation of pregrasp/grasp about the cylinder axis, centred on "
                        "the fixture +x side (rad, 0 to 2pi; 2pi = any)"),
             NumberSpec("slide_range", 0.0,
                        "allowed slide of pregrasp/grasp/approach along the axis, as a fraction "
                        "of length centred on the middle (0 to 1)")}) {}

  std::vector<std::string> ConstraintNames(const Fixture&) const override {
    return {"pregrasp", "approach", "grasp"};
  }

  bool graspable() const override { return true; }

  Eigen::Vector3d Extent(const Fixture& f) const override {
    const double diameter = 2 * Number(f, "radius");
    return Eigen::Vector3d(diameter, diameter, Number(f, "length"));
  }

  void Validate(const Fixture& f) const override {
    const std::string& gripper = Text(f, "gripper");
    if (!IsValidName(gripper)) Fail(f, "gripper must be a valid name (got \"" + gripper + "\")");
    RequirePositive(f, "radius");
    RequirePositive(f, "length");
    RequireNonNegative(f, "grasp_offset");
    const double grasp = Number(f, "grasp_offset");
    const double pregrasp = Number(f, "pregrasp_offset");
    if (!(pregrasp > grasp)) {
      Fail(f,
           "pregrasp_offset must be > grasp_offset (" + N(grasp) + ") (got " + N(pregrasp) + ")");
    }
    const double radius = Number(f, "radius");
    if (!(pregrasp > radius)) {
      Fail(f, "pregrasp_offset must be > radius (" + N(radius) + ") (got " + N(pregrasp) + ")");
    }
    const double roll_range = Number(f, "roll_range");
    if (!(roll_range >= 0 && roll_range <= kTwoPi + kAngleSlack)) {
      Fail(f, "roll_range must be in [0, 2pi] (got " + N(roll_range) + ")");
    }
    const double slide_range = Number(f, "slide_range");
    if (!(slide_range >= 0 && slide_range <= 1)) {
      Fail(f, "slide_range must be in [0, 1] (got " + N(slide_range) + ")");
    }
  }

  std::vector<Constraint> Constraints(const Fixture& f,
                                      const ConstraintContext& context) const override {
    const double grasp = Number(f, "grasp_offset");
    const double pregrasp = Number(f, "pregrasp_offset");
    const double half_slide = 0.5 * Number(f, "slide_range") * Number(f, "length");
    const double half_roll = 0.5 * std::min(Number(f, "roll_range"), kTwoPi);
    const std::string subject = "gripper:" + Text(f, "gripper");

    // The region's yaw turns the gripper about the cylinder axis and its z slides
    // it along the axis; the offset puts it at the standoff.
    auto ring = [&](double standoff) {
      Tsr tsr = FixedTsr(Pose::Identity(), GripperAt(standoff));
      tsr.bounds.row(2) << -half_slide, half_slide;
      tsr.bounds.row(5) << -half_roll, half_roll;
      return tsr;
    };
    // A TSR translates before it rotates, so a radial line exists only at one
    // angle: the approach is the straight line at the angle the gripper is at
    // (where it reached the pregrasp ring), clamped to the roll range, else at
    // the nominal angle 0; free to slide along the axis like the others.
    // The angle is read from where the gripper points (at the axis), which holds
    // at any standoff, on the axis too.
    double roll = 0;
    if (context.gripper_in_world && half_roll > 0) {
      const Eigen::Vector3d z =
          (context.fixture_in_world.Inverse() * *context.gripper_in_world).orientation *
          Eigen::Vector3d::UnitZ();
      if (z.head<2>().norm() > 1e-6) {
        roll = std::clamp(std::atan2(-z.y(), -z.x()), -half_roll, half_roll);
      }
    }
    Tsr approach = FixedTsr(Pose::FromXyzRpy(0, 0, 0, 0, 0, roll), GripperAt(grasp));
    approach.bounds.row(0) << 0, pregrasp - grasp;
    approach.bounds.row(2) << -half_slide, half_slide;

    return {
        MakeConstraint("pregrasp", "gripper at the pregrasp standoff, pointing at the axis",
                       ring(pregrasp), context, subject),
        MakeConstraint("approach",
                       "straight line from pregrasp to grasp standoff at the gripper's angle "
                       "about the axis (0 when unknown), pointing at the axis",
                       approach, context, subject, /*usable_along=*/true),
        MakeConstraint("grasp", "gripper at the grasp standoff, pointing at the axis", ring(grasp),
                       context, subject),
    };
  }
};

// ---------------------------------------------------------------------------
// Axis

constexpr const char* kInitialToGoal = "initial_to_goal";

// The axis frame in the fixture frame: origin = center projected on the fitted
// plane, z = plane normal, x towards the first point.
Pose AxisFrame(const Fixture& f) {
  const Points& points = PointList(f, "points");
  PlaneFit fit;
  try {
    fit = FitPlane(points);
  } catch (const std::invalid_argument& e) {
    Fail(f, e.what());
  }
  const Eigen::Vector3d& n = fit.normal;
  const Eigen::Vector3d center = Vector(f, "center");
  const Eigen::Vector3d origin = center - n.dot(center - fit.centroid) * n;
  Eigen::Vector3d x = points[0] - origin;
  x -= n.dot(x) * n;
  // Any x will do when the first point is the center: turns about z do not depend on it.
  x = x.norm() > 1e-9 ? x.normalized() : n.unitOrthogonal();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = n.cross(x);
  r.col(2) = n;
  Pose pose;
  pose.position = origin;
  pose.orientation = Eigen::Quaterniond(r).normalized();
  return pose;
}

class Axis final : public KindBase {
 public:
  Axis()
      : KindBase("Axis",
                 "a rotation axis (valve, door hinge) that turns a target fixture through "
                 "labeled angles",
                 {VectorSpec("center", Eigen::Vector3d::Zero(),
                             "a point on the rotation axis, in the fixture frame (m)"),
                  PointsSpec("points",
                             {Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0.1, 0),
                              Eigen::Vector3d(-0.1, 0, 0)},
                             ">= 3 points on the rotation plane, in the fixture frame (m); the "
                             "axis is the plane normal, right-handed along their order"),
                  ParamSpec{"labels", ParamType::kLabels,
                            ParamValue(Labels{{"min", 0.0}, {"max", M_PI / 2}, {"goal", M_PI / 2}}),
                            "labeled angles about the axis from the target's current pose (rad, "
                            "within [-2pi, 2pi]); goal required; optional min <= 0 <= max bound "
                            "all"},
                  RequiredSpec("target", ParamType::kText,
                               "the fixture the axis turns, e.g. a GraspCylinder (required)")}) {}

  bool turns_subject() const override { return true; }

  std::vector<std::string> ConstraintNames(const Fixture& f) const override {
    std::vector<std::string> names{kInitialToGoal};
    for (const auto& [label, angle] : LabelMap(f, "labels")) names.push_back(label);
    return names;
  }

  void Validate(const Fixture& f) const override {
    AxisFrame(f);  // refuses points that do not define a plane
    const Labels& labels = LabelMap(f, "labels");
    if (labels.count("goal") == 0) {
      Fail(f, "labels must contain goal (got \"" + FormatParam(labels) + "\")");
    }
    if (labels.count(kInitialToGoal) > 0) {
      Fail(f, std::string("label ") + kInitialToGoal +
                  " is reserved for the constraint from 0 to goal");
    }
    for (const auto& [label, angle] : labels) {
      if (std::abs(angle) > kTwoPi + kAngleSlack) {
        Fail(f, "label " + label + " must be within [-2pi, 2pi] (got " + N(angle) + ")");
      }
    }
    double low = -kTwoPi - kAngleSlack;
    double high = kTwoPi + kAngleSlack;
    if (labels.count("min") > 0) {
      low = labels.at("min");
      if (low > 0) Fail(f, "label min must be <= 0, the initial angle (got " + N(low) + ")");
    }
    if (labels.count("max") > 0) {
      high = labels.at("max");
      if (high < 0) Fail(f, "label max must be >= 0, the initial angle (got " + N(high) + ")");
    }
    for (const auto& [label, angle] : labels) {
      if (angle < low || angle > high) {
        Fail(f, "label " + label + " must be within [min, max] = [" + N(low) + ", " + N(high) +
                    "] (got " + N(angle) + ")");
      }
    }
    const std::string& target = Text(f, "target");
    if (!IsValidName(target)) {
      Fail(f, "target must be a valid fixture name (got \"" + target + "\")");
    }
    if (target == f.name) Fail(f, "target must not be the Axis itself (got \"" + target + "\")");
  }

  std::vector<Constraint> Constraints(const Fixture& f,
                                      const ConstraintContext& context) const override {
    const std::string& target = Text(f, "target");
    if (!context.fixture_in_world_of) {
      Fail(f, "cannot resolve target '" + target + "' (no resolver)");
    }
    Pose target_in_world;
    try {
      target_in_world = context.fixture_in_world_of(target);
    } catch (const std::invalid_argument& e) {
      Fail(f, "target '" + target + "': " + e.what());
    }
    const Pose axis = AxisFrame(f);
    const Pose axis_in_world = context.fixture_in_world * axis;
    // The target rides rigidly on the region frame as it turns about z.
    const Pose offset = axis_in_world.Inverse() * target_in_world;
    const std::string subject = "fixture:" + target;
    const Labels& labels = LabelMap(f, "labels");
    const double goal = labels.at("goal");

    std::vector<Constraint> constraints;
    Tsr turn = FixedTsr(axis, offset);
    turn.bounds.row(5) << std::min(0.0, goal), std::max(0.0, goal);
    constraints.push_back(MakeConstraint(kInitialToGoal,
                                         "the target turning about the axis from 0 to goal", turn,
                                         context, subject, /*usable_along=*/true,
                                         /*closes_chain=*/true));
    for (const auto& [label, angle] : labels) {
      Tsr at = FixedTsr(axis, offset);
      at.bounds.row(5) << angle, angle;
      constraints.push_back(
          MakeConstraint(label, "the target turned to " + label + " (" + N(angle) + " rad)", at,
                         context, subject));
    }
    return constraints;
  }
};

// ---------------------------------------------------------------------------
// PlanarPath

// Segment k of a polyline: origin at its start, x along it, z = fixture z.
Tsr SegmentTsr(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Pose& offset) {
  const Eigen::Vector3d d = b - a;
  Tsr tsr = FixedTsr(Pose::FromXyzRpy(a.x(), a.y(), a.z(), 0, 0, std::atan2(d.y(), d.x())), offset);
  tsr.bounds.row(0) << 0, std::hypot(d.x(), d.y());
  return tsr;
}

class PlanarPath final : public KindBase {
 public:
  PlanarPath()
      : KindBase(
            "PlanarPath",
            "a path of line segments on a surface (the fixture's xy plane), e.g. a wall cut; "
            "vertexK is the tool at point K, the goal of a move along the segment to it",
            {PointsSpec("points",
                        {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.2, 0, 0),
                         Eigen::Vector3d(0.1, 0.2, 0)},
                        ">= 2 vertices in the fixture's xy plane (m, z = 0)"),
             NumberSpec("closed", 1, "1: a segment joins the last point to the first; 0: open"),
             SubjectSpec()}) {}

  bool follows_at_tool_depth() const override { return true; }

  std::vector<std::string> ConstraintNames(const Fixture& f) const override {
    std::vector<std::string> names{"start"};
    for (size_t k = 0; k < SegmentCount(f); ++k) names.push_back("segment" + std::to_string(k));
    const size_t n = PointList(f, "points").size();
    for (size_t k = 0; k < n; ++k) names.push_back("vertex" + std::to_string(k));
    names.push_back("end");
    return names;
  }

  void Validate(const Fixture& f) const override {
    const Points& points = PointList(f, "points");
    const double closed = Number(f, "closed");
    if (closed != 0 && closed != 1) Fail(f, "closed must be 0 or 1 (got " + N(closed) + ")");
    if (points.size() < 2) {
      Fail(f, "points must have at least 2 points (got " + std::to_string(points.size()) + ")");
    }
    if (closed == 1 && points.size() < 3) {
      Fail(f, "a closed path needs at least 3 points (got " + std::to_string(points.size()) + ")");
    }
    for (size_t i = 0; i < points.size(); ++i) {
      if (std::abs(points[i].z()) > kOnPlaneTolerance) {
        Fail(f, "point " + std::to_string(i) + " is " + N(points[i].z()) +
                    " m off the fixture's xy plane (z must be 0 within 1e-06 m)");
      }
    }
    for (size_t k = 0; k < SegmentCount(f); ++k) {
      const size_t next = (k + 1) % points.size();
      if ((points[next] - points[k]).head<2>().norm() < 1e-9) {
        Fail(f, "points " + std::to_string(k) + " and " + std::to_string(next) +
                    " coincide (segment " + std::to_string(k) + " would have zero length)");
      }
    }
    CheckSubject(f);
  }

  std::vector<Constraint> Constraints(const Fixture& f,
                                      const ConstraintContext& context) const override {
    const Points& points = PointList(f, "points");
    const std::string& subject = Text(f, "subject");
    auto at = [&](const Eigen::Vector3d& p) {
      Tsr tsr = FixedTsr(Pose::FromXyzRpy(p.x(), p.y(), 0, 0, 0, 0), IntoSurface());
      FreeAngle(&tsr, 5);
      return tsr;
    };
    std::vector<Constraint> constraints;
    constraints.push_back(MakeConstraint("start", "tool at the first point, into the surface",
                                         at(points[0]), context, subject));
    const size_t count = SegmentCount(f);
    for (size_t k = 0; k < count; ++k) {
      const size_t next = (k + 1) % points.size();
      Tsr tsr = SegmentTsr(Eigen::Vector3d(points[k].x(), points[k].y(), 0),
                           Eigen::Vector3d(points[next].x(), points[next].y(), 0), IntoSurface());
      FreeAngle(&tsr, 5);
      constraints.push_back(MakeConstraint(
          "segment" + std::to_string(k),
          "tool along the segment from point " + std::to_string(k) + " to " + std::to_string(next),
          tsr, context, subject, /*usable_along=*/true));
    }
    // The goals of a cut along the segments: Plan(along=P.segment0, to=P.vertex1).
    for (size_t k = 0; k < points.size(); ++k) {
      constraints.push_back(MakeConstraint(
          "vertex" + std::to_string(k),
          "tool at point " + std::to_string(k) + ", into the surface (the goal of along=segment" +
              std::to_string((k + points.size() - 1) % points.size()) + ")",
          at(points[k]), context, subject));
    }
    const Eigen::Vector3d& last = count == points.size() ? points[0] : points.back();
    constraints.push_back(
        MakeConstraint("end", "tool at the end of the path", at(last), context, subject));
    return constraints;
  }

 private:
  static size_t SegmentCount(const Fixture& f) {
    const size_t n = PointList(f, "points").size();
    if (n < 2) return 0;
    return Number(f, "closed") == 1 ? n : n - 1;
  }
};

// ---------------------------------------------------------------------------
// Vector

class VectorKind final : public KindBase {
 public:
  VectorKind()
      : KindBase("Vector",
                 "a straight motion (e.g. a liftoff) from the fixture origin along a direction, "
                 "keeping the fixture's orientation",
                 {VectorSpec("direction", Eigen::Vector3d::UnitZ(),
                             "direction of motion in the fixture frame (normalised; not zero)"),
                  NumberSpec("distance", 0.1, "length of the motion (m, > 0)"), SubjectSpec()}) {}

  std::vector<std::string> ConstraintNames(const Fixture&) const override {
    return {"start", "along", "end"};
  }

  bool anchored_at_subject() const override { return true; }

  void Validate(const Fixture& f) const override {
    RequireDirection(f, "direction");
    RequirePositive(f, "distance");
    CheckSubject(f);
  }

  std::vector<Constraint> Constraints(const Fixture& f,
                                      const ConstraintContext& context) const override {
    const Eigen::Vector3d direction = RequireDirection(f, "direction");
    const double distance = Number(f, "distance");
    const std::string& subject = Text(f, "subject");
    // The region's x runs along the direction; the offset undoes its rotation so
    // the subject keeps the fixture's orientation.
    Pose along_frame;
    along_frame.orientation = RotationWithXAlong(direction);
    const Pose offset = along_frame.Inverse();
    auto region = [&](double from, double to) {
      Tsr tsr = FixedTsr(along_frame, offset);
      tsr.bounds.row(0) << from, to;
      return tsr;
    };
    return {
        MakeConstraint("start", "subject at the fixture frame", region(0, 0), context, subject),
        MakeConstraint("along", "subject on the line from start to end, same orientation",
                       region(0, distance), context, subject, /*usable_along=*/true),
        MakeConstraint("end", "subject moved by distance along direction",
                       region(distance, distance), context, subject),
    };
  }
};

// ---------------------------------------------------------------------------
// Box

class Box final : public KindBase {
 public:
  Box()
      : KindBase("Box", "a volume centred on the fixture origin (e.g. a tool held in the hand)",
                 {VectorSpec("size", Eigen::Vector3d(0.1, 0.1, 0.1),
                             "edge lengths along the fixture x y z (m, each > 0)"),
                  SubjectSpec()}) {}

  std::vector<std::string> ConstraintNames(const Fixture&) const override { return {"inside"}; }

  bool solid() const override { return true; }
  Eigen::Vector3d Extent(const Fixture& f) const override { return Vector(f, "size"); }

  void Validate(const Fixture& f) const override {
    const Eigen::Vector3d& size = Vector(f, "size");
    if (!(size.minCoeff() > 0)) {
      Fail(f, "size must be > 0 in every coordinate (got " + FormatVector(size) + ")");
    }
    CheckSubject(f);
  }

  std::vector<Constraint> Constraints(const Fixture& f,
                                      const ConstraintContext& context) const override {
    const Eigen::Vector3d half = 0.5 * Vector(f, "size");
    Tsr tsr = FixedTsr(Pose::Identity());
    for (int i = 0; i < 3; ++i) tsr.bounds.row(i) << -half[i], half[i];
    FreeRotation(&tsr);
    return {MakeConstraint("inside", "subject's origin inside the box, any orientation", tsr,
                           context, Text(f, "subject"), /*usable_along=*/true)};
  }
};

// ---------------------------------------------------------------------------
// RotaryCutTool

class RotaryCutTool final : public KindBase {
 public:
  RotaryCutTool()
      : KindBase(
            "RotaryCutTool",
            "a spinning cutting bit (drill) from the fixture origin along axis; usually "
            "parented to a gripper link",
            // No radius: the path is the bit's centre line and the bit is not
            // collision checked (it is in the surface while it cuts), so nothing
            // would read one.
            {NumberSpec("length", 0.05, "bit length from the fixture origin to the tip (m, > 0)"),
             NumberSpec("depth", 0.01,
                        "how deep the bit cuts past the surface: a path it follows is no "
                        "deeper (m, >= 0)"),
             VectorSpec("axis", Eigen::Vector3d::UnitZ(),
                        "bit axis in the fixture frame (normalised; not zero)")}) {}

  std::vector<std::string> ConstraintNames(const Fixture&) const override { return {"tip"}; }

  Pose SubjectFrame(const Fixture& f) const override { return Tip(f); }

  std::optional<double> CutDepth(const Fixture& f) const override { return Number(f, "depth"); }

  void Validate(const Fixture& f) const override {
    RequirePositive(f, "length");
    RequireNonNegative(f, "depth");
    RequireDirection(f, "axis");
  }

  std::vector<Constraint> Constraints(const Fixture& f,
                                      const ConstraintContext& context) const override {
    Tsr at_tip = FixedTsr(Tip(f));
    FreeAngle(&at_tip, 5);  // the bit spins
    return {MakeConstraint("tip",
                           "the cutting tip frame (z along the bit, any spin); other fixtures "
                           "name it as subject fixture:" +
                               f.name,
                           at_tip, context, "fixture:" + f.name)};
  }

 private:
  // The cutting tip in the fixture frame: z along the bit.
  static Pose Tip(const Fixture& f) {
    const Eigen::Vector3d axis = RequireDirection(f, "axis");
    Pose tip;
    tip.position = Number(f, "length") * axis;
    tip.orientation = RotationWithZAlong(axis);
    return tip;
  }
};

}  // namespace

void AddChimpKinds(KindRegistry* registry) {
  registry->Add(std::make_unique<GraspCylinder>());
  registry->Add(std::make_unique<Axis>());
  registry->Add(std::make_unique<PlanarPath>());
  registry->Add(std::make_unique<VectorKind>());
  registry->Add(std::make_unique<Box>());
  registry->Add(std::make_unique<RotaryCutTool>());
}

}  // namespace jig::core::internal
