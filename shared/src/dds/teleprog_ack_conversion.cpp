#include <jig/dds/teleprog_ack_conversion.h>
#include <jig/idl/teleprogPubSubTypes.h>
#include <jig/teleprog/encoding.h>

namespace jig::dds {

idl::TeleAckMsg ToMsg(const teleprog::Ack& ack) {
  idl::TeleAckMsg msg;
  msg.bytes(teleprog::EncodeAck(ack));
  return msg;
}

teleprog::Ack FromMsg(const idl::TeleAckMsg& msg) { return teleprog::DecodeAck(msg.bytes()); }

std::size_t SerializedSize(const idl::TeleAckMsg& msg) {
  idl::TeleAckMsgPubSubType type;
  auto msg_copy = msg;
  return type.getSerializedSizeProvider(&msg_copy)();
}

}  // namespace jig::dds
