#include <jig/mission/timeline.h>

#include <algorithm>

namespace jig::mission {

const char* ActivityName(Activity a) {
  switch (a) {
    case Activity::kTrajExec:
      return "traj_exec";
    case Activity::kTeleop:
      return "teleop";
    case Activity::kDriving:
      return "driving";
    case Activity::kPlanning:
      return "planning";
    case Activity::kComms:
      return "comms";
    case Activity::kFixturing:
      return "fixturing";
    case Activity::kOther:
      return "other";
  }
  return "?";
}

void Timeline::Add(Activity what, std::int64_t begin_ns, std::int64_t end_ns) {
  if (end_ns > begin_ns) intervals_.push_back({what, begin_ns, end_ns});
}

Breakdown Timeline::Summarize(std::int64_t begin_ns, std::int64_t end_ns) const {
  Breakdown b;
  if (end_ns <= begin_ns) return b;
  b.task_s = (end_ns - begin_ns) * 1e-9;
  // Sweep the elementary pieces between interval ends; each piece goes to the
  // highest-priority activity covering it (the enum's order).
  std::vector<std::int64_t> cuts = {begin_ns, end_ns};
  for (const Interval& i : intervals_) {
    if (i.begin > begin_ns && i.begin < end_ns) cuts.push_back(i.begin);
    if (i.end > begin_ns && i.end < end_ns) cuts.push_back(i.end);
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const std::int64_t a = cuts[k], z = cuts[k + 1];
    int best = static_cast<int>(Activity::kOther);
    for (const Interval& i : intervals_) {
      if (i.begin <= a && i.end >= z) best = std::min(best, static_cast<int>(i.what));
    }
    b.seconds[best] += (z - a) * 1e-9;
  }
  return b;
}

double Timeline::Total(Activity what, std::int64_t begin_ns, std::int64_t end_ns) const {
  std::vector<std::pair<std::int64_t, std::int64_t>> pieces;
  for (const Interval& i : intervals_) {
    if (i.what != what) continue;
    const std::int64_t a = std::max(i.begin, begin_ns), z = std::min(i.end, end_ns);
    if (z > a) pieces.emplace_back(a, z);
  }
  std::sort(pieces.begin(), pieces.end());
  double total = 0;
  std::int64_t reach = begin_ns;
  for (const auto& [a, z] : pieces) {
    const std::int64_t from = std::max(a, reach);
    if (z > from) total += (z - from) * 1e-9;
    reach = std::max(reach, z);
  }
  return total;
}

}  // namespace jig::mission
