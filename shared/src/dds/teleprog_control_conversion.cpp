#include <jig/dds/teleprog_control_conversion.h>
#include <jig/idl/teleprogPubSubTypes.h>

#include <stdexcept>

namespace jig::dds {

idl::TeleControlMsg ToMsg(const TeleprogControl& control) {
  if (control.feature.size() > 11) {
    throw std::invalid_argument("feature name '" + control.feature +
                                "' is longer than 11 characters");
  }
  idl::TeleControlMsg msg;
  msg.id(control.id);
  msg.kind(static_cast<std::uint8_t>(control.kind));
  msg.seq(control.seq);
  msg.feature(control.feature);
  msg.x(static_cast<float>(control.position.x()));
  msg.y(static_cast<float>(control.position.y()));
  msg.z(static_cast<float>(control.position.z()));
  return msg;
}

TeleprogControl FromMsg(const idl::TeleControlMsg& msg) {
  if (msg.kind() != 1 && msg.kind() != 2) {
    throw std::invalid_argument("control kind " + std::to_string(msg.kind()) +
                                " is not resume (1) or feature (2)");
  }
  TeleprogControl c;
  c.id = msg.id();
  c.kind = static_cast<TeleprogControl::Kind>(msg.kind());
  c.seq = msg.seq();
  c.feature = msg.feature();
  c.position = Eigen::Vector3d(msg.x(), msg.y(), msg.z());
  return c;
}

std::size_t SerializedSize(const idl::TeleControlMsg& msg) {
  idl::TeleControlMsgPubSubType type;
  auto msg_copy = msg;
  return type.getSerializedSizeProvider(&msg_copy)();
}

}  // namespace jig::dds
