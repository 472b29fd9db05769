#pragma once

#include <jig/core/pose.h>
#include <jig/guidance/camera.h>
#include <jig/guidance/guide.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace jig::guidance {

/** The operator's input devices. */
enum class DeviceKind {
  kSim,       ///< the simulated operator hand (tests, demos, benchmarks)
  kKeys,      ///< keyboard jogging in the interactive terminal
  kSpacenav,  ///< a 3D mouse through spacenavd (libspnav)
};

/** "sim", "keys", "spacenav". */
const char* DeviceName(DeviceKind kind);
/** @throws std::invalid_argument "unknown device 'X' (known: sim, keys, spacenav)". */
DeviceKind ParseDevice(const std::string& name);

/** What a device moved since it was last read, in its own frame (see CameraView). */
struct DeviceMotion {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();     ///< rotation vector, rad
};

/** A 6-DOF input device. One that renders forces (a haptic master arm) says so;
 * the others get the clue as a velocity bias (admittance) instead. */
class HandDevice {
 public:
  virtual ~HandDevice() = default;
  virtual bool force_feedback() const { return false; }
  /** The motion since the last read, `dt` s ago. */
  virtual DeviceMotion Read(double dt) = 0;
  /** The clue to render, in the device frame (N, N m). Ignored without force feedback. */
  virtual void Render(const Eigen::Vector3d& /*force*/, const Eigen::Vector3d& /*torque*/) {}
};

struct HandOptions {
  /** Without force feedback the clue moves the hand at this velocity per newton (m/s/N). */
  double admittance = 0.02;
  /** ... and turns it at this rate per newton metre (rad/s/(N m)). */
  double turn_admittance = 0.5;
  /** The hand's tool never moves faster than this (m/s, the executor's teleoperation speed). */
  double max_speed = 0.1;
  double max_turn = 0.5;  ///< rad/s
  /** s: the hand's speed (for snapping's "at rest") is its velocity low-passed over this. */
  double speed_filter_s = 0.1;
};

/** The hand loop: reads a device, maps its motion through the camera view, adds
 * the clue's velocity bias for devices without force feedback, and ticks the
 * guide. Allocation-free per Step. */
class Hand {
 public:
  /** @pre device and guide outlive the hand. */
  Hand(HandDevice* device, Guide* guide, HandOptions options = {});

  /** Puts the hand's tool at `tool_in_world` (where the robot's tool is) at time `t_s`. */
  void Start(const core::Pose& tool_in_world, double t_s);
  void SetCamera(const CameraView& view) { camera_ = view; }
  const CameraView& camera() const { return camera_; }
  /** One step at time `t_s`: device, mapping, guide, clue to the device. */
  const GuideOutput& Step(double t_s);
  /** The hand's tool pose in the world (before snapping). */
  const core::Pose& pose() const { return pose_; }
  /** m/s, low-passed. */
  double speed() const { return velocity_.norm(); }
  const GuideOutput* last() const { return last_; }

 private:
  HandDevice* device_;
  Guide* guide_;
  HandOptions options_;
  CameraView camera_;
  core::Pose pose_;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  double t_ = 0;
  const GuideOutput* last_ = nullptr;
};

/** Figures of the simulated hand, see docs/benchmarks.md for their sources. */
struct SimHandOptions {
  double mass_kg = 1.0;        ///< effective mass of hand and device
  double stiffness_n_m = 300;  ///< the arm's endpoint stiffness while holding a posture
  double damping_n_s_m = 25;   ///< its damping (about 0.7 of critical with mass and stiffness)
  double aim_error_fraction = 0.04;  ///< endpoint scatter (SD per axis) per distance moved
  double aim_error_min_m = 0.0007;   ///< the SD of even the smallest correction (per axis)
  double tremor_m = 0.0005;          ///< amplitude of physiological tremor per axis
  double tremor_hz = 9;              ///< its frequency (8 to 12 Hz)
  double reaction_s = 0.25;          ///< seeing the result before correcting
  double fitts_a_s = 0.1;            ///< movement time a + b log2(1 + D / tolerance)
  double fitts_b_s = 0.12;           ///< s per bit
  double tolerance_m = 0.001;        ///< what the operator aims to be within
  int max_corrections = 8;           ///< gives up correcting after these many
  std::uint64_t seed = 1;
};

/** A human-like operator hand on a force-feedback device: goal-directed (a
 * primary movement, then corrective submovements after seeing the result, each
 * with an aiming error that grows with its distance), with physiological tremor,
 * and feeling the clue force as a spring-damper does (the arm's stiffness and
 * damping hold its intended posture against it). It works in device space and
 * sees the world through the camera view. */
class SimHand : public HandDevice {
 public:
  /** @pre view outlives the hand. */
  SimHand(const CameraView* view, SimHandOptions options = {});

  bool force_feedback() const override { return true; }
  DeviceMotion Read(double dt) override;
  void Render(const Eigen::Vector3d& force, const Eigen::Vector3d& torque) override;

  /** The operator decides to bring the tool (now seen at `seen`) to `goal` (world,
   * m), turning it by `turn` (world rotation vector, rad) on the way, no faster
   * than `max_speed` (m/s in the world). */
  void AimAt(const Eigen::Vector3d& goal, const Eigen::Vector3d& seen,
             const Eigen::Vector3d& turn = Eigen::Vector3d::Zero(), double max_speed = 0.1);
  /** What the operator sees: the commanded tool position, and whether the system
   * snapped it onto a feature (which the operator accepts). */
  void See(const Eigen::Vector3d& commanded, bool snapped);
  /** Done: within tolerance, snapped, or given up. */
  bool settled() const { return phase_ == Phase::kSettled; }
  int movements() const { return movements_; }
  const Eigen::Vector3d& goal() const { return goal_; }

 private:
  enum class Phase { kSettled, kMoving, kReacting };
  void Plan(const Eigen::Vector3d& seen);

  const CameraView* view_;
  SimHandOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Phase phase_ = Phase::kSettled;
  double t_ = 0;
  double phase_t_ = 0;
  double duration_ = 0;
  double max_speed_ = 0.1;
  int movements_ = 0;
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();  // world
  Eigen::Vector3d seen_ = Eigen::Vector3d::Zero();
  bool seen_snapped_ = false;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();  // device
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d felt_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d phase_xyz_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d out_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d turn_ = Eigen::Vector3d::Zero();  // device rotation still to make
  Eigen::Vector3d turned_ = Eigen::Vector3d::Zero();
};

}  // namespace jig::guidance
