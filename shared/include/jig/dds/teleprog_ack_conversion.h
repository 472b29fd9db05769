#pragma once

#include <jig/idl/teleprog.h>
#include <jig/teleprog/report.h>

#include <cstddef>

namespace jig::dds {

/** Topic jig/teleprog_acks: acknowledgements and failure reports, reliable, every
 * one kept until taken. */
inline constexpr const char* kTeleprogAcksTopic = "jig/teleprog_acks";

idl::TeleAckMsg ToMsg(const teleprog::Ack& ack);
/** @throws std::invalid_argument "ack bytes: ..." for a malformed sample. */
teleprog::Ack FromMsg(const idl::TeleAckMsg& msg);
/** Bytes of the sample's serialized payload (CDR encapsulation included). */
std::size_t SerializedSize(const idl::TeleAckMsg& msg);

}  // namespace jig::dds
