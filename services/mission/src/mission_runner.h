// The run of one DRC task: the processes it starts, what it follows over DDS
// while they work, and its judging and report at the end.
#pragma once

#include <jig/mission/setup.h>

#include <string>

namespace jig::mission {

struct RunOptions {
  int operators = 3;  ///< scripted operators; 0: people are the operators
  double speed = 1;   ///< simulated seconds per wall second
  bool json = false;
  int domain = 0;
  std::string link = "local";
  double link_period_s = 0;  ///< seconds per state of an alternating link; 0: the profile's
  double timeout_s = 900;
  /** The Trials' time limit of a task: 30 minutes of task time (simulated seconds from
   * the operators' start); when it is up the task stops and is judged as it stands. */
  double time_limit_s = 1800;
  std::string keep;       ///< where the logs go; "" for a temporary directory
  std::string recording;  ///< the recording jig-recorder writes; "" for none
  std::string scenario;   ///< the scenario as given (a name or a directory), for jig-timeline
};

/** Starts jig-recorder (when `options.recording` is set), jig-world, jig-planner, jig-executor
 * (with the scenario's model error) once each is up, then one `jig` client per operator with its
 * share of the playbook; shows who does what; stops every process it started (also on
 * SIGINT/SIGTERM); then judges against the simulator's truth and reports.
 * With no scripted operators it also starts jig-store, prints the `jig` command each person
 * joins with, and follows until the truth earns full points, the time is up or a stop signal.
 * @return the exit status: 0 full points, 1 fewer points or a stop, 130 / 143
 *         interrupted by SIGINT / SIGTERM. */
int RunMission(const MissionSetup& setup, const RunOptions& options);

}  // namespace jig::mission
