#pragma once

// The operator's guided hand in the client: a device, the guidance core over the
// session's fixtures, and the commanded pose streamed to the executor in Tel mode.

#include <jig/core/tools.h>
#include <jig/dds/executor_channel.h>
#include <jig/dds/fact_channel.h>
#include <jig/dds/fixture_session.h>
#include <jig/guidance/hand.h>
#include <jig/robot/robot_model.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace jig::client {

/** A device that also plays scripted intended motions (`hand move` with a real device). */
class ScriptedDevice : public guidance::HandDevice {
 public:
  explicit ScriptedDevice(std::unique_ptr<guidance::HandDevice> inner) : inner_(std::move(inner)) {}
  bool force_feedback() const override { return inner_ && inner_->force_feedback(); }
  guidance::DeviceMotion Read(double dt) override;
  void Render(const Eigen::Vector3d& f, const Eigen::Vector3d& t) override {
    if (inner_) inner_->Render(f, t);
  }
  /** Adds a motion (device frame, m and rad) played at `speed` (m/s of the device). */
  void Add(const Eigen::Vector3d& translation, const Eigen::Vector3d& rotation, double speed);
  bool idle() const { return remaining_.norm() < 1e-12 && turn_.norm() < 1e-12; }
  guidance::HandDevice* inner() { return inner_.get(); }

 private:
  std::unique_ptr<guidance::HandDevice> inner_;
  Eigen::Vector3d remaining_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d turn_ = Eigen::Vector3d::Zero();
  double speed_ = 0.05;
};

/** Keyboard jogging: a key held (repeating) moves the device at a set speed. */
class KeysDevice : public guidance::HandDevice {
 public:
  guidance::DeviceMotion Read(double dt) override;
  /** Handles one key; false if it is not a jogging key. */
  bool Key(char key);
  double speed() const { return speed_; }

 private:
  std::mutex mutex_;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d turn_rate_ = Eigen::Vector3d::Zero();
  double hold_s_ = 0;  // left of the last key's motion
  double speed_ = 0.02;
};

/** A 3D mouse through spacenavd. @throws std::runtime_error saying why there is none. */
std::unique_ptr<guidance::HandDevice> OpenSpacenav();

/** A fixture the hand is near, as `hand status` lists it. */
struct ActiveFixture {
  std::string name;
  double distance_m = 0;
};

struct FiredCommand {
  std::string fixture;
  std::string action;
  double time_s = 0;  ///< since the hand started
};

struct HandStatus {
  bool running = false;
  std::string device, tool;
  std::vector<ActiveFixture> active;  ///< nearest first
  std::string snapped;                ///< empty: none
  core::Pose hand;                    ///< the hand's tool pose (world)
  core::Pose commanded;               ///< the commanded tool pose (world)
  core::Pose commanded_tcp;           ///< what the executor is sent
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  std::vector<FiredCommand> fired;
  std::vector<std::string> facts;
  std::vector<std::string> skipped;  ///< fixtures that cannot guide now, with why
  double zoom = 1;
  core::Pose camera;
  bool force_feedback = false;
  double t_s = 0;
};

class HandSession {
 public:
  /** `facts` (optional): the facts every operator shares, which activation reads.
   * `model` (optional): the robot, whose links fixtures may ride on; they are placed
   * from the latest robot state, so that they move with the robot. */
  HandSession(dds::FixtureSession& fixtures, dds::ExecutorClient& executor,
              dds::FactChannel* facts = nullptr, const robot::RobotModel* model = nullptr);
  ~HandSession();
  HandSession(const HandSession&) = delete;
  HandSession& operator=(const HandSession&) = delete;

  /** Starts the hand at the robot's tool.
   * @throws std::invalid_argument for an unknown tool; std::runtime_error when
   *         there is no robot state or the device cannot be opened. */
  void Start(guidance::DeviceKind device, const std::string& tool);
  void Stop();
  bool running() const { return running_; }

  /** @throws std::invalid_argument for a zoom that is not > 0. */
  void SetCamera(const core::Pose& pose, double zoom);
  guidance::CameraView camera() const;
  /** Sets a fact of this hand only (a client without shared facts).
   * @throws std::invalid_argument for a bad fact name; nothing changes then. */
  void SetFact(const std::string& name, bool holds);
  /** Takes the shared facts that hold now (also done every refresh). */
  void SyncFacts();
  std::vector<std::string> facts() const;

  /** The hand intends a motion (device frame: m, rad) at `speed` (m/s in the world). */
  void Move(const Eigen::Vector3d& translation, const Eigen::Vector3d& rotation, double speed);
  /** Waits until the hand is at rest (the simulated one: settled) and its last
   * command went out; false on timeout. */
  bool WaitSettled(std::chrono::milliseconds timeout, const std::atomic<bool>* interrupt);

  HandStatus status() const;
  /** One line for the prompt: the active fixtures and the distance to the nearest. */
  std::string PromptLine() const;
  KeysDevice* keys() { return keys_; }
  /** Called (on the hand's thread) when a command fixture fires. */
  void OnFired(std::function<void(const FiredCommand&)> on_fired) {
    on_fired_ = std::move(on_fired);
  }

 private:
  void Loop();
  void Refresh();
  void Send(bool force);
  /** Publishes the compiled set again with its link fixtures where the links are now. */
  void Place();
  /** The robot's links at its latest state (nothing known without a model or a state). */
  core::LinkPoseProvider Links() const;

  dds::FixtureSession& fixtures_;
  dds::ExecutorClient& executor_;
  dds::FactChannel* shared_facts_ = nullptr;
  const robot::RobotModel* model_ = nullptr;
  std::shared_ptr<const guidance::FieldSet> compiled_;  // as compiled, before Moved()
  guidance::Guide guide_;
  mutable std::mutex mutex_;
  guidance::CameraView camera_;
  guidance::Conditions conditions_;
  std::unique_ptr<ScriptedDevice> device_;
  guidance::SimHand* sim_ = nullptr;
  KeysDevice* keys_ = nullptr;
  std::unique_ptr<guidance::Hand> hand_;
  const core::ToolSpec* tool_ = nullptr;
  std::string device_name_;
  core::Pose sent_tcp_;
  core::Pose commanded_tcp_;
  bool unsent_ = false;
  HandStatus snapshot_;
  std::vector<FiredCommand> fired_;
  core::FixtureMap compiled_from_;
  std::vector<std::string> skipped_;
  std::function<void(const FiredCommand&)> on_fired_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace jig::client
