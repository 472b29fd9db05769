#pragma once

#include <jig/dds/executor_types.h>
#include <jig/idl/executor.h>

namespace jig::dds {

/** An id of a joint order (FNV-1a, 32 bits, over the names and their ends): a robot state
 * sample carries it instead of the names, which go once in the robot description. */
std::uint32_t JointNamesId(const std::vector<std::string>& names);

/** Robot state to its wire form (topic jig/robot_state): joint_names_id, not the names. */
idl::RobotStateMsg ToMsg(const RobotStateView& state);

/** Wire form to a robot state (valid, joint_names empty: see RobotDescriptionView); a
 * wrench not of 6 numbers reads as zero.
 * @throws std::invalid_argument when a pose is malformed. */
RobotStateView FromMsg(const idl::RobotStateMsg& msg);

}  // namespace jig::dds
