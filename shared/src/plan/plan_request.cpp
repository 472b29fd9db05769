#include <jig/core/frame_ref.h>
#include <jig/core/text.h>
#include <jig/plan/plan_request.h>
#include <jig/plan/plan_result.h>

#include <sstream>
#include <stdexcept>

namespace jig::plan {
namespace {

using core::Trim;

PlanStep ParseOne(const std::string& raw) {
  const std::string text = Trim(raw);
  auto bad = [&text](const std::string& why) {
    return std::invalid_argument("bad plan step '" + text + "': " + why);
  };
  if (text.rfind("Plan(", 0) != 0 || text.back() != ')') {
    throw bad(
        "expected Plan(to=Fixture.constraint) or Plan(along=Fixture.constraint, "
        "to=Fixture.constraint)");
  }
  const std::string inner = text.substr(5, text.size() - 6);
  PlanStep step;
  std::stringstream in(inner);
  std::string part;
  while (std::getline(in, part, ',')) {
    part = Trim(part);
    const auto eq = part.find('=');
    if (eq == std::string::npos) throw bad("'" + part + "' is not key=Fixture.constraint");
    const std::string key = Trim(part.substr(0, eq));
    const std::string value = Trim(part.substr(eq + 1));
    ConstraintRef ref;
    try {
      ref = ConstraintRef::Parse(value);
    } catch (const std::invalid_argument& e) {
      throw bad(e.what());
    }
    if (key == "to") {
      if (!step.to.empty()) throw bad("to= is given twice");
      step.to = ref;
    } else if (key == "along") {
      if (!step.along.empty()) throw bad("along= is given twice");
      step.along = ref;
    } else {
      throw bad("unknown key '" + key + "' (use to= and along=)");
    }
  }
  if (step.to.empty()) throw bad("a step needs to=Fixture.constraint");
  return step;
}

}  // namespace

ConstraintRef ConstraintRef::Parse(const std::string& text) {
  const auto dot = text.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == text.size() ||
      text.find('.', dot + 1) != std::string::npos) {
    throw std::invalid_argument("'" + text + "' is not Fixture.constraint");
  }
  ConstraintRef ref{text.substr(0, dot), text.substr(dot + 1)};
  if (!core::IsValidName(ref.fixture)) {
    throw std::invalid_argument("'" + ref.fixture + "' is not a valid fixture name");
  }
  return ref;
}

std::string PlanStep::ToString() const {
  if (along.empty()) return "Plan(to=" + to.ToString() + ")";
  return "Plan(along=" + along.ToString() + ", to=" + to.ToString() + ")";
}

std::vector<PlanStep> ParsePlanSteps(const std::string& text) {
  std::vector<PlanStep> steps;
  std::string current;
  auto flush = [&] {
    std::string t = Trim(current);
    current.clear();
    if (t.empty() || t[0] == '#') return;
    steps.push_back(ParseOne(t));
  };
  for (char c : text) {
    if (c == ';' || c == '\n') {
      flush();
    } else {
      current += c;
    }
  }
  flush();
  if (steps.empty())
    throw std::invalid_argument("a plan request needs at least one Plan(...) step");
  return steps;
}

const char* StatusName(PlanResult::Status status) {
  switch (status) {
    case PlanResult::Status::kSuccess:
      return "success";
    case PlanResult::Status::kInvalidRequest:
      return "invalid_request";
    case PlanResult::Status::kUnknownFixture:
      return "unknown_fixture";
    case PlanResult::Status::kUnknownConstraint:
      return "unknown_constraint";
    case PlanResult::Status::kNotAlong:
      return "not_along";
    case PlanResult::Status::kStartInCollision:
      return "start_in_collision";
    case PlanResult::Status::kUnreachable:
      return "unreachable";
    case PlanResult::Status::kTimeout:
      return "timeout";
    case PlanResult::Status::kBusy:
      return "busy";
    case PlanResult::Status::kNoWorld:
      return "no_world";
  }
  return "unknown";
}

}  // namespace jig::plan
