#include <jig/robot/kinematics.h>
#include <jig/robot/robot_model.h>

#include <algorithm>
#include <stdexcept>

namespace jig::robot {

int RobotModel::LinkIndex(const std::string& link) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == link) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::RequireLink(const std::string& link) const {
  const int index = LinkIndex(link);
  if (index < 0) throw std::invalid_argument("unknown link '" + link + "' (robot '" + name_ + "')");
  return index;
}

int RobotModel::JointIndex(const std::string& joint) const {
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == joint) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::VariableIndex(const std::string& joint) const {
  const int index = JointIndex(joint);
  return index < 0 ? -1 : joints_[index].variable;
}

std::vector<std::string> RobotModel::VariableNames() const {
  std::vector<std::string> names;
  names.reserve(variable_joints_.size());
  for (int j : variable_joints_) names.push_back(joints_[j].name);
  return names;
}

Eigen::VectorXd RobotModel::LowerLimits() const {
  Eigen::VectorXd v(num_variables());
  for (int i = 0; i < num_variables(); ++i) v[i] = joints_[variable_joints_[i]].lower;
  return v;
}

Eigen::VectorXd RobotModel::UpperLimits() const {
  Eigen::VectorXd v(num_variables());
  for (int i = 0; i < num_variables(); ++i) v[i] = joints_[variable_joints_[i]].upper;
  return v;
}

Eigen::VectorXd RobotModel::VelocityLimits() const {
  Eigen::VectorXd v(num_variables());
  for (int i = 0; i < num_variables(); ++i) v[i] = joints_[variable_joints_[i]].velocity;
  return v;
}

namespace {
void CheckSize(const Eigen::VectorXd& q, int expected, const std::string& robot) {
  if (q.size() != expected) {
    throw std::invalid_argument("configuration has " + std::to_string(q.size()) +
                                " values, robot '" + robot + "' has " + std::to_string(expected) +
                                " variables");
  }
}
}  // namespace

Eigen::VectorXd RobotModel::Clamp(const Eigen::VectorXd& q) const {
  CheckSize(q, num_variables(), name_);
  Eigen::VectorXd out = q;
  for (int i = 0; i < num_variables(); ++i) {
    const Joint& joint = joints_[variable_joints_[i]];
    out[i] = std::min(std::max(out[i], joint.lower), joint.upper);
  }
  return out;
}

bool RobotModel::WithinLimits(const Eigen::VectorXd& q, double tolerance) const {
  CheckSize(q, num_variables(), name_);
  for (int i = 0; i < num_variables(); ++i) {
    const Joint& joint = joints_[variable_joints_[i]];
    // Written so that NaN is outside.
    if (!(q[i] >= joint.lower - tolerance && q[i] <= joint.upper + tolerance)) return false;
  }
  return true;
}

std::vector<Eigen::Isometry3d> RobotModel::LinkPoses(const Eigen::VectorXd& q,
                                                     const Eigen::Isometry3d& base) const {
  CheckSize(q, num_variables(), name_);
  return ForwardKinematics(*this, q, base);
}

Eigen::Isometry3d RobotModel::LinkPose(const Eigen::VectorXd& q, int link,
                                       const Eigen::Isometry3d& base) const {
  CheckSize(q, num_variables(), name_);
  return KinematicChain(*this, link).TipPose(q, base);
}

Eigen::Matrix<double, 6, Eigen::Dynamic> RobotModel::Jacobian(const Eigen::VectorXd& q, int link,
                                                              const Eigen::Isometry3d& base) const {
  CheckSize(q, num_variables(), name_);
  std::vector<int> all(num_variables());
  for (int v = 0; v < num_variables(); ++v) all[v] = v;
  Matrix6Xd jacobian(6, num_variables());
  KinematicChain(*this, link, all).Evaluate(q, base, jacobian);
  return jacobian;
}

std::vector<int> RobotModel::ChainVariables(int link) const {
  return KinematicChain(*this, link).columns();
}

}  // namespace jig::robot
