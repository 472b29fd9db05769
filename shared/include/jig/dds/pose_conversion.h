#pragma once

#include <jig/core/pose.h>
#include <jig/idl/geometry.h>

namespace jig::dds {

/** A pose to its wire form (position in m, unit quaternion). */
idl::PoseMsg ToMsg(const core::Pose& pose);

/** Wire form to a pose.
 * @throws std::invalid_argument when the quaternion is not normalizable (zero, not finite). */
core::Pose FromMsg(const idl::PoseMsg& msg);

}  // namespace jig::dds
