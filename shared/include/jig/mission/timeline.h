#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace jig::mission {

/** What the task was waiting on, the categories of the paper's Fig. 12, plus
 * "other" (operators deciding, talking, previewing). */
enum class Activity { kTrajExec, kTeleop, kDriving, kPlanning, kComms, kFixturing, kOther };
inline constexpr int kActivities = 7;
const char* ActivityName(
    Activity a);  ///< "traj_exec", "teleop", "driving", "planning", "comms", "fixturing", "other"

/** Seconds per activity on the critical path of a task. */
struct Breakdown {
  double task_s = 0;
  std::array<double, kActivities> seconds{};
  double share(Activity a) const { return task_s > 0 ? seconds[static_cast<int>(a)] / task_s : 0; }
};

/** Intervals of activity from every operator and the robot. When several
 * overlap (pipelining), the one on the critical path counts, as in the paper:
 * the robot moving first (trajectory, teleoperation, driving), then planning,
 * then the link, then fixturing; time covered by none is "other". */
class Timeline {
 public:
  /** Adds [begin_ns, end_ns); an empty or reversed interval is ignored. */
  void Add(Activity what, std::int64_t begin_ns, std::int64_t end_ns);
  /** The breakdown of [begin_ns, end_ns). */
  Breakdown Summarize(std::int64_t begin_ns, std::int64_t end_ns) const;
  /** Total seconds of `what` inside [begin_ns, end_ns), overlaps within it merged. */
  double Total(Activity what, std::int64_t begin_ns, std::int64_t end_ns) const;

 private:
  struct Interval {
    Activity what;
    std::int64_t begin, end;
  };
  std::vector<Interval> intervals_;
};

}  // namespace jig::mission
