#include <jig/dds/pose_conversion.h>
#include <jig/dds/robot_state_conversion.h>

namespace jig::dds {

core::Pose RobotStateView::base() const {
  return core::Pose::FromXyzRpy(base_x, base_y, 0, 0, 0, base_yaw);
}

std::uint32_t JointNamesId(const std::vector<std::string>& names) {
  std::uint32_t h = 2166136261u;
  const auto mix = [&h](unsigned char c) {
    h ^= c;
    h *= 16777619u;
  };
  for (const std::string& name : names) {
    for (const char c : name) mix(static_cast<unsigned char>(c));
    mix(0);  // "ab","c" and "a","bc" differ
  }
  return h;
}

idl::RobotStateMsg ToMsg(const RobotStateView& s) {
  idl::RobotStateMsg msg;
  msg.robot(s.robot);
  msg.stamp_ns(s.stamp_ns);
  msg.sim_time_s(s.sim_time_s);
  msg.joint_names_id(s.joint_names_id);
  msg.positions(std::vector<double>(s.q.data(), s.q.data() + s.q.size()));
  msg.velocities(std::vector<double>(s.qd.data(), s.qd.data() + s.qd.size()));
  msg.base_x(s.base_x);
  msg.base_y(s.base_y);
  msg.base_yaw(s.base_yaw);
  msg.tcp_pose(ToMsg(s.tcp));
  msg.wrist_wrench(std::vector<double>(s.wrench.data(), s.wrench.data() + 6));
  msg.gripper_opening(s.gripper_opening);
  msg.grasped(s.grasped);
  msg.mode(s.mode);
  return msg;
}

RobotStateView FromMsg(const idl::RobotStateMsg& msg) {
  RobotStateView v;
  v.valid = true;
  v.robot = msg.robot();
  v.stamp_ns = msg.stamp_ns();
  v.sim_time_s = msg.sim_time_s();
  v.joint_names_id = msg.joint_names_id();
  v.q = Eigen::Map<const Eigen::VectorXd>(msg.positions().data(),
                                          static_cast<Eigen::Index>(msg.positions().size()));
  v.qd = Eigen::Map<const Eigen::VectorXd>(msg.velocities().data(),
                                           static_cast<Eigen::Index>(msg.velocities().size()));
  v.base_x = msg.base_x();
  v.base_y = msg.base_y();
  v.base_yaw = msg.base_yaw();
  v.tcp = FromMsg(msg.tcp_pose());
  if (msg.wrist_wrench().size() == 6) {
    v.wrench = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(msg.wrist_wrench().data());
  }
  v.gripper_opening = msg.gripper_opening();
  v.grasped = msg.grasped();
  v.mode = msg.mode();
  return v;
}

}  // namespace jig::dds
