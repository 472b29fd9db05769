#pragma once

#include <jig/dds/executor_types.h>
#include <jig/idl/executor.h>

namespace jig::dds {

/** Robot state to its wire form (topic jig/robot_state). An object's trace goes out
 * as given (the sender leaves it empty when it did not grow). */
idl::RobotStateMsg ToMsg(const RobotStateView& state);

/** Wire form to a robot state (valid); an object whose trace was not sent has an
 * empty trace and its trace_count; a wrench not of 6 numbers reads as zero.
 * @throws std::invalid_argument when a pose is malformed. */
RobotStateView FromMsg(const idl::RobotStateMsg& msg);

}  // namespace jig::dds
