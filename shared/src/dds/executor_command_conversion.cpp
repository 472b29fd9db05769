#include <jig/dds/executor_command_conversion.h>

namespace jig::dds {

idl::ExecutorCommandMsg ToMsg(const ExecutorCommand& c) {
  idl::ExecutorCommandMsg msg;
  msg.id(c.id);
  msg.operator_name(c.operator_name);
  msg.command(c.command);
  msg.plan_id(c.plan_id);
  msg.step(c.step);
  msg.values(c.values);
  msg.stamp_ns(c.stamp_ns);
  return msg;
}

ExecutorCommand FromMsg(const idl::ExecutorCommandMsg& msg) {
  return {msg.id(),   msg.operator_name(), msg.command(), msg.plan_id(),
          msg.step(), msg.values(),        msg.stamp_ns()};
}

}  // namespace jig::dds
