#include <jig/dds/teleprog_command_conversion.h>
#include <jig/idl/teleprogPubSubTypes.h>
#include <jig/teleprog/encoding.h>

namespace jig::dds {

idl::TeleCommandMsg ToMsg(const std::vector<teleprog::Command>& commands) {
  idl::TeleCommandMsg msg;
  msg.bytes(teleprog::EncodeCommandBatch(commands));
  return msg;
}

std::vector<teleprog::Command> FromMsg(const idl::TeleCommandMsg& msg) {
  return teleprog::DecodeCommandBatch(msg.bytes());
}

std::size_t SerializedSize(const idl::TeleCommandMsg& msg) {
  idl::TeleCommandMsgPubSubType type;
  auto msg_copy = msg;
  return type.getSerializedSizeProvider(&msg_copy)();
}

}  // namespace jig::dds
