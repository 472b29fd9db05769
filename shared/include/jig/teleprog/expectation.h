#pragma once

#include <jig/teleprog/command.h>
#include <jig/teleprog/report.h>

#include <Eigen/Core>

namespace jig::teleprog {

/** What the remote site senses while a command runs. */
struct Sensed {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< N on the tool, in the task frame
  bool contact = false;          ///< the tool touches something (force above the contact threshold)
  double travelled = 0;          ///< m along the command's direction since it started
  double gripper_width = 0;      ///< m
  double elapsed_s = 0;          ///< since the command started
  bool gripper_settled = false;  ///< the fingers have stopped (close, open)
};

/** The first mismatch between `sensed` and what `command` expects, checked in
 * this order: the time, the force bounds (x, y, z), the contact expectation
 * (early contact, no contact within the range, lost or unexpected contact),
 * the gripper width once the fingers settled. Detection::kind is kNone when
 * everything matches. Allocation-free: it runs every control cycle. */
Detection CheckSensed(const Command& command, const Sensed& sensed);

}  // namespace jig::teleprog
