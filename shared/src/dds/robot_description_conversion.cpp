#include <fmt/format.h>
#include <jig/dds/robot_description_conversion.h>
#include <jig/dds/robot_state_conversion.h>

#include <stdexcept>

namespace jig::dds {

idl::RobotDescriptionMsg ToMsg(const RobotDescriptionView& d) {
  idl::RobotDescriptionMsg msg;
  msg.robot(d.robot);
  msg.joint_names_id(d.joint_names_id);
  msg.joint_names(d.joint_names);
  return msg;
}

RobotDescriptionView FromMsg(const idl::RobotDescriptionMsg& msg) {
  RobotDescriptionView d;
  d.valid = true;
  d.robot = msg.robot();
  d.joint_names_id = msg.joint_names_id();
  d.joint_names = msg.joint_names();
  if (JointNamesId(d.joint_names) != d.joint_names_id) {
    throw std::invalid_argument(
        fmt::format("robot description of '{}': joint_names_id {} is not that of its {} names ({})",
                    d.robot, d.joint_names_id, d.joint_names.size(), JointNamesId(d.joint_names)));
  }
  return d;
}

}  // namespace jig::dds
