#include <jig/dds/fact_conversion.h>

namespace jig::dds {

idl::FactMsg ToMsg(const FactSetting& fact) {
  idl::FactMsg msg;
  msg.name(fact.name);
  msg.holds(fact.holds);
  msg.operator_name(fact.operator_name);
  msg.session(fact.session);
  msg.stamp_ns(fact.stamp_ns);
  return msg;
}

FactSetting FromMsg(const idl::FactMsg& msg) {
  return FactSetting{msg.name(), msg.holds(), msg.operator_name(), msg.session(), msg.stamp_ns()};
}

}  // namespace jig::dds
