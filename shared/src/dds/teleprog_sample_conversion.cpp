#include <jig/dds/teleprog_sample_conversion.h>
#include <jig/idl/teleprogPubSubTypes.h>
#include <jig/teleprog/encoding.h>

namespace jig::dds {

idl::TeleSampleMsg ToMsg(const teleprog::SiteReport& report) {
  idl::TeleSampleMsg msg;
  msg.bytes(teleprog::EncodeSiteReport(report));
  return msg;
}

teleprog::SiteReport FromMsg(const idl::TeleSampleMsg& msg) {
  return teleprog::DecodeSiteReport(msg.bytes());
}

std::size_t SerializedSize(const idl::TeleSampleMsg& msg) {
  idl::TeleSampleMsgPubSubType type;
  auto msg_copy = msg;
  return type.getSerializedSizeProvider(&msg_copy)();
}

}  // namespace jig::dds
