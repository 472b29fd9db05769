#pragma once

#include <jig/dds/executor_types.h>
#include <jig/idl/executor.h>

namespace jig::dds {

/** The robot description to its wire form (topic jig/robot_description). */
idl::RobotDescriptionMsg ToMsg(const RobotDescriptionView& description);

/** Wire form to a robot description (valid).
 * @throws std::invalid_argument when its joint_names_id is not JointNamesId of its names. */
RobotDescriptionView FromMsg(const idl::RobotDescriptionMsg& msg);

}  // namespace jig::dds
