#pragma once

#include <jig/dds/executor_types.h>
#include <jig/idl/executor.h>

namespace jig::dds {

/** An operator's command to its wire form (topic jig/executor_commands). */
idl::ExecutorCommandMsg ToMsg(const ExecutorCommand& command);
ExecutorCommand FromMsg(const idl::ExecutorCommandMsg& msg);

}  // namespace jig::dds
