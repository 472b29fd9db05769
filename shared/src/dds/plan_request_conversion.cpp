#include <jig/dds/plan_request_conversion.h>

#include <stdexcept>

namespace jig::dds {

idl::PlanRequestMsg ToMsg(const plan::PlanRequest& r) {
  idl::PlanRequestMsg msg;
  msg.id(r.id);
  msg.operator_name(r.operator_name);
  msg.use_current(!r.start.has_value());
  if (r.start) msg.start(std::vector<double>(r.start->data(), r.start->data() + r.start->size()));
  msg.time_budget_s(r.time_budget_s);
  for (const auto& s : r.steps) {
    idl::PlanStepMsg step;
    step.to_fixture(s.to.fixture);
    step.to_constraint(s.to.constraint);
    step.along_fixture(s.along.fixture);
    step.along_constraint(s.along.constraint);
    msg.steps().push_back(step);
  }
  return msg;
}

plan::PlanRequest FromMsg(const idl::PlanRequestMsg& msg) {
  plan::PlanRequest r;
  r.id = msg.id();
  r.operator_name = msg.operator_name();
  if (!msg.use_current()) {
    r.start = Eigen::Map<const Eigen::VectorXd>(msg.start().data(),
                                                static_cast<Eigen::Index>(msg.start().size()));
  }
  r.time_budget_s = msg.time_budget_s();
  for (const auto& s : msg.steps()) {
    if (s.to_fixture().empty() || s.to_constraint().empty()) {
      throw std::invalid_argument("plan request " + msg.id() + ": a step has no to=");
    }
    plan::PlanStep step;
    step.to = {s.to_fixture(), s.to_constraint()};
    step.along = {s.along_fixture(), s.along_constraint()};
    r.steps.push_back(step);
  }
  return r;
}

}  // namespace jig::dds
