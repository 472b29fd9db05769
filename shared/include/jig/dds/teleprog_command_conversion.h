#pragma once

#include <jig/idl/teleprog.h>
#include <jig/teleprog/command.h>

#include <cstddef>
#include <vector>

namespace jig::dds {

/** Topic jig/teleprog_commands: the station's commands, several a sample, best effort
 * (the station sends one again when its acknowledgement does not come; a duplicate
 * delivery is harmless: the remote site is idempotent by id). */
inline constexpr const char* kTeleprogCommandsTopic = "jig/teleprog_commands";

/** @pre as teleprog::EncodeCommandBatch. @throws as it. */
idl::TeleCommandMsg ToMsg(const std::vector<teleprog::Command>& commands);
/** @throws std::invalid_argument "command batch bytes: ..." for a malformed sample. */
std::vector<teleprog::Command> FromMsg(const idl::TeleCommandMsg& msg);
/** Bytes of the sample's serialized payload (CDR encapsulation included). */
std::size_t SerializedSize(const idl::TeleCommandMsg& msg);

}  // namespace jig::dds
