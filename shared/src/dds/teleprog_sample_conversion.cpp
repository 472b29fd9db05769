#include <jig/dds/teleprog_sample_conversion.h>
#include <jig/idl/teleprogPubSubTypes.h>
#include <jig/teleprog/encoding.h>

namespace jig::dds {

idl::TeleSampleMsg ToMsg(const teleprog::ActualSample& sample) {
  idl::TeleSampleMsg msg;
  msg.bytes(teleprog::EncodeSample(sample));
  return msg;
}

teleprog::ActualSample FromMsg(const idl::TeleSampleMsg& msg) {
  return teleprog::DecodeSample(msg.bytes());
}

std::size_t SerializedSize(const idl::TeleSampleMsg& msg) {
  idl::TeleSampleMsgPubSubType type;
  auto msg_copy = msg;
  return type.getSerializedSizeProvider(&msg_copy)();
}

}  // namespace jig::dds
