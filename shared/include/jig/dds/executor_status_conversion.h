#pragma once

#include <jig/dds/executor_types.h>
#include <jig/idl/executor.h>

namespace jig::dds {

/** Executor status, with its recent events, to its wire form (topic jig/executor_status). */
idl::ExecutorStatusMsg ToMsg(const ExecutorStatusView& status);

/** Wire form to a status (valid); the recent events get their indices (the last is
 * event_count - 1).
 * @throws std::invalid_argument when there are more recent events than events. */
ExecutorStatusView FromMsg(const idl::ExecutorStatusMsg& msg);

}  // namespace jig::dds
