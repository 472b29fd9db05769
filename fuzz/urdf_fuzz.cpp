// URDF: urdfdom's parser, then jig's robot model built from it (links, joints, limits,
// collision primitives), its kinematics at the limits' middle and a Jacobian of every
// link, as the planner and the executor use them.
#include <jig/robot/robot_model.h>

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    const auto model = jig::robot::RobotModel::FromUrdfString(xml, "fuzz.urdf");
    Eigen::VectorXd lower = model.LowerLimits(), upper = model.UpperLimits();
    // Continuous joints have infinite limits: use 0 there.
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_variables());
    for (int i = 0; i < q.size(); ++i) {
      if (std::isfinite(lower[i]) && std::isfinite(upper[i])) q[i] = 0.5 * (lower[i] + upper[i]);
    }
    q = model.Clamp(q);
    model.WithinLimits(q);
    model.LinkPoses(q);
    for (int link = 0; link < static_cast<int>(model.links().size()); ++link) {
      model.Jacobian(q, link);
      model.ChainVariables(link);
    }
    model.AllowedCollisionPairs();
  } catch (const std::invalid_argument&) {
    // Refused, naming the file and the element.
  }
  return 0;
}
