#pragma once

#include <jig/dds/endpoint.h>
#include <jig/dds/executor_types.h>
#include <jig/dds/participant.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace jig::dds {

/** An operator's side of the executor: sends commands, watches state, status
 * and events. Thread-safe. */
class ExecutorClient {
 public:
  /** `on_event` runs on a middleware thread once for every new executor event. */
  ExecutorClient(Participant& participant, std::string operator_name,
                 std::function<void(const ExecutorEventView&)> on_event);
  ~ExecutorClient();
  ExecutorClient(const ExecutorClient&) = delete;
  ExecutorClient& operator=(const ExecutorClient&) = delete;

  /** Sends a command (execute, step, pause, resume, abort, clear, estop, release,
   * teleop, drive, gripper); `estop` goes on the emergency-stop topic, which every role
   * may write. @throws std::runtime_error if the write is refused. */
  void Send(const std::string& command, const std::string& plan_id = "", int step = -1,
            const std::vector<double>& values = {});
  int MatchedExecutors() const;
  /** The latest robot state, its joint_names filled in from the robot description when
   * one with its joint_names_id arrived (empty otherwise). */
  RobotStateView state() const;
  /** state(), waiting for a first sample when there is none yet: up to `match` for an
   * executor to be matched (discovery takes a moment), then up to `first` for its first
   * state (best effort, so it may come after the match). valid false if none came. */
  RobotStateView WaitForState(std::chrono::milliseconds match = std::chrono::seconds(5),
                              std::chrono::milliseconds first = std::chrono::seconds(2)) const;
  /** The robot's joint names (valid false until they arrived). */
  RobotDescriptionView description() const;
  ExecutorStatusView status() const;
  std::vector<ExecutorEventView> events() const;  ///< every event seen
  /** Waits until `done(status, events)` holds; true if it did within `timeout`. */
  bool WaitUntil(const std::function<bool(const ExecutorStatusView&,
                                          const std::vector<ExecutorEventView>&)>& done,
                 std::chrono::milliseconds timeout) const;

 private:
  class Listener;
  void OnState();
  void OnStatus();
  void OnDescription();
  Participant& participant_;
  std::string operator_;
  std::function<void(const ExecutorEventView&)> on_event_;
  std::uint64_t sequence_ = 0;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  RobotStateView state_;
  RobotDescriptionView description_;
  ExecutorStatusView status_;
  std::vector<ExecutorEventView> events_;
  std::unique_ptr<Listener> state_listener_, status_listener_, description_listener_;
  Writer command_writer_, estop_writer_;
  Reader state_reader_, status_reader_, description_reader_;
};

}  // namespace jig::dds
