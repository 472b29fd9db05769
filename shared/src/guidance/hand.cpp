#include <jig/guidance/hand.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jig::guidance {

const char* DeviceName(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::kSim:
      return "sim";
    case DeviceKind::kKeys:
      return "keys";
    case DeviceKind::kSpacenav:
      return "spacenav";
  }
  return "?";
}

DeviceKind ParseDevice(const std::string& name) {
  for (DeviceKind k : {DeviceKind::kSim, DeviceKind::kKeys, DeviceKind::kSpacenav}) {
    if (name == DeviceName(k)) return k;
  }
  throw std::invalid_argument("unknown device '" + name + "' (known: sim, keys, spacenav)");
}

namespace {

Eigen::Quaterniond FromRotationVector(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle < 1e-15) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

void Clamp(Eigen::Vector3d* v, double max) {
  const double n = v->norm();
  if (n > max && n > 0) *v *= max / n;
}

// The minimum-jerk profile from 0 to 1 (Flash & Hogan 1985).
double MinimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10 - 15 * s + 6 * s * s);
}

}  // namespace

// ---------------------------------------------------------------------------

Hand::Hand(HandDevice* device, Guide* guide, HandOptions options)
    : device_(device), guide_(guide), options_(options) {}

void Hand::Start(const core::Pose& tool_in_world, double t_s) {
  pose_ = tool_in_world;
  velocity_.setZero();
  t_ = t_s;
  last_ = nullptr;
  guide_->Reset();
}

const GuideOutput& Hand::Step(double t_s) {
  const double dt = std::max(0.0, t_s - t_);
  t_ = t_s;
  const DeviceMotion m = device_->Read(dt);
  Eigen::Vector3d dp = camera_.MotionToWorld(m.translation);
  Eigen::Vector3d dr = camera_.RotationToWorld(m.rotation);
  if (!device_->force_feedback() && last_ != nullptr) {
    // Admittance: a device that cannot push back gets the clue as a velocity bias.
    dp += options_.admittance * last_->force * dt;
    dr += options_.turn_admittance * last_->torque * dt;
  }
  if (dt > 0) {
    Clamp(&dp, options_.max_speed * dt);
    Clamp(&dr, options_.max_turn * dt);
    const double a = std::min(1.0, dt / options_.speed_filter_s);
    velocity_ += a * (dp / dt - velocity_);
  }
  pose_.position += dp;
  pose_.orientation = (FromRotationVector(dr) * pose_.orientation).normalized();
  const GuideOutput& out = guide_->Tick(pose_, velocity_.norm(), t_s);
  device_->Render(camera_.ForceToDevice(out.force), camera_.TorqueToDevice(out.torque));
  last_ = &out;
  return out;
}

// ---------------------------------------------------------------------------

SimHand::SimHand(const CameraView* view, SimHandOptions options)
    : view_(view), options_(options), rng_(options.seed) {
  std::uniform_real_distribution<double> angle(0, 2 * M_PI);
  phase_xyz_ = Eigen::Vector3d(angle(rng_), angle(rng_), angle(rng_));
}

void SimHand::Render(const Eigen::Vector3d& force, const Eigen::Vector3d&) { felt_ = force; }

void SimHand::AimAt(const Eigen::Vector3d& goal, const Eigen::Vector3d& seen,
                    const Eigen::Vector3d& turn, double max_speed) {
  goal_ = goal;
  seen_ = seen;
  seen_snapped_ = false;
  max_speed_ = max_speed > 0 ? max_speed : 0.1;
  movements_ = 0;
  turn_ = view_->RotationToDevice(turn);
  turned_.setZero();
  Plan(seen);
}

void SimHand::See(const Eigen::Vector3d& commanded, bool snapped) {
  seen_ = commanded;
  seen_snapped_ = snapped;
}

void SimHand::Plan(const Eigen::Vector3d& seen) {
  // A submovement aimed from where the tool is seen; its endpoint scatter grows
  // with the distance moved (impulse variability), with a floor for small ones.
  const Eigen::Vector3d error = view_->MotionToDevice(goal_ - seen);
  const double d = error.norm();
  const double sigma = std::max(options_.aim_error_min_m, options_.aim_error_fraction * d);
  const Eigen::Vector3d scatter(normal_(rng_), normal_(rng_), normal_(rng_));
  start_ = x_;
  target_ = x_ + error + sigma * scatter;
  const double tolerance = options_.tolerance_m * view_->zoom();
  const double fitts = options_.fitts_a_s + options_.fitts_b_s * std::log2(1 + d / tolerance);
  duration_ = std::max(fitts, (d / view_->zoom()) / max_speed_);
  phase_ = Phase::kMoving;
  phase_t_ = 0;
  ++movements_;
}

DeviceMotion SimHand::Read(double dt) {
  t_ += dt;
  phase_t_ += dt;
  Eigen::Vector3d intended = target_;
  DeviceMotion motion;
  if (phase_ == Phase::kMoving) {
    const double s = duration_ > 0 ? phase_t_ / duration_ : 1;
    intended = start_ + (target_ - start_) * MinimumJerk(s);
    if (movements_ == 1) {
      const Eigen::Vector3d turned = turn_ * MinimumJerk(s);
      motion.rotation = turned - turned_;
      turned_ = turned;
    }
    if (s >= 1) {
      phase_ = Phase::kReacting;
      phase_t_ = 0;
    }
  } else if (phase_ == Phase::kReacting && phase_t_ >= options_.reaction_s) {
    const double error = (goal_ - seen_).norm();
    if (seen_snapped_ || error <= options_.tolerance_m || movements_ > options_.max_corrections) {
      phase_ = Phase::kSettled;
    } else {
      Plan(seen_);
    }
  }
  // The arm holds its intended posture like a spring-damper against the clue.
  const Eigen::Vector3d a =
      (options_.stiffness_n_m * (intended - x_) - options_.damping_n_s_m * v_ + felt_) /
      options_.mass_kg;
  v_ += a * dt;
  x_ += v_ * dt;
  const double w = 2 * M_PI * options_.tremor_hz * t_;
  const Eigen::Vector3d tremor(std::sin(w + phase_xyz_.x()), std::sin(w + phase_xyz_.y()),
                               std::sin(w + phase_xyz_.z()));
  const Eigen::Vector3d out = x_ + options_.tremor_m * tremor;
  motion.translation = out - out_;
  out_ = out;
  return motion;
}

}  // namespace jig::guidance
