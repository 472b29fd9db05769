#pragma once

#include <jig/mission/judge.h>
#include <jig/mission/timeline.h>
#include <jig/pictures/timeline.h>
#include <jig/recorder/recording.h>

#include <string>

namespace jig::recorder {

/** What a recorded run shows: its timeline and the time breakdown of its task. */
struct RunAnalysis {
  pictures::TimelineModel timeline;
  mission::Breakdown breakdown;
  int plans = 0;
  int segments = 0;  ///< segments started
  int points = 0;    ///< points awarded (0 without a judge)
  /** Samples left out: their bytes do not decode, or their values are refused. */
  std::int64_t undecoded = 0;
};

/** Reads a run out of a recording, on the recording's time axis (seconds from its start):
 * - fixtures: one row per fixture name from its first version to its deletion (or the end),
 *   a mark at each new version (by generation and revision: the same version heard twice is one),
 *   and the spans in which an operator's activity said it was editing it;
 * - plans: from the request (jig/plan_requests) to the result (jig/plan_results), by status;
 * - latency: Rx from the robot's state (published at the robot, heard at the recorder), Tx from
 *   the executor's command events (sent by an operator, received by the executor);
 * - the executor's mode from the robot's state, a tick at each segment_started event;
 * - with `judge`, the points as the simulator's truth in the robot's state earned them;
 * - the breakdown of the task on its critical path (mission::TaskRecord), from the operators'
 *   plan requests and commands, the planner's results, the executor's events and, as fixturing,
 *   the operators' editing activity (a recording does not show what a scripted operator spent
 *   between its commands: jig-mission's own breakdown has that).
 * @throws RecordingError when a row cannot be read. */
RunAnalysis AnalyzeRecording(const RecordingReader& recording, mission::Judge* judge = nullptr);

}  // namespace jig::recorder
