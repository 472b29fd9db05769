// The run of one DRC task: the processes it starts, what it follows over DDS
// while they work, and its judging and report at the end.
#pragma once

#include <jig/mission/setup.h>

#include <string>
#include <vector>

namespace jig::mission {

struct RunOptions {
  int operators = 3;  ///< scripted operators; 0: people are the operators
  double speed = 1;   ///< simulated seconds per wall second
  bool json = false;
  int domain = 0;
  std::string link = "local";
  double link_period_s = 0;  ///< seconds per state of an alternating link; 0: the profile's
  /** A shaped link: one jig-bridge per side crosses it (every process on its side's own
   * domain); false: every process's own participant crosses it. */
  bool gateway = true;
  double timeout_s = 900;
  /** The Trials' time limit of a task: 30 minutes of task time (simulated seconds from
   * the operators' start); when it is up the task stops and is judged as it stands. */
  double time_limit_s = 1800;
  std::string keep;       ///< where the logs go; "" for a temporary directory
  std::string recording;  ///< the recording jig-recorder writes; "" for none
  std::string scenario;   ///< the scenario as given (a name or a directory), for jig-timeline
  /** Process kinds (FaultKinds()) each killed with SIGKILL once, at a moment drawn at random
   * in [2 s, fault_window_s] after the operators start, and started again at once. */
  std::vector<std::string> faults;
  unsigned fault_seed = 1;
  double fault_window_s = 8;  ///< a valve run at --fast lasts about 10 s
};

/** The process kinds --faults can crash: executor, planner, world, store, operator. */
const std::vector<std::string>& FaultKinds();

/** Starts jig-recorder (when `options.recording` is set), jig-world, jig-planner, jig-executor
 * (with the scenario's model error) once each is up, then one `jig` client per operator with its
 * share of the playbook; shows who does what; stops every process it started (also on
 * SIGINT/SIGTERM); then judges against the simulator's truth and reports.
 * With no scripted operators it also starts jig-store, prints the `jig` command each person
 * joins with, and follows until the truth earns full points, the time is up or a stop signal.
 * With faults the executor keeps its state on file (jig-executor --state) and jig-store
 * runs; an executor crash waits for a moment when no segment or motion runs (the
 * playbook has no way to plan again; FaultTest kills it mid-segment); the operator crash is
 * an extra operator, eve, editing a fixture of her own without pause, who rejoins. The JSON
 * summary then has `faults` (how many kinds crashed), `crashes` (each with its time),
 * `points_full`, `lost_fixtures` (fixtures the mission saw that a late joiner with only the
 * store and the services does not get, or gets at another revision) and
 * `duplicate_segments` (segment ids that started more than once).
 * @return the exit status: 0 full points, 1 fewer points or a stop, 130 / 143
 *         interrupted by SIGINT / SIGTERM. */
int RunMission(const MissionSetup& setup, const RunOptions& options);

}  // namespace jig::mission
