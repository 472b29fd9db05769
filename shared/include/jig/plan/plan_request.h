#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace jig::plan {

/** A reference to a named constraint of a fixture: `Fixture.constraint`. */
struct ConstraintRef {
  std::string fixture;
  std::string constraint;
  bool empty() const { return fixture.empty(); }
  std::string ToString() const { return fixture + "." + constraint; }
  /** @throws std::invalid_argument "'X' is not Fixture.constraint". */
  static ConstraintRef Parse(const std::string& text);
};

/** One step of a composite request: move to a goal region, optionally along a
 * constraint manifold. */
struct PlanStep {
  ConstraintRef to;
  ConstraintRef along;  ///< empty: free-space motion
  /** `Plan(along=A.b, to=C.d)` (the paper's syntax). */
  std::string ToString() const;
};

/** A composite plan request. */
struct PlanRequest {
  std::string id;
  std::string operator_name;
  /** The start configuration; nullopt: the robot's current state. */
  std::optional<Eigen::VectorXd> start;
  double time_budget_s = 5.0;
  std::vector<PlanStep> steps;
};

/** Parses the paper's request lines, e.g.
 *   Plan(to=GraspCylinder1.pregrasp)
 *   Plan(along=GraspCylinder1.approach, to=GraspCylinder1.grasp)
 * one per line or separated by ';'. Blank lines and `#` comments are skipped.
 * @throws std::invalid_argument quoting the bad step and saying what is wrong. */
std::vector<PlanStep> ParsePlanSteps(const std::string& text);

}  // namespace jig::plan
