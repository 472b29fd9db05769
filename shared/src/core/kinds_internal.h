#pragma once

#include <jig/core/fixture_kind.h>

#include <memory>
#include <string>
#include <vector>

namespace jig::core::internal {

// The common part of every built-in kind: a name, a summary and the specs.
class KindBase : public FixtureKind {
 public:
  KindBase(std::string name, std::string summary, std::vector<ParamSpec> params)
      : name_(std::move(name)), summary_(std::move(summary)), params_(std::move(params)) {}

  const std::string& name() const override { return name_; }
  const std::string& summary() const override { return summary_; }
  const std::vector<ParamSpec>& params() const override { return params_; }

 private:
  std::string name_;
  std::string summary_;
  std::vector<ParamSpec> params_;
};

// "<Kind> '<name>': " for messages about `fixture`.
std::string Where(const Fixture& fixture);
[[noreturn]] void Fail(const Fixture& fixture, const std::string& what);

// Typed reads of a fixture whose params were checked by KindRegistry::Validate.
double Number(const Fixture& fixture, const std::string& param);
const std::string& Text(const Fixture& fixture, const std::string& param);
const Eigen::Vector3d& Vector(const Fixture& fixture, const std::string& param);
const Points& PointList(const Fixture& fixture, const std::string& param);
const Labels& LabelMap(const Fixture& fixture, const std::string& param);
const std::vector<double>& NumberList(const Fixture& fixture, const std::string& param);

// "<param> must be > 0 (got <value>)" and friends.
void RequirePositive(const Fixture& fixture, const std::string& param);
void RequireNonNegative(const Fixture& fixture, const std::string& param);
// The vector must have a norm of at least 1e-9; returns it normalised.
Eigen::Vector3d RequireDirection(const Fixture& fixture, const std::string& param);

// Spec helpers.
ParamSpec NumberSpec(std::string name, double default_value, std::string doc);
ParamSpec TextSpec(std::string name, std::string default_value, std::string doc);
ParamSpec VectorSpec(std::string name, Eigen::Vector3d default_value, std::string doc);
ParamSpec PointsSpec(std::string name, Points default_value, std::string doc);
ParamSpec RequiredSpec(std::string name, ParamType type, std::string doc);

// The `subject` parameter: what must satisfy the constraints, "gripper:<name>"
// or "fixture:<name>" (not the fixture itself).
ParamSpec SubjectSpec();
void CheckSubject(const Fixture& fixture);

// A region with every bound zero (a single pose) and identity origin/offset.
Tsr FixedTsr(const Pose& origin, const Pose& offset = Pose::Identity());
// Leaves angle `i` (3 roll, 4 pitch, 5 yaw) free.
void FreeAngle(Tsr* tsr, int i);
void FreeRotation(Tsr* tsr);

// A tool against a surface: its z axis into the surface (-fixture z).
Pose IntoSurface();

// A rotation whose x axis is `x` (unit).
Eigen::Quaterniond RotationWithXAlong(const Eigen::Vector3d& x);
// A rotation whose z axis is `z` (unit).
Eigen::Quaterniond RotationWithZAlong(const Eigen::Vector3d& z);

Constraint MakeConstraint(std::string name, std::string description, Tsr tsr_in_fixture,
                          const ConstraintContext& context, std::string subject,
                          bool usable_along = false, bool closes_chain = false);

void AddChimpKinds(KindRegistry* registry);
void AddSyntheticKinds(KindRegistry* registry);

}  // namespace jig::core::internal
