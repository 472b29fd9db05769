// Inverse kinematics into a TSR: Levenberg-Marquardt damped least squares on the
// 6-D pose error to the nearest point of the region, with joint-limit clamping,
// from the seed and then from random restarts.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "jig/robot/robot_model.h"

namespace jig::robot {
namespace {

constexpr double kTwoPi = 2 * M_PI;
// Chains longer than this still work (dynamic storage), just slower.
constexpr int kMaxFixed = 16;
// Per-iteration caps that keep the linearisation honest far from the target.
constexpr double kMaxPositionStep = 0.2;  // m of task-space error per iteration
constexpr double kMaxRotationStep = 0.5;  // rad
constexpr double kMaxJointStep = 0.5;     // rad or m per iteration
constexpr double kMaxDamping = 1e6;       // mu beyond which an attempt is stuck
constexpr int kStallWindow = 10;          // iterations between progress checks
constexpr double kStallRatio = 0.999;     // less than 0.1% lower cost in a window: stalled

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using JacobianK = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxFixed>;
using VectorK = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxFixed, 1>;

struct Rigid {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  static Rigid From(const core::Pose& p) { return {p.orientation.toRotationMatrix(), p.position}; }
  Rigid operator*(const Rigid& o) const { return {r * o.r, r * o.t + t}; }
  Rigid Inverse() const { return {r.transpose(), -(r.transpose() * t)}; }
};

double WrapAngle(double angle) {
  double wrapped = std::remainder(angle, kTwoPi);
  if (wrapped <= -M_PI) wrapped += kTwoPi;
  return wrapped;
}

// Same convention as core::Pose::Rpy (R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Vector3d Rpy(const Eigen::Matrix3d& r) {
  const double cos_pitch = std::hypot(r(0, 0), r(1, 0));
  const double pitch = std::atan2(-r(2, 0), cos_pitch);
  if (cos_pitch > 1e-10) {
    return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
  }
  return {0.0, pitch, std::atan2(-r(0, 1), r(1, 1))};
}

Eigen::Matrix3d FromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Rotation vector of `r` (axis times angle, angle in [0, pi]).
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  return q.vec() * (2.0 * std::atan2(s, q.w()) / s);
}

// The region's nearest pose, as the solver sees it: the current pose's region
// coordinates clamped into the bounds (angles the short way round).
class Region {
 public:
  explicit Region(const core::Tsr& tsr)
      : origin_(Rigid::From(tsr.origin)),
        origin_inv_(origin_.Inverse()),
        offset_(Rigid::From(tsr.offset)),
        offset_inv_(offset_.Inverse()),
        bounds_(tsr.bounds) {}

  // Error (target - current): position, then rotation vector, in the world.
  Vector6 Error(const Rigid& ee) const {
    const Rigid w = origin_inv_ * ee * offset_inv_;
    Eigen::Vector3d xyz;
    for (int i = 0; i < 3; ++i) xyz[i] = std::min(std::max(w.t[i], bounds_(i, 0)), bounds_(i, 1));
    const Eigen::Vector3d rpy = Rpy(w.r);
    Eigen::Vector3d clamped;
    for (int i = 0; i < 3; ++i) {
      const double lo = bounds_(3 + i, 0), hi = bounds_(3 + i, 1);
      if (hi - lo >= kTwoPi) {
        clamped[i] = rpy[i];
        continue;
      }
      const double middle = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
      clamped[i] = middle + std::min(std::max(WrapAngle(rpy[i] - middle), -half), half);
    }
    const Rigid target = origin_ * Rigid{FromRpy(clamped), xyz} * offset_;
    Vector6 e;
    e.head<3>() = target.t - ee.t;
    e.tail<3>() = RotationVector(target.r * ee.r.transpose());
    return e;
  }

 private:
  Rigid origin_, origin_inv_, offset_, offset_inv_;
  Eigen::Matrix<double, 6, 2> bounds_;
};

// The root-to-tip chain, flattened for fast FK and Jacobians.
class Chain {
 public:
  Chain(const RobotModel& model, int tip, const std::vector<int>& ik_variables,
        const core::Pose& base)
      : base_(Rigid::From(base)), columns_(static_cast<int>(ik_variables.size())) {
    std::vector<int> joints;
    const auto& links = model.links();
    for (int l = tip; links[l].parent_joint >= 0;
         l = model.joints()[links[l].parent_joint].parent_link) {
      joints.push_back(links[l].parent_joint);
    }
    std::reverse(joints.begin(), joints.end());
    // Consecutive fixed transforms fold into the next joint's origin.
    Rigid pending;
    for (int j : joints) {
      const Joint& joint = model.joints()[j];
      pending = pending * Rigid::From(joint.origin);
      if (joint.variable < 0) continue;
      Element e;
      e.origin = pending;
      e.axis = joint.axis;
      e.variable = joint.variable;
      e.prismatic = joint.type == Joint::Type::kPrismatic;
      const auto found = std::find(ik_variables.begin(), ik_variables.end(), joint.variable);
      e.column = found == ik_variables.end() ? -1 : static_cast<int>(found - ik_variables.begin());
      elements_.push_back(e);
      pending = Rigid();
    }
    tail_ = pending;
  }

  // Tip pose and the Jacobian columns of the IK variables.
  Rigid Evaluate(const Eigen::VectorXd& q, JacobianK* jacobian) const {
    Rigid frame = base_;
    Eigen::Vector3d axes[kMaxFixed], points[kMaxFixed];
    std::vector<Eigen::Vector3d> axes_big, points_big;  // only for chains longer than kMaxFixed
    const bool big = elements_.size() > static_cast<size_t>(kMaxFixed);
    if (big) {
      axes_big.resize(elements_.size());
      points_big.resize(elements_.size());
    }
    for (size_t i = 0; i < elements_.size(); ++i) {
      const Element& e = elements_[i];
      frame = frame * e.origin;
      const Eigen::Vector3d axis = frame.r * e.axis;
      (big ? axes_big[i] : axes[i]) = axis;
      (big ? points_big[i] : points[i]) = frame.t;
      const double value = q[e.variable];
      if (e.prismatic) {
        frame.t += axis * value;
      } else {
        frame.r = frame.r * Eigen::AngleAxisd(value, e.axis).toRotationMatrix();
      }
    }
    frame = frame * tail_;
    if (jacobian != nullptr) {
      jacobian->setZero(6, columns_);
      for (size_t i = 0; i < elements_.size(); ++i) {
        const Element& e = elements_[i];
        if (e.column < 0) continue;
        const Eigen::Vector3d& axis = big ? axes_big[i] : axes[i];
        if (e.prismatic) {
          jacobian->col(e.column).head<3>() = axis;
        } else {
          jacobian->col(e.column).head<3>() = axis.cross(frame.t - (big ? points_big[i] : points[i]));
          jacobian->col(e.column).tail<3>() = axis;
        }
      }
    }
    return frame;
  }

 private:
  struct Element {
    Rigid origin;  // joint frame in the previous element's moved frame
    Eigen::Vector3d axis;
    int variable = -1;
    int column = -1;
    bool prismatic = false;
  };
  Rigid base_;
  int columns_;
  std::vector<Element> elements_;
  Rigid tail_;
};

std::string Format3(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

struct Attempt {
  bool converged = false;
  Eigen::VectorXd q;
  Vector6 error;
};

}  // namespace

IkResult SolveIk(const RobotModel& model, const core::Tsr& region, int tip,
                 const Eigen::VectorXd& seed, const core::Pose& base, std::mt19937& rng,
                 const IkOptions& options,
                 const std::function<bool(const Eigen::VectorXd&)>& accept) {
  const int n = model.num_variables();
  if (tip < 0 || tip >= static_cast<int>(model.links().size())) {
    throw std::invalid_argument("SolveIk: tip link index " + std::to_string(tip) +
                                " out of range (robot '" + model.name() + "' has " +
                                std::to_string(model.links().size()) + " links)");
  }
  if (seed.size() != n) {
    throw std::invalid_argument("SolveIk: seed has " + std::to_string(seed.size()) +
                                " values, robot '" + model.name() + "' has " +
                                std::to_string(n) + " variables");
  }
  const std::vector<int> variables =
      options.variables.empty() ? model.ChainVariables(tip) : options.variables;
  for (int v : variables) {
    if (v < 0 || v >= n) {
      throw std::invalid_argument("SolveIk: variable " + std::to_string(v) +
                                  " out of range (robot '" + model.name() + "' has " +
                                  std::to_string(n) + " variables)");
    }
  }
  if (options.restarts < 0 || options.max_iterations < 0 || !(options.tolerance > 0) ||
      !(options.damping >= 0)) {
    throw std::invalid_argument(
        "SolveIk: options need restarts >= 0, max_iterations >= 0, tolerance > 0 and damping >= 0");
  }

  const int k = static_cast<int>(variables.size());
  if (k > kMaxFixed) {
    throw std::invalid_argument("SolveIk: " + std::to_string(k) + " variables; at most " +
                                std::to_string(kMaxFixed) + " are supported");
  }
  const Chain chain(model, tip, variables, base);
  const Region target(region);
  Eigen::VectorXd lower(k), upper(k);
  for (int c = 0; c < k; ++c) {
    const Joint& joint = model.joints()[model.VariableJoint(variables[c])];
    lower[c] = joint.lower;
    upper[c] = joint.upper;
  }
  const double mu_min = options.damping * options.damping;
  auto converged = [&](const Vector6& e) {
    return e.head<3>().norm() <= options.tolerance && e.tail<3>().norm() <= options.tolerance;
  };

  // One damped-least-squares descent from q (IK variables already within limits).
  auto descend = [&](Eigen::VectorXd q) {
    Attempt attempt;
    JacobianK jacobian(6, k);
    Rigid ee = chain.Evaluate(q, &jacobian);
    Vector6 e = target.Error(ee);
    double cost = e.squaredNorm();
    double mu = std::max(mu_min, 1e-12);
    Eigen::VectorXd candidate = q;
    double cost_before = cost;  // cost kStallWindow iterations ago
    for (int iteration = 0; iteration < options.max_iterations && !converged(e); ++iteration) {
      if (iteration > 0 && iteration % kStallWindow == 0) {
        // Out of reach, or held by a limit: the cost creeps towards a floor.
        if (cost > kStallRatio * cost_before) break;
        cost_before = cost;
      }
      // Cap the task-space step so far targets are approached in straight pieces;
      // one factor for both parts keeps it parallel to e, so that with heavy
      // damping the step is plain gradient descent on |e|^2.
      const double p = e.head<3>().norm(), r = e.tail<3>().norm();
      const double scale = std::min({1.0, kMaxPositionStep / std::max(p, 1e-300),
                                     kMaxRotationStep / std::max(r, 1e-300)});
      const Vector6 step_error = e * scale;
      // dq = J^T (J J^T + mu I)^-1 e, without the columns of variables pinned at a
      // limit that the step would push further out.
      JacobianK active = jacobian;
      VectorK dq(k);
      for (int pass = 0; pass < 3; ++pass) {
        Matrix6 a = active * active.transpose();
        a.diagonal().array() += mu;
        dq.noalias() = active.transpose() * a.ldlt().solve(step_error);
        bool changed = false;
        for (int c = 0; c < k; ++c) {
          const double value = q[variables[c]];
          if ((value <= lower[c] && dq[c] < 0) || (value >= upper[c] && dq[c] > 0)) {
            if (active.col(c).squaredNorm() > 0) {
              active.col(c).setZero();
              changed = true;
            }
            dq[c] = 0;
          }
        }
        if (!changed) break;
      }
      const double largest = k > 0 ? dq.cwiseAbs().maxCoeff() : 0.0;
      if (largest > kMaxJointStep) dq *= kMaxJointStep / largest;
      for (int c = 0; c < k; ++c) {
        const int v = variables[c];
        candidate[v] = std::min(std::max(q[v] + dq[c], lower[c]), upper[c]);
      }
      JacobianK candidate_jacobian(6, k);
      const Rigid candidate_ee = chain.Evaluate(candidate, &candidate_jacobian);
      const Vector6 candidate_e = target.Error(candidate_ee);
      const double candidate_cost = candidate_e.squaredNorm();
      if (candidate_cost < cost) {
        q = candidate;
        jacobian = candidate_jacobian;
        e = candidate_e;
        cost = candidate_cost;
        mu = std::max(mu * 0.1, std::max(mu_min, 1e-12));
      } else {
        candidate = q;
        mu *= 10;
        if (mu > kMaxDamping) break;  // a local minimum (or a limit) holds it
      }
    }
    attempt.converged = converged(e);
    attempt.q = std::move(q);
    attempt.error = e;
    return attempt;
  };

  IkResult result;
  const int total = options.restarts + 1;
  int rejected = 0;
  bool have_best = false;
  Attempt best;
  Eigen::VectorXd start = seed;
  for (int c = 0; c < k; ++c) {
    const int v = variables[c];
    start[v] = std::min(std::max(start[v], lower[c]), upper[c]);
  }
  for (int a = 0; a < total; ++a) {
    if (a > 0) {
      for (int c = 0; c < k; ++c) {
        const double lo = std::isfinite(lower[c]) ? lower[c] : -M_PI;
        const double hi = std::isfinite(upper[c]) ? upper[c] : M_PI;
        start[variables[c]] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
    }
    Attempt attempt = descend(start);
    result.attempts = a + 1;
    if (attempt.converged) {
      if (!accept || accept(attempt.q)) {
        result.status = IkResult::Status::kSolved;
        result.residual = region.Displacement(model.LinkPose(attempt.q, tip, base)).norm();
        result.q = std::move(attempt.q);
        return result;
      }
      ++rejected;
      if (!have_best) best = attempt;  // keep some q to return
      continue;
    }
    if (!have_best || attempt.error.squaredNorm() < best.error.squaredNorm() || best.converged) {
      best = std::move(attempt);
      have_best = true;
    }
  }

  result.status = IkResult::Status::kUnreachable;
  result.q = best.q;
  result.residual = region.Displacement(model.LinkPose(best.q, tip, base)).norm();
  const std::string residual = Format3(best.error.head<3>().norm()) + " m / " +
                               Format3(best.error.tail<3>().norm()) + " rad";
  if (rejected == total) {
    result.reason = "all " + std::to_string(total) + " solutions rejected (e.g. in collision)";
  } else if (rejected > 0) {
    result.reason = "unreachable: " + std::to_string(rejected) + " of " + std::to_string(total) +
                    " solutions rejected (e.g. in collision), best residual of the others " +
                    residual;
  } else {
    result.reason =
        "unreachable: best residual " + residual + " after " + std::to_string(total) + " attempts";
  }
  return result;
}

}  // namespace jig::robot
