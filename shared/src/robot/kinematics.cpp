#include <fmt/format.h>
#include <jig/robot/kinematics.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jig::robot {
namespace {

// Chains longer than this still work (heap storage), just slower.
constexpr int kMaxStackElements = 16;

void CheckLink(const RobotModel& model, int link) {
  if (link < 0 || link >= static_cast<int>(model.links().size())) {
    throw std::invalid_argument(fmt::format("link index {} out of range (robot '{}' has {} links)",
                                            link, model.name(), model.links().size()));
  }
}

void CheckSize(const Eigen::VectorXd& q, const RobotModel& model) {
  if (q.size() != model.num_variables()) {
    throw std::invalid_argument(
        fmt::format("configuration has {} values, robot '{}' has {} variables", q.size(),
                    model.name(), model.num_variables()));
  }
}

}  // namespace

Eigen::Vector3d RotationVector(const Eigen::Quaterniond& rotation) {
  Eigen::Quaterniond q = rotation;
  // The short way round: angle in [0, pi].
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  return q.vec() * (2.0 * std::atan2(s, q.w()) / s);
}

Eigen::Vector3d RotationVector(const Eigen::Matrix3d& rotation) {
  return RotationVector(Eigen::Quaterniond(rotation));
}

Eigen::Vector3d RotationError(const Eigen::Quaterniond& to, const Eigen::Quaterniond& from) {
  return RotationVector(Eigen::Quaterniond(to * from.conjugate()));
}

Eigen::Vector3d RotationError(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from) {
  return RotationVector(Eigen::Matrix3d(to * from.transpose()));
}

Eigen::Isometry3d RotatedBy(const Eigen::Vector3d& rotation, const Eigen::Isometry3d& transform) {
  Eigen::Isometry3d out = transform;
  const double angle = rotation.norm();
  if (angle > 0) {
    const Eigen::Quaterniond turned =
        Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation / angle)) *
        Eigen::Quaterniond(transform.linear());
    out.linear() = turned.normalized().toRotationMatrix();
  }
  return out;
}

Vector6d PoseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current) {
  Vector6d e;
  e.head<3>() = target.translation() - current.translation();
  e.tail<3>() = RotationError(target.linear(), current.linear());
  return e;
}

Eigen::Isometry3d JointTransform(const Joint& joint, double value) {
  Eigen::Isometry3d frame = joint.origin.ToIsometry();
  switch (joint.type) {
    case Joint::Type::kRevolute:
    case Joint::Type::kContinuous:
      frame.linear() = frame.linear() * Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
      break;
    case Joint::Type::kPrismatic:
      frame.translation() += frame.linear() * (joint.axis * value);
      break;
    case Joint::Type::kFixed:
      break;
  }
  return frame;
}

std::vector<int> ChainJoints(const RobotModel& model, int link) {
  CheckLink(model, link);
  std::vector<int> joints;
  const auto& links = model.links();
  for (int l = link; links[l].parent_joint >= 0;
       l = model.joints()[links[l].parent_joint].parent_link) {
    joints.push_back(links[l].parent_joint);
  }
  std::reverse(joints.begin(), joints.end());
  return joints;
}

std::vector<Eigen::Isometry3d> ForwardKinematics(const RobotModel& model, const Eigen::VectorXd& q,
                                                 const Eigen::Isometry3d& base) {
  CheckSize(q, model);
  std::vector<Eigen::Isometry3d> frames(model.links().size(), Eigen::Isometry3d::Identity());
  if (frames.empty()) return frames;
  frames[0] = base;  // the root is link 0 (depth-first order)
  // Depth-first order: every joint's parent link comes before its child.
  for (const Joint& joint : model.joints()) {
    const double value = joint.variable >= 0 ? q[joint.variable] : 0.0;
    frames[joint.child_link] = frames[joint.parent_link] * JointTransform(joint, value);
  }
  return frames;
}

KinematicChain::KinematicChain(const RobotModel& model, int tip, const std::vector<int>& columns)
    : tip_(tip), num_variables_(model.num_variables()) {
  const std::vector<int> joints = ChainJoints(model, tip);
  if (columns.empty()) {
    for (int j : joints) {
      if (model.joints()[j].variable >= 0) columns_.push_back(model.joints()[j].variable);
    }
  } else {
    for (int v : columns) {
      if (v < 0 || v >= num_variables_) {
        throw std::invalid_argument(
            fmt::format("variable {} out of range (robot '{}' has {} variables)", v, model.name(),
                        num_variables_));
      }
    }
    columns_ = columns;
  }
  // Consecutive fixed transforms fold into the next moving joint's origin.
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
  for (int j : joints) {
    const Joint& joint = model.joints()[j];
    pending = pending * joint.origin.ToIsometry();
    if (joint.variable < 0) continue;
    Element e;
    e.origin = pending;
    e.axis = joint.axis;
    e.variable = joint.variable;
    e.prismatic = joint.type == Joint::Type::kPrismatic;
    const auto found = std::find(columns_.begin(), columns_.end(), joint.variable);
    e.column = found == columns_.end() ? -1 : static_cast<int>(found - columns_.begin());
    elements_.push_back(e);
    pending = Eigen::Isometry3d::Identity();
  }
  tail_ = pending;
}

template <typename Visit>
Eigen::Isometry3d KinematicChain::Walk(const Eigen::VectorXd& q, const Eigen::Isometry3d& base,
                                       const Visit& visit) const {
  Eigen::Isometry3d frame = base;
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    const Element& e = elements_[i];
    frame = frame * e.origin;
    const double value = q[e.variable];
    if (e.prismatic) {
      const Eigen::Vector3d axis = frame.linear() * e.axis;
      visit(i, axis, frame.translation());
      frame.translation() += axis * value;
    } else {
      visit(i, frame.linear() * e.axis, frame.translation());
      frame.linear() = frame.linear() * Eigen::AngleAxisd(value, e.axis).toRotationMatrix();
    }
  }
  return frame * tail_;
}

Eigen::Isometry3d KinematicChain::TipPose(const Eigen::VectorXd& q,
                                          const Eigen::Isometry3d& base) const {
  if (q.size() != num_variables_) {
    throw std::invalid_argument(
        fmt::format("configuration has {} values, the chain's robot has {} variables", q.size(),
                    num_variables_));
  }
  return Walk(q, base, [](std::size_t, const Eigen::Vector3d&, const Eigen::Vector3d&) {});
}

Eigen::Isometry3d KinematicChain::Evaluate(const Eigen::VectorXd& q, const Eigen::Isometry3d& base,
                                           Eigen::Ref<Matrix6Xd> jacobian) const {
  if (q.size() != num_variables_) {
    throw std::invalid_argument(
        fmt::format("configuration has {} values, the chain's robot has {} variables", q.size(),
                    num_variables_));
  }
  // Each moving joint's world axis and point, kept until the tip is known.
  Eigen::Vector3d stack_axes[kMaxStackElements], stack_points[kMaxStackElements];
  std::vector<Eigen::Vector3d> heap_axes, heap_points;
  Eigen::Vector3d* axes = stack_axes;
  Eigen::Vector3d* points = stack_points;
  if (elements_.size() > static_cast<std::size_t>(kMaxStackElements)) {
    heap_axes.resize(elements_.size());
    heap_points.resize(elements_.size());
    axes = heap_axes.data();
    points = heap_points.data();
  }
  const Eigen::Isometry3d tip =
      Walk(q, base, [&](std::size_t i, const Eigen::Vector3d& axis, const Eigen::Vector3d& point) {
        axes[i] = axis;
        points[i] = point;
      });
  jacobian.setZero();
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    const Element& e = elements_[i];
    if (e.column < 0) continue;
    if (e.prismatic) {
      jacobian.col(e.column).head<3>() = axes[i];
    } else {
      jacobian.col(e.column).head<3>() = axes[i].cross(tip.translation() - points[i]);
      jacobian.col(e.column).tail<3>() = axes[i];
    }
  }
  return tip;
}

}  // namespace jig::robot
