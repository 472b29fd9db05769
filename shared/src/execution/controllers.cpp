#include <fmt/format.h>
#include <jig/execution/controllers.h>
#include <jig/robot/kinematics.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jig::execution {
namespace {

Eigen::VectorXd PerJoint(const std::vector<double>& values, int n, int size,
                         const std::vector<int>& arm) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(size);
  for (int i = 0; i < n; ++i) {
    out[arm[i]] = values.empty() ? 0.0 : values[std::min<std::size_t>(i, values.size() - 1)];
  }
  return out;
}

// k_free along `dir` (unit or zero), k_other across it.
Eigen::Matrix3d Directional(const Eigen::Vector3d& dir, double k_free, double k_other) {
  const Eigen::Matrix3d p = dir * dir.transpose();
  return k_free * p + k_other * (Eigen::Matrix3d::Identity() - p);
}

}  // namespace

TrajectorySampler::TrajectorySampler(const robot::RobotModel& model, const plan::Segment& segment)
    : segment_(segment), lower_(model.LowerLimits()), upper_(model.UpperLimits()) {
  if (segment_.waypoints.empty()) throw std::invalid_argument("segment has no waypoints");
  if (segment_.times.size() != segment_.waypoints.size()) {
    throw std::invalid_argument("segment has " + std::to_string(segment_.times.size()) +
                                " times for " + std::to_string(segment_.waypoints.size()) +
                                " waypoints");
  }
}

void TrajectorySampler::Sample(double t, Eigen::VectorXd* q, Eigen::VectorXd* qd) const {
  const auto& times = segment_.times;
  const auto& wps = segment_.waypoints;
  const std::size_t n = wps.size();
  if (n == 1 || t <= times.front() || t >= times.back()) {
    *q = (t >= times.back() ? wps.back() : wps.front()).cwiseMax(lower_).cwiseMin(upper_);
    *qd = Eigen::VectorXd::Zero(q->size());
    return;
  }
  if (hint_ + 1 >= n || times[hint_] > t) hint_ = 0;
  while (hint_ + 2 < n && times[hint_ + 1] <= t) ++hint_;
  const double dt = times[hint_ + 1] - times[hint_];
  const double s = dt > 0 ? (t - times[hint_]) / dt : 1.0;
  *q = (wps[hint_] + s * (wps[hint_ + 1] - wps[hint_])).cwiseMax(lower_).cwiseMin(upper_);
  *qd = dt > 0 ? Eigen::VectorXd((wps[hint_ + 1] - wps[hint_]) / dt)
               : Eigen::VectorXd::Zero(q->size());
}

std::string CheckSegmentLimits(const robot::RobotModel& model, const plan::Segment& segment,
                               const std::vector<int>& variables, const SafetyLimits& limits) {
  const Eigen::VectorXd vmax = model.VelocityLimits() * limits.velocity_scale;
  for (std::size_t i = 0; i < segment.waypoints.size(); ++i) {
    if (segment.waypoints[i].size() != model.num_variables()) {
      return fmt::format("segment {}: waypoint {} has {} values (robot has {})", segment.step + 1,
                         i, segment.waypoints[i].size(), model.num_variables());
    }
    if (!model.WithinLimits(segment.waypoints[i], 1e-6)) {
      return fmt::format("segment {}: waypoint {} is outside the joint limits", segment.step + 1,
                         i);
    }
    if (i == 0) continue;
    const double dt = segment.times[i] - segment.times[i - 1];
    for (int v : variables) {
      const double dq = std::abs(segment.waypoints[i][v] - segment.waypoints[i - 1][v]);
      if (dq < 1e-12) continue;
      const double speed = dt > 0 ? dq / dt : INFINITY;
      if (speed > vmax[v] * 1.001) {
        return fmt::format("segment {} moves {} at {:.2f} rad/s (limit {:.2f} rad/s)",
                           segment.step + 1, model.joints()[model.VariableJoint(v)].name, speed,
                           vmax[v]);
      }
    }
  }
  return "";
}

std::string CheckWrench(const Wrench& wrench, const SafetyLimits& limits) {
  const double f = wrench.force.norm(), m = wrench.torque.norm();
  if (f <= limits.max_force && m <= limits.max_torque) return "";
  return fmt::format("wrench limit: {:.0f} N / {:.1f} N m at the wrist (limits {:g} N / {:g} N m)",
                     f, m, limits.max_force, limits.max_torque);
}

// ---------------------------------------------------------------------------

JointTrackingController::JointTrackingController(const robot::RobotModel& model,
                                                 const std::vector<int>& arm,
                                                 const plan::Segment& segment, JointGains gains)
    : model_(model), arm_(arm), sampler_(model, segment) {
  const int n = static_cast<int>(arm.size());
  kp_ = PerJoint(gains.kp, n, model.num_variables(), arm);
  kd_ = PerJoint(gains.kd, n, model.num_variables(), arm);
}

Eigen::VectorXd JointTrackingController::Torque(const RobotState& state, const Eigen::VectorXd& q_d,
                                                const Eigen::VectorXd& qd_d) const {
  return kp_.cwiseProduct(q_d - state.q) + kd_.cwiseProduct(qd_d - state.qd);
}

Eigen::VectorXd JointTrackingController::Compute(const RobotState& state, double t, bool frozen) {
  Eigen::VectorXd q_d, qd_d;
  sampler_.Sample(t, &q_d, &qd_d);
  if (frozen) qd_d.setZero();
  return Torque(state, q_d, qd_d);
}

bool JointTrackingController::Done(const RobotState& state, double t) const {
  if (t < sampler_.duration()) return false;
  if (t >= sampler_.duration() + kSettleTime) return true;
  const Eigen::VectorXd& end = sampler_.segment().waypoints.back();
  double err = 0;
  for (int v : arm_) err = std::max(err, std::abs(end[v] - state.q[v]));
  return err < 2e-3;
}

// ---------------------------------------------------------------------------

WorkspaceForceController::WorkspaceForceController(const robot::RobotModel& model,
                                                   const std::vector<int>& arm,
                                                   const plan::Segment& segment,
                                                   const std::string& tip_link,
                                                   ImpedanceGains gains)
    : model_(model),
      arm_(arm),
      sampler_(model, segment),
      tip_(model.RequireLink(tip_link)),
      chain_(model, tip_, arm),
      gains_(gains) {}

Eigen::VectorXd WorkspaceForceController::Compute(const RobotState& state, double t, bool frozen) {
  Eigen::VectorXd q_d, qd_d;
  sampler_.Sample(t, &q_d, &qd_d);
  if (frozen) qd_d.setZero();
  const Eigen::Isometry3d base = state.base.ToIsometry();
  const int n = static_cast<int>(arm_.size());
  robot::Matrix6Xd j_d(6, n), j(6, n);
  const Eigen::Isometry3d x_d = chain_.Evaluate(q_d, base, j_d);
  chain_.Evaluate(state.q, base, j);
  Eigen::VectorXd qd(n), qd_planned(n), posture(n);
  for (int i = 0; i < n; ++i) {
    qd[i] = state.qd[arm_[i]];
    qd_planned[i] = qd_d[arm_[i]];
    posture[i] = q_d[arm_[i]] - state.q[arm_[i]];
  }
  const robot::Vector6d twist_d = j_d * qd_planned;
  const Eigen::Matrix<double, 6, 1> twist = j * qd;

  // The free directions: where the plan moves the tcp now (kept when it pauses).
  if (twist_d.head<3>().norm() > 1e-4) free_ = twist_d.head<3>().normalized();
  if (twist_d.tail<3>().norm() > 1e-4) free_rot_ = twist_d.tail<3>().normalized();
  const Eigen::Matrix3d kt = Directional(free_, gains_.k_free, gains_.k_compliant);
  const Eigen::Matrix3d dt = Directional(free_, gains_.d_free, gains_.d_compliant);
  const Eigen::Matrix3d kr = Directional(free_rot_, gains_.k_rot_free, gains_.k_rot_compliant);

  const robot::Vector6d error = robot::PoseError(x_d, state.tcp.ToIsometry());
  robot::Vector6d wrench;
  wrench.head<3>() = kt * error.head<3>() + dt * (twist_d.head<3>() - twist.head<3>());
  wrench.tail<3>() = kr * error.tail<3>() + gains_.d_rot * (twist_d.tail<3>() - twist.tail<3>());

  // Null-space posture: towards the planned joints without disturbing the tcp.
  const Eigen::VectorXd tau_arm =
      j.transpose() * wrench +
      robot::NullSpaceStep(j, gains_.k_posture * posture - gains_.d_posture * qd, 1e-4) -
      gains_.d_joint * qd;
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(model_.num_variables());
  for (int i = 0; i < n; ++i) tau[arm_[i]] = tau_arm[i];
  return tau;
}

bool WorkspaceForceController::Done(const RobotState& state, double t) const {
  return t >= sampler_.duration() + kSettleTime;
}

}  // namespace jig::execution
