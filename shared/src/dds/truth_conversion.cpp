#include <jig/dds/pose_conversion.h>
#include <jig/dds/truth_conversion.h>

namespace jig::dds {

bool TaskTruthView::TracesComplete() const {
  for (const Object& o : objects) {
    if (o.trace.size() != o.trace_count) return false;
  }
  return true;
}

idl::TaskTruthMsg ToMsg(const TaskTruthView& truth) {
  idl::TaskTruthMsg msg;
  msg.robot(truth.robot);
  msg.stamp_ns(truth.stamp_ns);
  msg.sim_time_s(truth.sim_time_s);
  for (const auto& o : truth.objects) {
    idl::ObjectStateMsg om;
    om.name(o.name);
    om.kind(o.kind);
    om.pose(ToMsg(o.pose));
    om.angles(o.angles);
    for (const Eigen::Vector3d& p : o.trace)
      om.trace().insert(om.trace().end(), {p.x(), p.y(), p.z()});
    om.trace_count(static_cast<std::uint32_t>(o.trace_count));
    msg.objects().push_back(std::move(om));
  }
  return msg;
}

TaskTruthView FromMsg(const idl::TaskTruthMsg& msg) {
  TaskTruthView v;
  v.valid = true;
  v.robot = msg.robot();
  v.stamp_ns = msg.stamp_ns();
  v.sim_time_s = msg.sim_time_s();
  for (const auto& o : msg.objects()) {
    TaskTruthView::Object obj{o.name(),   o.kind(), FromMsg(o.pose()),
                              o.angles(), {},       o.trace_count()};
    for (std::size_t i = 0; i + 2 < o.trace().size(); i += 3) {
      obj.trace.emplace_back(o.trace()[i], o.trace()[i + 1], o.trace()[i + 2]);
    }
    v.objects.push_back(std::move(obj));
  }
  return v;
}

}  // namespace jig::dds
