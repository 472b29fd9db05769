#include <jig/core/frame_ref.h>
#include <jig/core/text.h>

#include <cmath>
#include <stdexcept>

#include "kinds_internal.h"

namespace jig::core::internal {
namespace {

template <typename T>
const T& Get(const Fixture& fixture, const std::string& param) {
  const auto it = fixture.params.find(param);
  const T* value = it == fixture.params.end() ? nullptr : std::get_if<T>(&it->second);
  // KindRegistry::Validate checks presence and type before a kind reads them;
  // a kind asking for a parameter it does not declare is a bug, still not a crash.
  if (value == nullptr) Fail(fixture, "missing parameter '" + param + "'");
  return *value;
}

}  // namespace

std::string Where(const Fixture& fixture) { return fixture.kind + " '" + fixture.name + "': "; }

void Fail(const Fixture& fixture, const std::string& what) {
  throw std::invalid_argument(Where(fixture) + what);
}

double Number(const Fixture& fixture, const std::string& param) {
  return Get<double>(fixture, param);
}
const std::string& Text(const Fixture& fixture, const std::string& param) {
  return Get<std::string>(fixture, param);
}
const Eigen::Vector3d& Vector(const Fixture& fixture, const std::string& param) {
  return Get<Eigen::Vector3d>(fixture, param);
}
const Points& PointList(const Fixture& fixture, const std::string& param) {
  return Get<Points>(fixture, param);
}
const Labels& LabelMap(const Fixture& fixture, const std::string& param) {
  return Get<Labels>(fixture, param);
}
const std::vector<double>& NumberList(const Fixture& fixture, const std::string& param) {
  return Get<std::vector<double>>(fixture, param);
}

void RequirePositive(const Fixture& fixture, const std::string& param) {
  const double value = Number(fixture, param);
  if (!(value > 0)) Fail(fixture, param + " must be > 0 (got " + FormatNumber(value) + ")");
}

void RequireNonNegative(const Fixture& fixture, const std::string& param) {
  const double value = Number(fixture, param);
  if (!(value >= 0)) Fail(fixture, param + " must be >= 0 (got " + FormatNumber(value) + ")");
}

Eigen::Vector3d RequireDirection(const Fixture& fixture, const std::string& param) {
  const Eigen::Vector3d& v = Vector(fixture, param);
  if (!(v.norm() >= 1e-9)) {
    Fail(fixture, param + " must not be zero (got " + FormatVector(v) + ")");
  }
  return v.normalized();
}

ParamSpec NumberSpec(std::string name, double default_value, std::string doc) {
  return ParamSpec{std::move(name), ParamType::kNumber, ParamValue(default_value), std::move(doc)};
}
ParamSpec TextSpec(std::string name, std::string default_value, std::string doc) {
  return ParamSpec{std::move(name), ParamType::kText, ParamValue(std::move(default_value)),
                   std::move(doc)};
}
ParamSpec VectorSpec(std::string name, Eigen::Vector3d default_value, std::string doc) {
  return ParamSpec{std::move(name), ParamType::kVector, ParamValue(default_value), std::move(doc)};
}
ParamSpec PointsSpec(std::string name, Points default_value, std::string doc) {
  return ParamSpec{std::move(name), ParamType::kPoints, ParamValue(std::move(default_value)),
                   std::move(doc)};
}
ParamSpec RequiredSpec(std::string name, ParamType type, std::string doc) {
  return ParamSpec{std::move(name), type, std::nullopt, std::move(doc)};
}

ParamSpec SubjectSpec() {
  return TextSpec("subject", "gripper:right",
                  "what must satisfy the constraints: gripper:<name> or fixture:<name>");
}

void CheckSubject(const Fixture& fixture) {
  const std::string& subject = Text(fixture, "subject");
  const auto colon = subject.find(':');
  const std::string prefix = colon == std::string::npos ? "" : subject.substr(0, colon);
  const std::string name = colon == std::string::npos ? "" : subject.substr(colon + 1);
  if ((prefix != "gripper" && prefix != "fixture") || !IsValidName(name)) {
    Fail(fixture, "subject must be gripper:<name> or fixture:<name> (got \"" + subject + "\")");
  }
  if (prefix == "fixture" && name == fixture.name) {
    Fail(fixture, "subject must not be the fixture itself (got \"" + subject + "\")");
  }
}

Tsr FixedTsr(const Pose& origin, const Pose& offset) {
  Tsr tsr;
  tsr.origin = origin;
  tsr.offset = offset;
  return tsr;
}

void FreeAngle(Tsr* tsr, int i) {
  tsr->bounds(i, 0) = -M_PI;
  tsr->bounds(i, 1) = M_PI;
}

void FreeRotation(Tsr* tsr) {
  for (int i = 3; i < 6; ++i) FreeAngle(tsr, i);
}

Pose IntoSurface() { return Pose::FromXyzRpy(0, 0, 0, M_PI, 0, 0); }

Eigen::Quaterniond RotationWithXAlong(const Eigen::Vector3d& x) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), x).normalized();
}

Eigen::Quaterniond RotationWithZAlong(const Eigen::Vector3d& z) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z).normalized();
}

Constraint MakeConstraint(std::string name, std::string description, Tsr tsr_in_fixture,
                          const ConstraintContext& context, std::string subject, bool usable_along,
                          bool closes_chain) {
  Constraint constraint;
  constraint.name = std::move(name);
  constraint.description = std::move(description);
  constraint.tsr = tsr_in_fixture.InFrame(context.fixture_in_world);
  constraint.subject = std::move(subject);
  constraint.usable_along = usable_along;
  constraint.closes_chain = closes_chain;
  return constraint;
}

}  // namespace jig::core::internal
