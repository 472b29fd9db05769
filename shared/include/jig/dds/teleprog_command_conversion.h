#pragma once

#include <jig/idl/teleprog.h>
#include <jig/teleprog/command.h>

#include <cstddef>

namespace jig::dds {

/** Topic jig/teleprog_commands: the station's commands, reliable, every one kept
 * until taken (a duplicate delivery is harmless: the remote site is idempotent by id). */
inline constexpr const char* kTeleprogCommandsTopic = "jig/teleprog_commands";

/** @pre teleprog::Validate(command) passes. */
idl::TeleCommandMsg ToMsg(const teleprog::Command& command);
/** @throws std::invalid_argument "command bytes: ..." for a malformed sample. */
teleprog::Command FromMsg(const idl::TeleCommandMsg& msg);
/** Bytes of the sample's serialized payload (CDR encapsulation included). */
std::size_t SerializedSize(const idl::TeleCommandMsg& msg);

}  // namespace jig::dds
