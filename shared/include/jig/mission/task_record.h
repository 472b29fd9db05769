#pragma once

#include <jig/mission/timeline.h>
#include <jig/plan/plan_result.h>

#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace jig::mission {

/** One line of an operator client's `--json` output. */
struct ClientLine {
  enum class Type {
    kText,    ///< not a JSON object with a "type": printed for people
    kEvent,   ///< "type":"event" (the mission follows the robot and the planner itself)
    kResult,  ///< "type":"result": the outcome of one command of the operator's script
  };
  Type type = Type::kText;
  std::string text;     ///< the line as it came
  std::string command;  ///< kResult: "fixture create", "plan send", ...
  bool ok = false;
  std::string id;       ///< kResult: the plan id of a plan command ("" if none)
  std::string error;    ///< kResult and !ok: the reason ("failed" if the client gave none)
  std::string message;  ///< kResult and ok: what the client told its operator

  /** Reads one line; a line that is not a JSON object with a string "type" is kText. */
  static ClientLine Parse(const std::string& line);
};

/** One executor event, as the task's accounting needs it. */
struct RobotEvent {
  std::int64_t stamp_ns = 0;  ///< wall clock
  double sim_time_s = 0;
  std::string type;  ///< "command", "segment_started", "segment_ended", "stopped", ...
  std::string segment;
  std::string detail;
  double delay_ms = 0;  ///< "command": how long the command took to reach the executor
};

/** The figures of a task: its time breakdown and what the planner and the robot did. */
struct TaskFigures {
  Breakdown breakdown;
  double planning_s = 0;  ///< the planner's time, summed over every plan
  int plans = 0;
  int plans_failed = 0;
  int segments = 0;  ///< segments executed to their end
  /** The robot's own stops (a safety limit, a refused segment) that people must
   * recover from: what the Trials counted as an intervention when a team reset the robot. */
  int interventions = 0;
  std::string stop_reason;    ///< the executor's reason for the first stop, abort or refusal
  std::string first_failure;  ///< "operator ana: plan send failed: ...", "" if none failed

  /** Planning time over task time (0 for an empty task). */
  double planning_share() const;
  /** Planning and link time on the critical path over task time. */
  double waiting_share() const;
};

/** Accounts the time of a task on its critical path from what the operators'
 * clients, the executor and the planner report: fixturing between an operator's
 * commands, the link delay of each command and of each plan request, planning,
 * trajectory execution, teleoperation and driving. Thread-safe: each source
 * reports from its own thread. */
class TaskRecord {
 public:
  /** Operator `op`'s client reported `line` (kResult; other lines are ignored) at `now_ns`. */
  void OnClientResult(const std::string& op, const ClientLine& line, std::int64_t now_ns);
  /** The executor recorded `event`. */
  void OnRobotEvent(const RobotEvent& event);
  /** The task has begun by `now_ns` (people were told to join). */
  void OnTaskStart(std::int64_t now_ns);
  /** An operator edited fixtures over [begin_ns, end_ns) (a recording's activity says so); a
   * fixture version written at t is OnFixturing(t, t): the task has begun by then. */
  void OnFixturing(std::int64_t begin_ns, std::int64_t end_ns);
  /** The planner answered with `result`, seen at `now_ns`. */
  void OnPlan(const plan::PlanResult& result, std::int64_t now_ns);

  /** The last error of operator `op`'s commands ("" if none failed). */
  std::string LastError(const std::string& op) const;
  /** The first command of any operator that failed ("" if none). */
  std::string FirstFailure() const;
  /** When the last activity was seen (0 before any). */
  std::int64_t last_ns() const;
  /** The figures from the first activity to `end_ns`. */
  TaskFigures Figures(std::int64_t end_ns) const;

 private:
  void Touch(std::int64_t t);

  mutable std::mutex mutex_;
  Timeline timeline_;
  std::int64_t first_ns_ = 0, last_ns_ = 0;
  std::map<std::string, std::int64_t> operator_last_ns_;  ///< when its previous command ended
  std::map<std::string, std::string> operator_error_;
  std::map<std::string, std::int64_t> plan_sent_;  ///< plan id -> when sent
  std::map<std::string, std::int64_t> segment_start_;
  std::map<std::string, std::int64_t> motion_start_;  ///< "drive", "teleop", ... -> start
  TaskFigures figures_;  ///< the counts and reasons; breakdown filled by Figures()
};

}  // namespace jig::mission
