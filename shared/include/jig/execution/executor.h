#pragma once

#include <jig/core/fixture.h>
#include <jig/execution/controllers.h>
#include <jig/execution/robot_interface.h>
#include <jig/execution/segment_validation.h>
#include <jig/plan/plan_result.h>
#include <jig/robot/robot_model.h>

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace jig::execution {

/** Operating modes (the paper's): trajectory, end-effector teleoperation, driving. */
enum class Mode { kTrj, kTel, kDrv };
const char* ModeName(Mode mode);  ///< "Trj", "Tel", "Drv"

/** What the executor records (and the DDS service will publish). */
struct ExecutorEvent {
  enum class Kind {
    kModeChanged,
    kQueued,
    kDuplicate,  ///< a segment id seen before: ignored
    kSegmentStarted,
    kSegmentAdjusted,  ///< fixtures moved within tolerance: the segment was adjusted
    kSegmentEnded,
    kSegmentRefused,  ///< validation or limits refused it; later segments of its plan dropped
    kStopped,         ///< a running segment stopped: wrench limit, teleoperation, mode change
    kPaused,
    kResumed,
    kAborted,
    kCleared,
    kEStop,
    kEStopReleased,
    kGripper,
    kPreview,        ///< the outcome of a preview (the robot did not move)
    kMotionStarted,  ///< a teleoperation or driving motion began ("teleop", "drive")
    kMotionEnded,    ///< ... reached its goal
    kCommand,  ///< an operator's command arrived: "execute p1 from ana, 0.4 ms after it was sent"
  };
  double time = 0;           ///< robot time (s)
  std::int64_t wall_ns = 0;  ///< wall clock, ns since the epoch
  Kind kind = Kind::kQueued;
  std::string segment_id;  ///< "plan_id/step", or ""
  std::string text;        ///< human reason / detail
  Wrench wrench;           ///< measured (stops) or peak (segment end)
  // kCommand only: the command as it arrived (`text` says the same for people).
  std::string command;        ///< "execute", "pause", ...
  std::string operator_name;  ///< who sent it
  std::string plan_id;        ///< the plan it names, or ""
  int step = -1;              ///< the step it names (0-based), -1: every step / none
  double delay_ms = 0;        ///< the link delay: ms from sending to arrival (wall clocks)
};
const char* EventKindName(ExecutorEvent::Kind kind);

struct ExecutorOptions {
  std::string tip_link = "gripper_tcp";
  double dt = 1e-3;  ///< s per Tick
  ValidationOptions validation;
  SafetyLimits limits;
  JointGains joint_gains;
  ImpedanceGains impedance_gains;
  double teleop_speed = 0.1;  ///< m/s of the tcp in Tel
  double teleop_turn = 0.5;   ///< rad/s of the tcp in Tel
  double drive_speed = 0.3;   ///< m/s of the base in Drv
  double drive_turn = 0.5;    ///< rad/s of the base in Drv
  /** m: adjusted segments are checked for collisions at states no point of the
   * robot moves more than this between. */
  double max_sweep = 0.01;
};

/** The outcome of a segment run on the operators' model (Executor::Preview). */
struct PreviewResult {
  bool ok = false;      ///< ran to its end
  std::string reason;   ///< why not
  Eigen::VectorXd q;    ///< final configuration
  core::Pose tcp;       ///< final tcp pose (world)
  Wrench peak;          ///< largest wrist wrench (by force)
  double duration = 0;  ///< s of robot time
};

/** The robot executor's core: a queue of segments, validated just before each
 * runs, executed by the controller the segment names, supervised (pause,
 * resume, step, abort, estop, wrench limit), plus teleoperation and driving.
 * Not thread-safe: the service calls it from one thread (or under a lock),
 * Tick() once per 1 ms control cycle. */
class Executor {
 public:
  enum class State { kIdle, kExecuting, kPaused, kEStopped };

  /** @throws std::invalid_argument if the tip link is unknown or robot is null. */
  Executor(const robot::RobotModel& model, std::unique_ptr<RobotInterface> robot,
           ExecutorOptions options = {});

  static std::string SegmentId(const std::string& plan_id, int step) {
    return plan_id + "/" + std::to_string(step);
  }
  /** Queues `segment` as id plan_id/step. A segment id seen before (queued, run
   * or refused) is ignored: false, and a kDuplicate event. */
  bool Enqueue(const std::string& plan_id, const plan::Segment& segment);
  std::size_t queue_size() const { return queue_.size(); }
  /** The ids of the segments that started (ran, in full or in part), in order, including
   * those restored by RestoreStarted. */
  const std::vector<std::string>& started() const { return started_; }
  /** After a restart: the segments that started before it never run again (Enqueue
   * ignores them, saying so), and `interrupted`, the one running when the previous
   * executor died, is reported stopped (a kStopped event) so that whoever waits for it
   * hears. Call before the first Tick. */
  void RestoreStarted(const std::vector<std::string>& ids, const std::string& interrupted);
  /** The ids of the queued segments, next first (the running one is active_id()). */
  std::vector<std::string> queued_ids() const {
    std::vector<std::string> ids;
    for (const Queued& q : queue_) ids.push_back(q.id);
    return ids;
  }
  /** The fixtures segments are validated against (the latest the service knows). */
  void SetFixtures(core::FixtureMap fixtures) { fixtures_ = std::move(fixtures); }
  /** The world map that segments adjusted for moved fixtures are checked against
   * again (CheckSegmentCollisions); nullptr: none yet, and an adjusted segment is
   * refused (it was never checked where it now goes). */
  void SetWorld(std::shared_ptr<const octomap::OcTree> world);

  /** Runs queued segments one after the other (mode Trj). */
  void Run();
  /** Runs the next segment, then waits. */
  void Step();
  void Pause();
  void Resume();
  /** Stops the running segment (holding where it is) and stops the queue. */
  void Abort(const std::string& why = "aborted by the operator");
  /** Empties the queue (not the running segment). */
  void Clear();
  /** Brakes at once; everything stops until ReleaseEStop(). */
  void EStop();
  void ReleaseEStop();

  /** Changing mode stops a running segment (fail-over). */
  void SetMode(Mode mode);
  /** Tel: moves the tcp by `translation` (m) and `rotation` (rotation vector,
   * rad), both in the world, at a bounded speed, by resolved-rate IK. Switches to
   * Tel, interrupting a running trajectory. Moves add up. */
  void Teleop(const Eigen::Vector3d& translation,
              const Eigen::Vector3d& rotation = Eigen::Vector3d::Zero());
  /** Drv: moves the base by (dx, dy, dyaw) in its own frame at a bounded speed. */
  void Drive(const Eigen::Vector3d& delta);
  void SetGripper(bool closed);

  /** One control cycle. */
  void Tick();

  /** Runs `segment` on the operators' model (RobotInterface::CloneRobotOnly: the robot
   * alone from its current state; the fixtures and the world map as now) until it ends, is
   * refused or stopped, or `timeout_s` of robot time. It knows nothing of the objects'
   * true poses or their dynamics. The robot does not move. */
  PreviewResult Preview(const plan::Segment& segment, double timeout_s = 60) const;
  /** Records an event that happened outside the queue (a preview's outcome, a
   * command the service could not act on). */
  void Note(ExecutorEvent::Kind kind, const std::string& segment_id, const std::string& text) {
    Record(kind, segment_id, text);
  }
  /** Records an operator's command as it arrived (a kCommand event with its typed
   * fields and a text for people: "execute p1 from ana, 0.40 ms after it was sent"). */
  void NoteCommand(const std::string& command, const std::string& operator_name,
                   const std::string& plan_id, int step, double delay_ms);

  Mode mode() const { return mode_; }
  State state() const;
  /** A segment is running, or queued while running. */
  bool busy() const { return active_ != nullptr || (auto_run_ && !queue_.empty()); }
  const std::string& active_id() const { return active_id_; }
  const RobotState& robot_state() const { return state_; }
  /** Largest wrist wrench (by force) of the running or last segment. */
  const Wrench& peak_wrench() const { return peak_; }
  const std::vector<ExecutorEvent>& events() const { return events_; }
  std::vector<ExecutorEvent> TakeEvents();
  void SetEventCallback(std::function<void(const ExecutorEvent&)> callback) {
    callback_ = std::move(callback);
  }
  RobotInterface& robot() { return *robot_; }
  const std::vector<int>& arm_variables() const { return arm_; }

 private:
  struct Queued {
    std::string id;
    plan::Segment segment;
  };
  void Record(ExecutorEvent::Kind kind, const std::string& id, const std::string& text,
              const Wrench& wrench = {});
  // Stamps `e` with the simulated and wall times, keeps it and hands it to the callback.
  void Record(ExecutorEvent e);
  void StartNext();
  void EndActive(ExecutorEvent::Kind kind, const std::string& text, const Wrench& wrench);
  void HoldHere();
  std::unique_ptr<Controller> MakeController(const plan::Segment& segment) const;
  Eigen::VectorXd TeleopTorque();
  Eigen::VectorXd DriveTorque();

  const robot::RobotModel& model_;
  std::unique_ptr<RobotInterface> robot_;
  ExecutorOptions options_;
  SegmentValidator validator_;
  std::unique_ptr<collision::CollisionChecker> checker_;  // for adjusted segments
  bool has_world_ = false;
  std::shared_ptr<const octomap::OcTree> world_;  // handed to previews
  int tip_;
  std::vector<int> arm_;
  core::FixtureMap fixtures_;
  std::deque<Queued> queue_;
  std::set<std::string> seen_;
  std::vector<std::string> started_;
  std::set<std::string> restored_;  // started before a restart

  Mode mode_ = Mode::kTrj;
  bool auto_run_ = false;
  bool step_mode_ = false;
  bool paused_ = false;
  bool estop_ = false;
  bool wrench_tripped_ = false;
  std::unique_ptr<Controller> active_;
  std::string active_id_;
  std::string active_plan_;
  double t_ = 0;
  // What holds the arm when no segment runs: a controller frozen at hold_t_.
  std::unique_ptr<Controller> holder_;
  std::unique_ptr<JointTrackingController> pd_;  // the PD law for teleoperation
  double hold_t_ = 0;
  // Teleoperation: the reference and the goal of the tcp, and the joint reference.
  Eigen::VectorXd tel_q_;
  Eigen::Isometry3d tel_ref_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d tel_goal_ = Eigen::Isometry3d::Identity();
  bool tel_active_ = false;
  // Driving: the base goal in the world.
  Eigen::Isometry3d drive_goal_ = Eigen::Isometry3d::Identity();
  bool drive_active_ = false;

  RobotState state_;
  Wrench peak_;
  std::vector<ExecutorEvent> events_;
  std::function<void(const ExecutorEvent&)> callback_;
};

}  // namespace jig::execution
