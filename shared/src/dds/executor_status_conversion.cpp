#include <fmt/format.h>
#include <jig/dds/executor_status_conversion.h>

#include <stdexcept>

namespace jig::dds {

idl::ExecutorStatusMsg ToMsg(const ExecutorStatusView& s) {
  idl::ExecutorStatusMsg msg;
  msg.robot(s.robot);
  msg.stamp_ns(s.stamp_ns);
  msg.mode(s.mode);
  msg.state(s.state);
  msg.current_segment(s.current_segment);
  msg.queue(s.queue);
  msg.last_stop_reason(s.last_stop_reason);
  msg.event_count(s.event_count);
  for (const auto& e : s.recent_events) {
    idl::ExecutorEventMsg m;
    m.stamp_ns(e.stamp_ns);
    m.sim_time_s(e.sim_time_s);
    m.type(e.type);
    m.segment(e.segment);
    m.detail(e.detail);
    m.command(e.command);
    m.operator_name(e.operator_name);
    m.plan_id(e.plan_id);
    m.step(e.step);
    m.delay_ms(e.delay_ms);
    msg.recent_events().push_back(std::move(m));
  }
  return msg;
}

ExecutorStatusView FromMsg(const idl::ExecutorStatusMsg& msg) {
  if (msg.recent_events().size() > msg.event_count()) {
    throw std::invalid_argument(fmt::format("executor status has {} recent events of {} events",
                                            msg.recent_events().size(), msg.event_count()));
  }
  ExecutorStatusView s;
  s.valid = true;
  s.robot = msg.robot();
  s.stamp_ns = msg.stamp_ns();
  s.mode = msg.mode();
  s.state = msg.state();
  s.current_segment = msg.current_segment();
  s.queue = msg.queue();
  s.last_stop_reason = msg.last_stop_reason();
  s.event_count = msg.event_count();
  const std::uint64_t first = msg.event_count() - msg.recent_events().size();
  for (std::size_t i = 0; i < msg.recent_events().size(); ++i) {
    const auto& e = msg.recent_events()[i];
    s.recent_events.push_back({first + i, e.stamp_ns(), e.sim_time_s(), e.type(), e.segment(),
                               e.detail(), e.command(), e.operator_name(), e.plan_id(), e.step(),
                               e.delay_ms()});
  }
  return s;
}

}  // namespace jig::dds
