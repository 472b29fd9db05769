#include <jig/core/fixture_kind.h>
#include <jig/core/frame_ref.h>
#include <jig/core/text.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kinds_internal.h"

namespace jig::core {
namespace {

using internal::Fail;

constexpr double kPlaneTolerance = 1e-6;  // m

std::string KnownParams(const FixtureKind& kind) {
  std::vector<std::string> names;
  for (const ParamSpec& spec : kind.params()) names.push_back(spec.name);
  std::sort(names.begin(), names.end());
  return Join(names);
}

const ParamSpec* FindSpec(const FixtureKind& kind, const std::string& param) {
  for (const ParamSpec& spec : kind.params()) {
    if (spec.name == param) return &spec;
  }
  return nullptr;
}

bool AllFinite(const ParamValue& value) {
  auto finite = [](const Eigen::Vector3d& v) { return v.allFinite(); };
  switch (TypeOf(value)) {
    case ParamType::kNumber:
      return std::isfinite(std::get<double>(value));
    case ParamType::kText:
      return true;
    case ParamType::kVector:
      return finite(std::get<Eigen::Vector3d>(value));
    case ParamType::kPoints:
      return std::all_of(std::get<Points>(value).begin(), std::get<Points>(value).end(), finite);
    case ParamType::kLabels:
      for (const auto& [label, number] : std::get<Labels>(value)) {
        if (!std::isfinite(number)) return false;
      }
      return true;
    case ParamType::kNumbers:
      for (double number : std::get<std::vector<double>>(value)) {
        if (!std::isfinite(number)) return false;
      }
      return true;
  }
  return false;
}

void ValidateParent(const Fixture& fixture) {
  const FrameRef& parent = fixture.parent;
  if (parent.kind == FrameRef::Kind::kWorld) {
    if (!parent.name.empty()) {
      Fail(fixture, "parent world must have no name (got '" + parent.name + "')");
    }
    return;
  }
  if (!IsValidName(parent.name)) {
    Fail(fixture, "parent " + parent.ToString() + " is not a valid frame ('" + parent.name +
                      "' is not a valid name)");
  }
  if (parent.kind == FrameRef::Kind::kFixture && parent.name == fixture.name) {
    throw std::invalid_argument("fixture '" + fixture.name + "' cannot be its own parent");
  }
}

void ValidatePose(const Fixture& fixture) {
  const Pose& pose = fixture.pose;
  if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite()) {
    const auto& q = pose.orientation;
    Fail(fixture, "pose is not finite (got " + FormatVector(pose.position) + " " +
                      FormatNumber(q.w()) + " " + FormatNumber(q.x()) + " " + FormatNumber(q.y()) +
                      " " + FormatNumber(q.z()) + ")");
  }
  const double norm = pose.orientation.norm();
  if (std::abs(norm - 1.0) > 1e-6) {
    Fail(fixture,
         "pose orientation must be a unit quaternion (got norm " + FormatNumber(norm) + ")");
  }
}

}  // namespace

Pose FixtureKind::SubjectFrame(const Fixture&) const { return Pose::Identity(); }

Eigen::Vector3d FixtureKind::Extent(const Fixture&) const { return Eigen::Vector3d::Zero(); }

const KindRegistry& KindRegistry::Builtin() {
  static const KindRegistry* const registry = [] {
    auto* r = new KindRegistry;
    internal::AddChimpKinds(r);
    internal::AddSyntheticKinds(r);
    return r;
  }();
  return *registry;
}

void KindRegistry::Add(std::unique_ptr<FixtureKind> kind) {
  if (kind == nullptr) throw std::invalid_argument("fixture kind must not be null");
  const std::string name = kind->name();
  if (kinds_.count(name) > 0) {
    throw std::invalid_argument("fixture kind '" + name + "' is already registered");
  }
  kinds_[name] = std::move(kind);
}

const FixtureKind* KindRegistry::Find(const std::string& kind) const {
  const auto it = kinds_.find(kind);
  return it == kinds_.end() ? nullptr : it->second.get();
}

const FixtureKind& KindRegistry::Get(const std::string& kind) const {
  const FixtureKind* found = Find(kind);
  if (found == nullptr) {
    throw std::invalid_argument("unknown fixture kind '" + kind + "' (known: " + Join(Names()) +
                                ")");
  }
  return *found;
}

std::vector<std::string> KindRegistry::Names() const {
  std::vector<std::string> names;
  for (const auto& [name, kind] : kinds_) names.push_back(name);
  return names;
}

void KindRegistry::ApplyParams(Fixture& fixture,
                               const std::map<std::string, std::string>& text_params) const {
  const FixtureKind& kind = Get(fixture.kind);
  // Work on a copy so that a refused edit leaves `fixture` as it was.
  Fixture edited = fixture;
  for (const auto& [param, text] : text_params) {
    const ParamSpec* spec = FindSpec(kind, param);
    if (spec == nullptr) {
      Fail(fixture, "unknown parameter '" + param + "' (known: " + KnownParams(kind) + ")");
    }
    try {
      edited.params[param] = ParseParam(param, spec->type, text);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(internal::Where(fixture) + e.what());
    }
  }
  for (const ParamSpec& spec : kind.params()) {
    if (edited.params.count(spec.name) == 0 && spec.default_value) {
      edited.params[spec.name] = *spec.default_value;
    }
  }
  Validate(edited);
  fixture = std::move(edited);
}

void KindRegistry::Validate(const Fixture& fixture) const {
  CheckName(fixture.name);
  if (fixture.deleted) return;
  const FixtureKind& kind = Get(fixture.kind);
  ValidateParent(fixture);
  ValidatePose(fixture);
  for (const auto& [param, value] : fixture.params) {
    if (FindSpec(kind, param) == nullptr) {
      Fail(fixture, "unknown parameter '" + param + "' (known: " + KnownParams(kind) + ")");
    }
  }
  for (const ParamSpec& spec : kind.params()) {
    const auto it = fixture.params.find(spec.name);
    if (it == fixture.params.end()) Fail(fixture, "missing parameter '" + spec.name + "'");
    if (TypeOf(it->second) != spec.type) {
      Fail(fixture, "parameter '" + spec.name + "' must be a " + ParamTypeName(spec.type) +
                        " (got a " + ParamTypeName(TypeOf(it->second)) + ")");
    }
    if (!AllFinite(it->second)) {
      Fail(fixture,
           "parameter '" + spec.name + "' must be finite (got " + FormatParam(it->second) + ")");
    }
  }
  kind.Validate(fixture);
}

PlaneFit FitPlane(const Points& points) {
  const size_t n = points.size();
  if (n < 3) {
    throw std::invalid_argument("points do not define a plane (" + std::to_string(n) +
                                " points, need at least 3)");
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(n);
  Eigen::MatrixXd centered(n, 3);
  for (size_t i = 0; i < n; ++i) centered.row(i) = (points[i] - centroid).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centered, Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  const double root_n = std::sqrt(static_cast<double>(n));
  // s(k)^2 / n is the mean squared spread along the k-th principal direction.
  if (s(0) / root_n < kPlaneTolerance) {
    throw std::invalid_argument("points do not define a plane (" + std::to_string(n) +
                                " points, coincident within " + FormatNumber(kPlaneTolerance) +
                                " m)");
  }
  if (std::hypot(s(1), s(2)) / root_n < kPlaneTolerance) {
    throw std::invalid_argument("points do not define a plane (" + std::to_string(n) +
                                " points, collinear within " + FormatNumber(kPlaneTolerance) +
                                " m)");
  }
  Eigen::Vector3d normal = svd.matrixV().col(2).normalized();
  // The sign follows the right-hand rule along the order of the points (Newell's
  // polygon normal), so points listed counterclockwise seen from above give an
  // upward normal whatever the SVD returned.
  Eigen::Vector3d newell = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    newell += (points[i] - centroid).cross(points[(i + 1) % n] - centroid);
  }
  double sense = newell.dot(normal);
  if (std::abs(sense) <= 1e-12 * s(0) * s(0)) {
    // The order winds both ways: fall back to the largest component being positive.
    Eigen::Index largest = 0;
    normal.cwiseAbs().maxCoeff(&largest);
    sense = normal(largest);
  }
  if (sense < 0) normal = -normal;
  PlaneFit fit;
  fit.centroid = centroid;
  fit.normal = normal;
  fit.rms = s(2) / root_n;
  return fit;
}

}  // namespace jig::core
