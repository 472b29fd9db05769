#pragma once

#include <jig/idl/teleprog.h>
#include <jig/teleprog/report.h>

#include <cstddef>

namespace jig::dds {

/** Topic jig/teleprog_actual: the robot's actual positions, best effort, at the rate the
 * link carries, each with the acknowledgements since the one before (teleprog::SiteReport). */
inline constexpr const char* kTeleprogActualTopic = "jig/teleprog_actual";

idl::TeleSampleMsg ToMsg(const teleprog::SiteReport& report);
/** @throws std::invalid_argument "site report bytes: ..." for a malformed sample. */
teleprog::SiteReport FromMsg(const idl::TeleSampleMsg& msg);
/** Bytes of the sample's serialized payload (CDR encapsulation included). */
std::size_t SerializedSize(const idl::TeleSampleMsg& msg);

}  // namespace jig::dds
