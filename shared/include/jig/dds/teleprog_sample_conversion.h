#pragma once

#include <jig/idl/teleprog.h>
#include <jig/teleprog/report.h>

#include <cstddef>

namespace jig::dds {

/** Topic jig/teleprog_actual: the robot's actual positions, best effort, the last
 * one kept (a newer sample supersedes a lost one), at the rate the link carries. */
inline constexpr const char* kTeleprogActualTopic = "jig/teleprog_actual";

idl::TeleSampleMsg ToMsg(const teleprog::ActualSample& sample);
/** @throws std::invalid_argument "sample bytes: ..." for a malformed sample. */
teleprog::ActualSample FromMsg(const idl::TeleSampleMsg& msg);
/** Bytes of the sample's serialized payload (CDR encapsulation included). */
std::size_t SerializedSize(const idl::TeleSampleMsg& msg);

}  // namespace jig::dds
