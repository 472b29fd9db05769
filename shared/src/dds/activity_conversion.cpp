#include <jig/dds/activity_conversion.h>

namespace jig::dds {

idl::ActivityMsg ToMsg(const Activity& activity) {
  idl::ActivityMsg msg;
  msg.operator_name(activity.operator_name);
  msg.fixture(activity.fixture);
  msg.action(activity.action);
  msg.stamp_ns(activity.stamp_ns);
  return msg;
}

Activity FromMsg(const idl::ActivityMsg& msg) {
  return Activity{msg.operator_name(), msg.fixture(), msg.action(), msg.stamp_ns()};
}

}  // namespace jig::dds
