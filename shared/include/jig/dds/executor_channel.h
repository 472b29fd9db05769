#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "jig/core/pose.h"
#include "jig/dds/participant.h"

namespace jig::dds {

/** The robot's state as the executor publishes it (topic jig/robot_state). */
struct RobotStateView {
  bool valid = false;  ///< false until a state arrived
  double sim_time_s = 0;
  std::vector<std::string> joint_names;
  Eigen::VectorXd q, qd;
  double base_x = 0, base_y = 0, base_yaw = 0;
  core::Pose tcp;
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
  double gripper_opening = 0;
  std::string grasped;
  std::string mode;
  /** The simulator's task objects: true pose and joint angles (rad) by name;
   * a wall's cut trace (world points of the bit tip inside it, in cut order). */
  struct Object {
    std::string name, kind;
    core::Pose pose;
    std::vector<double> angles;
    std::vector<Eigen::Vector3d> trace;
    std::size_t trace_count = 0;  ///< points of the whole trace (trace may lag behind by up to a second)
  };
  std::vector<Object> objects;
  core::Pose base() const;
};

/** One executor event (mode change, segment start/end, stop with its reason). */
struct ExecutorEventView {
  std::uint64_t index = 0;  ///< 0-based, in the order the executor recorded them
  std::int64_t stamp_ns = 0;
  double sim_time_s = 0;
  std::string type, segment, detail;  ///< detail is for people
  // type "command" only: the command as it arrived, and the link delay.
  std::string command, operator_name, plan_id;
  int step = -1;        ///< 0-based; -1: every step / none
  double delay_ms = 0;  ///< ms from sending to arrival (wall clocks)
};

/** The executor's status (topic jig/executor_status). */
struct ExecutorStatusView {
  bool valid = false;
  std::string mode, state, current_segment, last_stop_reason;
  std::vector<std::string> queue;
  std::uint64_t event_count = 0;
};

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
   * teleop, drive, gripper). @throws std::runtime_error if the write is refused. */
  void Send(const std::string& command, const std::string& plan_id = "", int step = -1,
            const std::vector<double>& values = {});
  int MatchedExecutors() const;
  RobotStateView state() const;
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
  Participant& participant_;
  std::string operator_;
  std::function<void(const ExecutorEventView&)> on_event_;
  std::uint64_t sequence_ = 0;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  RobotStateView state_;
  ExecutorStatusView status_;
  std::vector<ExecutorEventView> events_;
  std::unique_ptr<Listener> state_listener_, status_listener_;
  eprosima::fastdds::dds::DataWriter* command_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* state_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* status_reader_ = nullptr;
};

}  // namespace jig::dds
