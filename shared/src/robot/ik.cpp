// Inverse kinematics into a TSR: Levenberg-Marquardt damped least squares on the
// 6-D pose error to the nearest point of the region, with joint-limit clamping,
// from the seed and then from random restarts.

#include <fmt/format.h>
#include <jig/robot/kinematics.h>
#include <jig/robot/robot_model.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jig::robot {
namespace {

constexpr double kTwoPi = 2 * M_PI;
// The most variables IK moves (fixed-size storage in the inner loop).
constexpr int kMaxFixed = 16;
// Per-iteration caps that keep the linearisation honest far from the target.
constexpr double kMaxPositionStep = 0.2;  // m of task-space error per iteration
constexpr double kMaxRotationStep = 0.5;  // rad
constexpr double kMaxJointStep = 0.5;     // rad or m per iteration
constexpr double kMaxDamping = 1e6;       // mu beyond which an attempt is stuck
constexpr int kStallWindow = 10;          // iterations between progress checks
constexpr double kStallRatio = 0.999;     // less than 0.1% lower cost in a window: stalled

using Vector6 = Vector6d;
using JacobianK = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxFixed>;
using VectorK = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxFixed, 1>;

double WrapAngle(double angle) {
  double wrapped = std::remainder(angle, kTwoPi);
  if (wrapped <= -M_PI) wrapped += kTwoPi;
  return wrapped;
}

// The inverse of core::Pose::RpyOf.
Eigen::Matrix3d FromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The region's nearest pose, as the solver sees it: the current pose's region
// coordinates clamped into the bounds (angles the short way round).
class Region {
 public:
  explicit Region(const core::Tsr& tsr)
      : origin_(tsr.origin.ToIsometry()),
        origin_inv_(origin_.inverse()),
        offset_(tsr.offset.ToIsometry()),
        offset_inv_(offset_.inverse()),
        bounds_(tsr.bounds) {}

  // Error (target - current): position, then rotation vector, in the world.
  Vector6 Error(const Eigen::Isometry3d& ee) const {
    const Eigen::Isometry3d w = origin_inv_ * ee * offset_inv_;
    Eigen::Vector3d xyz;
    for (int i = 0; i < 3; ++i) {
      xyz[i] = std::min(std::max(w.translation()[i], bounds_(i, 0)), bounds_(i, 1));
    }
    const Eigen::Vector3d rpy = core::Pose::RpyOf(w.linear());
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
    Eigen::Isometry3d in_region = Eigen::Isometry3d::Identity();
    in_region.linear() = FromRpy(clamped);
    in_region.translation() = xyz;
    return PoseError(origin_ * in_region * offset_, ee);
  }

 private:
  Eigen::Isometry3d origin_, origin_inv_, offset_, offset_inv_;
  Eigen::Matrix<double, 6, 2> bounds_;
};

struct Attempt {
  bool converged = false;
  Eigen::VectorXd q;
  Vector6 error;
};

}  // namespace

IkResult SolveIk(const RobotModel& model, const core::Tsr& region, int tip,
                 const Eigen::VectorXd& seed, const Eigen::Isometry3d& base, std::mt19937& rng,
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
                                " values, robot '" + model.name() + "' has " + std::to_string(n) +
                                " variables");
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
  const KinematicChain chain(model, tip, variables);
  const Eigen::Isometry3d& base_frame = base;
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
    Eigen::Isometry3d ee = chain.Evaluate(q, base_frame, jacobian);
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
      const double scale = std::min(
          {1.0, kMaxPositionStep / std::max(p, 1e-300), kMaxRotationStep / std::max(r, 1e-300)});
      const Vector6 step_error = e * scale;
      // dq = J^T (J J^T + mu I)^-1 e, without the columns of variables pinned at a
      // limit that the step would push further out.
      JacobianK active = jacobian;
      VectorK dq(k);
      for (int pass = 0; pass < 3; ++pass) {
        dq = DampedLeastSquaresStep(active, step_error, mu);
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
      const Eigen::Isometry3d candidate_ee =
          chain.Evaluate(candidate, base_frame, candidate_jacobian);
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
        result.residual =
            region
                .Displacement(core::Pose::FromIsometry(model.LinkPose(attempt.q, tip, base_frame)))
                .norm();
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
  result.residual =
      region.Displacement(core::Pose::FromIsometry(model.LinkPose(best.q, tip, base_frame))).norm();
  const std::string residual = fmt::format("{:.3g} m / {:.3g} rad", best.error.head<3>().norm(),
                                           best.error.tail<3>().norm());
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
