#pragma once

#include <jig/mission/judge.h>
#include <jig/mission/task_record.h>
#include <jig/plan/plan_result.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace jig::mission {

/** What the mission shows of operator `op`'s client line as it runs ("" for
 * nothing): its text, a failed command with the reason, or what a command did
 * (the first line of its message). Sleeps and queries are not shown. */
std::string DescribeClientLine(const std::string& op, const ClientLine& line);

/** "[robot t=12.3] segment_ended ana-1/0: ..." for the events a person follows
 * (segments, stops, motions, the gripper); "" for the others. */
std::string DescribeRobotEvent(const RobotEvent& event);

/** "[planner] ana-1: success, 4 segments, 9.8 s of motion, planned in 120.5 ms". */
std::string DescribePlan(const plan::PlanResult& result);

/** The link as its ends measured it (jig/link_stats): the operators' round trip to the
 * robot and the bytes the executor received and sent. */
struct LinkSummary {
  bool measured = false;  ///< false: no end published figures
  double rtt_ms = -1;     ///< -1: no round trip measured
  std::uint64_t rx_bytes = 0;
  std::uint64_t tx_bytes = 0;
  std::string source;  ///< whose figures ("jig-executor")
};

/** How a task ended, for its report. */
struct MissionOutcome {
  std::string scenario;
  int operators = 0;
  double speed = 1;  ///< simulated seconds per wall second
  ScoreSheet sheet;
  TaskFigures figures;  ///< stop_reason: the executor's, also when it came from its status
  bool stopped = false;
  std::string failure;              ///< why it stopped ("" if it did not)
  std::string recording;            ///< the run's recording ("" when not recorded)
  std::string timeline;             ///< its timeline picture ("" when none was drawn)
  double time_limit_s = 1800;       ///< task time (simulated s) the task had, as in the Trials
  bool time_limit_reached = false;  ///< it stopped there and was judged as it stood
  LinkSummary link;
};

/** "10.0" below 10x, "20" from there: how the speed is stated with every figure. */
std::string SpeedText(double speed);

/** The report for people: the stop, the score sheet, the task time and its
 * breakdown on the critical path (the paper's Fig. 12), and the planning share. */
std::vector<std::string> ReportLines(const MissionOutcome& outcome);

/** The one-line JSON summary (`jig-mission --json`): scenario, points, max_points,
 * task_s, planning_share, planning_s, waiting_share, operators, speed, plans,
 * segments, stopped, stop, stop_reason, seconds (per activity), subtasks, recording and
 * timeline (paths, null when there is none), and the link's rtt_ms, rx_bytes and tx_bytes
 * (null when not measured). */
nlohmann::ordered_json SummaryJson(const MissionOutcome& outcome);

}  // namespace jig::mission
