#include "jig/robot/robot_model.h"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Geometry>

namespace jig::robot {
namespace {

// A rigid transform as a rotation matrix and a translation: cheaper to compose
// than quaternion poses along a chain.
struct Frame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  static Frame From(const core::Pose& pose) {
    return Frame{pose.orientation.toRotationMatrix(), pose.position};
  }
  Frame operator*(const Frame& other) const {
    return Frame{rotation * other.rotation, rotation * other.translation + translation};
  }
  core::Pose ToPose() const {
    core::Pose pose;
    pose.position = translation;
    pose.orientation = Eigen::Quaterniond(rotation).normalized();
    return pose;
  }
};

// The child link frame of `joint` relative to its parent link frame at value q.
Frame JointTransform(const Joint& joint, double q) {
  Frame frame = Frame::From(joint.origin);
  switch (joint.type) {
    case Joint::Type::kRevolute:
    case Joint::Type::kContinuous:
      frame.rotation = frame.rotation * Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
      break;
    case Joint::Type::kPrismatic:
      frame.translation += frame.rotation * (joint.axis * q);
      break;
    case Joint::Type::kFixed:
      break;
  }
  return frame;
}

}  // namespace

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
                                " values, robot '" + robot + "' has " +
                                std::to_string(expected) + " variables");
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

std::vector<core::Pose> RobotModel::LinkPoses(const Eigen::VectorXd& q,
                                              const core::Pose& base) const {
  CheckSize(q, num_variables(), name_);
  if (links_.empty()) return {};
  std::vector<Frame> frames(links_.size());
  frames[0] = Frame::From(base);  // the root is link 0 (depth-first order)
  for (int j : order_) {
    const Joint& joint = joints_[j];
    const double value = joint.variable >= 0 ? q[joint.variable] : 0.0;
    frames[joint.child_link] = frames[joint.parent_link] * JointTransform(joint, value);
  }
  std::vector<core::Pose> poses;
  poses.reserve(frames.size());
  for (const Frame& f : frames) poses.push_back(f.ToPose());
  return poses;
}

core::Pose RobotModel::LinkPose(const Eigen::VectorXd& q, int link,
                                const core::Pose& base) const {
  CheckSize(q, num_variables(), name_);
  if (link < 0 || link >= static_cast<int>(links_.size())) {
    throw std::invalid_argument("link index " + std::to_string(link) + " out of range (robot '" +
                                name_ + "' has " + std::to_string(links_.size()) + " links)");
  }
  // Only the chain: walk up to the root, then compose downwards.
  std::vector<int> chain;
  for (int l = link; links_[l].parent_joint >= 0; l = joints_[links_[l].parent_joint].parent_link) {
    chain.push_back(links_[l].parent_joint);
  }
  Frame frame = Frame::From(base);
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    const Joint& joint = joints_[*it];
    frame = frame * JointTransform(joint, joint.variable >= 0 ? q[joint.variable] : 0.0);
  }
  return frame.ToPose();
}

Eigen::Matrix<double, 6, Eigen::Dynamic> RobotModel::Jacobian(const Eigen::VectorXd& q, int link,
                                                              const core::Pose& base) const {
  CheckSize(q, num_variables(), name_);
  if (link < 0 || link >= static_cast<int>(links_.size())) {
    throw std::invalid_argument("link index " + std::to_string(link) + " out of range (robot '" +
                                name_ + "' has " + std::to_string(links_.size()) + " links)");
  }
  std::vector<int> chain;
  for (int l = link; links_[l].parent_joint >= 0; l = joints_[links_[l].parent_joint].parent_link) {
    chain.push_back(links_[l].parent_joint);
  }
  std::reverse(chain.begin(), chain.end());
  struct Axis {
    int variable;
    bool prismatic;
    Eigen::Vector3d axis, point;
  };
  std::vector<Axis> axes;
  Frame frame = Frame::From(base);
  for (int j : chain) {
    const Joint& joint = joints_[j];
    const Frame joint_frame = frame * Frame::From(joint.origin);
    if (joint.variable >= 0) {
      axes.push_back({joint.variable, joint.type == Joint::Type::kPrismatic,
                      joint_frame.rotation * joint.axis, joint_frame.translation});
    }
    frame = frame * JointTransform(joint, joint.variable >= 0 ? q[joint.variable] : 0.0);
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian =
      Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, num_variables());
  for (const Axis& a : axes) {
    if (a.prismatic) {
      jacobian.col(a.variable).head<3>() = a.axis;
    } else {
      jacobian.col(a.variable).head<3>() = a.axis.cross(frame.translation - a.point);
      jacobian.col(a.variable).tail<3>() = a.axis;
    }
  }
  return jacobian;
}

std::vector<int> RobotModel::ChainVariables(int link) const {
  if (link < 0 || link >= static_cast<int>(links_.size())) {
    throw std::invalid_argument("link index " + std::to_string(link) + " out of range (robot '" +
                                name_ + "' has " + std::to_string(links_.size()) + " links)");
  }
  std::vector<int> variables;
  for (int l = link; links_[l].parent_joint >= 0; l = joints_[links_[l].parent_joint].parent_link) {
    const int v = joints_[links_[l].parent_joint].variable;
    if (v >= 0) variables.push_back(v);
  }
  std::reverse(variables.begin(), variables.end());
  return variables;
}

}  // namespace jig::robot
