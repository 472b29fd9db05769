#pragma once

#include <jig/dds/endpoint.h>
#include <jig/dds/executor_types.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/participant.h>
#include <jig/dds/plan_channel.h>
#include <jig/dds/truth_channel.h>
#include <jig/dds/world_map_channel.h>
#include <jig/execution/executor.h>
#include <jig/execution/simulator.h>
#include <jig/robot/robot_model.h>
#include <jig/robot_executor/executor_state.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace jig::robot_executor {

struct ExecutorServerOptions {
  double state_rate_hz = 100;  ///< robot state publications per simulated second
  /** Truth publications (the judge's, jig/truth) per simulated second. */
  double truth_rate_hz = 10;
  double speed = 1.0;  ///< simulated seconds per wall second
  /** How long a command waits for the plan it names, and the fixtures the plan's
   * segments are tagged with (they may arrive after the command). */
  std::chrono::milliseconds plan_wait{3000};
  double status_period_s = 0.5;  ///< status at least this often (simulated s), and on every event
  /** 0: the state and status at their rates always. Otherwise, while neither changes
   * (the robot at rest, nothing queued), each is repeated only this often (wall
   * seconds); the state goes at once to a reader matched since the last one. */
  double idle_repeat_s = 0;
  std::size_t recent_events = 32;  ///< events each status sample repeats
  /** Where the executor's state is kept for a restart (SaveExecutorState): at once when a
   * segment starts, after every event, and at least every `state_save_period` (wall
   * time); "" for nowhere. */
  std::string state_file;
  std::chrono::milliseconds state_save_period{20};
  /** Every this many wall seconds Run prints the loop's figures (LoopFigures, one
   * "jig-executor: loop: ..." line on stdout); 0 for never. */
  double loop_report_s = 0;
};

/** The control loop's figures since Run began (wall time). A tick is late when it
 * ends after the moment the next tick is due. */
struct LoopFigures {
  long ticks = 0;
  long late = 0;           ///< ticks that ended after the next one was due
  double late_max_us = 0;  ///< the latest of them, past its deadline
  double wall_s = 0;       ///< wall seconds since Run began

  /** "loop: 10000 ticks in 10.000 s (1000.0 Hz), 3 late (0.0300 %), latest by 812 us". */
  std::string Text() const;
};

/** The executor's DDS side: takes the operators' commands (in order, each waiting
 * for the plan and fixtures it needs), dispatches them to the executor, keeps the
 * executor's fixtures and world map current, and publishes the robot state and the executor
 * status with its recent events, and for the judge alone the simulator's truth about the
 * task objects (jig/truth). Runs on one thread (Run or Tick). */
class ExecutorServer {
 public:
  /** `executor`, `simulator` (the executor's robot) and `model` must outlive this.
   * @throws std::runtime_error if Fast DDS refuses a reader or writer. */
  ExecutorServer(dds::Participant& participant, execution::Executor& executor,
                 const execution::SimulatedRobot& simulator, const robot::RobotModel& model,
                 ExecutorServerOptions options = {});
  ~ExecutorServer();  ///< detaches from the executor's events
  ExecutorServer(const ExecutorServer&) = delete;
  ExecutorServer& operator=(const ExecutorServer&) = delete;

  /** One control cycle: commands, fixtures, Executor::Tick, publications. */
  void Tick();
  /** Ticks, paced at `speed`, until `stop`; returns the ticks run. */
  long Run(const std::atomic<bool>& stop);
  /** The loop's figures of the last Run (the one still running: as of its last report). */
  const LoopFigures& loop_figures() const { return loop_; }

  /** After a restart, before the first Tick: events count on from the saved count, and
   * the executor is told which segments started before (RestoreStarted). The simulator's
   * part of `saved` must have been restored before the executor was made. */
  void Restore(const SavedExecutorState& saved);

  /** The commands the server knows, in the table's order. */
  static std::vector<std::string> CommandNames();

 private:
  struct Pending {
    dds::ExecutorCommand command;
    std::chrono::steady_clock::time_point received;
    std::string writer;  // the GUID of the writer it came from
  };
  // A handler returns false when the command is malformed (wrong values).
  using Handler = std::function<bool(ExecutorServer&, const dds::ExecutorCommand&)>;
  static const std::map<std::string, Handler>& Handlers();

  class CommandListener;
  /** Takes the commands that arrived; from the emergency-stop topic only stops. */
  void OnCommands(bool estop_topic);
  void OnEvent(const execution::ExecutorEvent& event);
  bool Ready(const Pending& pending) const;
  void Handle(const Pending& pending);
  void Refuse(execution::ExecutorEvent::Kind kind, const std::string& text);
  bool StateDue();
  void PublishState();
  void PublishTruth();
  void PublishStatus(bool only_if_changed = false);
  void SaveState();

  bool Execute(const dds::ExecutorCommand& c);
  bool Preview(const dds::ExecutorCommand& c);
  bool Teleop(const dds::ExecutorCommand& c);
  bool Drive(const dds::ExecutorCommand& c);
  bool Gripper(const dds::ExecutorCommand& c);

  dds::Participant& participant_;
  execution::Executor& executor_;
  const execution::SimulatedRobot& simulator_;
  const robot::RobotModel& model_;
  ExecutorServerOptions options_;
  LoopFigures loop_;
  dds::TruthPublisher truth_writer_;

  std::atomic<std::uint64_t> fixture_changes_{1};
  std::uint64_t fixtures_seen_ = 0;
  dds::FixtureSession fixtures_;
  dds::PlanClient plans_;

  // Commands are durable: one stamped before since_ns_, or not after the last one handled
  // from its writer (each writer's arrive in order), came from the writers' history and is
  // not run (again).
  std::int64_t since_ns_ = 0;
  std::map<std::string, std::int64_t> handled_ns_;  // by writer; the control thread's

  std::mutex command_mutex_;
  std::deque<Pending> arrived_;   // filled by the middleware, under command_mutex_
  std::deque<Pending> deferred_;  // the control thread's: commands keep their order

  std::deque<execution::ExecutorEvent> recent_;
  std::uint64_t event_count_ = 0;
  std::string last_stop_;
  bool status_dirty_ = true;
  bool save_now_ = false;
  std::chrono::steady_clock::time_point next_save_{};
  double next_state_ = 0, next_status_ = 0, next_truth_ = 0;
  // What the last state and status said (time and stamp aside), when they went and to
  // how many readers: unchanged ones are repeated only every idle_repeat_s.
  std::vector<double> state_sent_;
  std::string state_mode_sent_;
  std::string status_sent_;
  std::chrono::steady_clock::time_point state_sent_at_{}, status_sent_at_{};
  int state_readers_ = 0;
  // The trace sent last per object, and when: it goes out only when it grew, at
  // most once a second.
  std::map<std::string, std::pair<std::size_t, std::chrono::steady_clock::time_point>> trace_sent_;

  // The latest world map, decoded by the middleware's thread, handed to the
  // executor by the control thread.
  std::mutex world_mutex_;
  std::shared_ptr<const octomap::OcTree> world_;
  bool world_changed_ = false;
  dds::WorldMapSubscriber world_reader_;

  std::uint32_t joint_names_id_ = 0;  // of the model's variables, as the description says
  dds::Writer state_writer_, status_writer_, description_writer_;
  std::unique_ptr<CommandListener> command_listener_, estop_listener_;
  dds::Reader command_reader_, estop_reader_;  // last: closed first
};

}  // namespace jig::robot_executor
