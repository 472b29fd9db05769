#include <jig/dds/pose_conversion.h>

namespace jig::dds {

idl::PoseMsg ToMsg(const core::Pose& pose) {
  idl::PoseMsg msg;
  msg.position().x(pose.position.x());
  msg.position().y(pose.position.y());
  msg.position().z(pose.position.z());
  msg.orientation().w(pose.orientation.w());
  msg.orientation().x(pose.orientation.x());
  msg.orientation().y(pose.orientation.y());
  msg.orientation().z(pose.orientation.z());
  return msg;
}

core::Pose FromMsg(const idl::PoseMsg& msg) {
  const auto& p = msg.position();
  const auto& q = msg.orientation();
  return core::Pose::FromQuaternion(Eigen::Vector3d(p.x(), p.y(), p.z()), q.w(), q.x(), q.y(),
                                    q.z());
}

}  // namespace jig::dds
