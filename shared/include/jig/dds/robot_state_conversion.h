#pragma once

#include <jig/dds/executor_types.h>
#include <jig/idl/executor.h>

namespace jig::dds {

/** Robot state to its wire form (topic jig/robot_state). */
idl::RobotStateMsg ToMsg(const RobotStateView& state);

/** Wire form to a robot state (valid); a wrench not of 6 numbers reads as zero.
 * @throws std::invalid_argument when a pose is malformed. */
RobotStateView FromMsg(const idl::RobotStateMsg& msg);

}  // namespace jig::dds
