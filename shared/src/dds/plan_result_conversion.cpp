#include <jig/dds/plan_result_conversion.h>
#include <jig/dds/pose_conversion.h>

#include <stdexcept>

namespace jig::dds {
namespace {

plan::PlanResult::Status StatusFromName(const std::string& name) {
  using S = plan::PlanResult::Status;
  for (S s :
       {S::kSuccess, S::kInvalidRequest, S::kUnknownFixture, S::kUnknownConstraint, S::kNotAlong,
        S::kStartInCollision, S::kUnreachable, S::kTimeout, S::kBusy, S::kNoWorld}) {
    if (name == plan::StatusName(s)) return s;
  }
  throw std::invalid_argument("unknown plan status '" + name + "'");
}

}  // namespace

idl::PlanResultMsg ToMsg(const plan::PlanResult& r) {
  idl::PlanResultMsg msg;
  msg.id(r.id);
  msg.operator_name(r.operator_name);
  msg.status(plan::StatusName(r.status));
  msg.failed_step(r.failed_step);
  msg.reason(r.reason);
  msg.variable_names(r.variable_names);
  msg.planning_time_s(r.planning_time_s);
  for (const auto& seg : r.segments) {
    idl::SegmentMsg s;
    s.step(seg.step);
    s.constraint(seg.constraint);
    s.controller(seg.controller);
    for (const auto& t : seg.tags) {
      idl::FixtureTagMsg tag;
      tag.name(t.name);
      tag.generation(t.generation);
      tag.revision(t.revision);
      tag.world_pose(ToMsg(t.world_pose));
      s.tags().push_back(tag);
    }
    s.times(seg.times);
    for (const auto& w : seg.waypoints)
      s.positions().insert(s.positions().end(), w.data(), w.data() + w.size());
    msg.segments().push_back(s);
  }
  return msg;
}

plan::PlanResult FromMsg(const idl::PlanResultMsg& msg) {
  plan::PlanResult r;
  r.id = msg.id();
  r.operator_name = msg.operator_name();
  r.status = StatusFromName(msg.status());
  r.failed_step = msg.failed_step();
  r.reason = msg.reason();
  r.variable_names = msg.variable_names();
  r.planning_time_s = msg.planning_time_s();
  const std::size_t n = r.variable_names.size();
  for (const auto& s : msg.segments()) {
    plan::Segment seg;
    seg.step = s.step();
    seg.constraint = s.constraint();
    seg.controller = s.controller();
    for (const auto& t : s.tags()) {
      plan::FixtureTag tag{t.name(), t.generation(), t.revision(), FromMsg(t.world_pose())};
      seg.tags.push_back(tag);
    }
    seg.times = s.times();
    if (n == 0 || s.positions().size() != s.times().size() * n) {
      throw std::invalid_argument(
          "plan result " + msg.id() + ": segment " + std::to_string(seg.step) + " has " +
          std::to_string(s.positions().size()) + " positions for " +
          std::to_string(s.times().size()) + " waypoints of " + std::to_string(n) + " joints");
    }
    for (std::size_t i = 0; i < s.times().size(); ++i) {
      seg.waypoints.push_back(Eigen::Map<const Eigen::VectorXd>(s.positions().data() + i * n,
                                                                static_cast<Eigen::Index>(n)));
    }
    r.segments.push_back(seg);
  }
  return r;
}

}  // namespace jig::dds
