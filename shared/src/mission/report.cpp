#include <fmt/format.h>
#include <jig/core/text.h>
#include <jig/mission/report.h>

#include <set>

namespace jig::mission {

using core::FormatFixed;

std::string DescribeClientLine(const std::string& op, const ClientLine& line) {
  switch (line.type) {
    case ClientLine::Type::kText:
      return line.text.empty() ? "" : "[" + op + "] " + line.text;
    case ClientLine::Type::kEvent:
      return "";  // the mission shows the robot's and the planner's events itself
    case ClientLine::Type::kResult:
      break;
  }
  if (!line.ok) return "[" + op + "] " + line.command + " failed: " + line.error;
  static const std::set<std::string> kQuiet = {"sleep", "status", "robot", "queue"};
  if (kQuiet.count(line.command)) return "";
  std::string text = line.message;
  const auto nl = text.find('\n');
  if (nl != std::string::npos) text = text.substr(0, nl) + " ...";
  return "[" + op + "] " + (text.empty() ? line.command : text);
}

std::string DescribeRobotEvent(const RobotEvent& e) {
  static const std::set<std::string> kShown = {
      "segment_started", "segment_ended", "segment_refused", "segment_adjusted", "stopped",
      "aborted",         "estop",         "motion_started",  "motion_ended",     "gripper"};
  if (!kShown.count(e.type)) return "";
  return "[robot t=" + FormatFixed(e.sim_time_s, 1) + "] " + e.type +
         (e.segment.empty() ? "" : " " + e.segment) + (e.detail.empty() ? "" : ": " + e.detail);
}

std::string DescribePlan(const plan::PlanResult& r) {
  double motion = 0;
  for (const auto& s : r.segments) motion += s.duration();
  const std::string outcome = r.ok() ? fmt::format("success, {} segments, {} s of motion",
                                                   r.segments.size(), FormatFixed(motion, 1))
                                     : std::string(plan::StatusName(r.status)) + ": " + r.reason;
  return "[planner] " + r.id + ": " + outcome + ", planned in " +
         FormatFixed(r.planning_time_s * 1000, 1) + " ms";
}

std::string SpeedText(double speed) { return FormatFixed(speed, speed < 10 ? 1 : 0); }

std::vector<std::string> ReportLines(const MissionOutcome& o) {
  const TaskFigures& f = o.figures;
  const Breakdown& b = f.breakdown;
  std::vector<std::string> out = {
      "", "== result: " + o.scenario + (o.stopped ? " (stopped)" : "") + " =="};
  if (o.stopped) {
    out.push_back("the task stopped: " + o.failure);
    if (!f.stop_reason.empty()) out.push_back("the executor's reason: " + f.stop_reason);
  }
  for (const auto& s : o.sheet.subtasks) {
    out.push_back(fmt::format("  {}/{}  {}: {}", s.points, s.max_points, s.label, s.detail));
  }
  out.push_back(fmt::format(
      "score {} of {} points in {} s of wall-clock time at {}x real time ({} {}, {} {} executed)",
      o.sheet.points, o.sheet.max_points, FormatFixed(b.task_s, 1), SpeedText(o.speed), f.plans,
      f.plans == 1 ? "plan" : "plans", f.segments, f.segments == 1 ? "segment" : "segments"));
  out.push_back("time on the critical path (the paper's Fig. 12):");
  for (int a = 0; a < kActivities; ++a) {
    const auto activity = static_cast<Activity>(a);
    out.push_back(fmt::format("  {:<10} {:8.2f} s  {:5.1f}%", ActivityName(activity), b.seconds[a],
                              100 * b.share(activity)));
  }
  out.push_back("planning took " + FormatFixed(f.planning_s * 1000, 0) +
                " ms in all: " + FormatFixed(100 * f.planning_share(), 2) +
                "% of the task (CHIMP at the DRC Trials: 7.5% to 23.7%)");
  if (o.link.measured) {
    out.push_back(fmt::format("link: round trip {} ms; {} B received and {} B sent by {}",
                              o.link.rtt_ms < 0 ? std::string("?") : FormatFixed(o.link.rtt_ms, 0),
                              o.link.rx_bytes, o.link.tx_bytes, o.link.source));
  }
  if (o.speed > 1.5) {
    out.push_back("(at " + FormatFixed(o.speed, 0) +
                  "x the robot's motion shrinks and planning does not: compare shares at real "
                  "time, as `scripts/bench tasks` measures them)");
  }
  return out;
}

namespace {

nlohmann::ordered_json PathOrNull(const std::string& path) {
  return path.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(path);
}

}  // namespace

nlohmann::ordered_json SummaryJson(const MissionOutcome& o) {
  const TaskFigures& f = o.figures;
  nlohmann::ordered_json seconds = nlohmann::ordered_json::object();
  for (int a = 0; a < kActivities; ++a) {
    seconds[ActivityName(static_cast<Activity>(a))] = f.breakdown.seconds[a];
  }
  nlohmann::ordered_json subtasks = nlohmann::ordered_json::array();
  for (const auto& s : o.sheet.subtasks) {
    subtasks.push_back({{"label", s.label},
                        {"points", s.points},
                        {"max_points", s.max_points},
                        {"detail", s.detail}});
  }
  return {{"scenario", o.scenario},
          {"points", o.sheet.points},
          {"max_points", o.sheet.max_points},
          {"task_s", f.breakdown.task_s},
          {"planning_share", f.planning_share()},
          {"planning_s", f.planning_s},
          {"waiting_share", f.waiting_share()},
          {"operators", o.operators},
          {"speed", o.speed},
          {"plans", f.plans},
          {"segments", f.segments},
          {"interventions", f.interventions},
          {"time_limit_s", o.time_limit_s},
          {"time_limit_reached", o.time_limit_reached},
          {"stopped", o.stopped},
          {"stop", o.failure},
          {"stop_reason", f.stop_reason},
          {"seconds", seconds},
          {"subtasks", subtasks},
          {"recording", PathOrNull(o.recording)},
          {"timeline", PathOrNull(o.timeline)},
          {"rtt_ms",
           o.link.rtt_ms < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(o.link.rtt_ms)},
          {"rx_bytes", o.link.measured ? nlohmann::ordered_json(o.link.rx_bytes) : nullptr},
          {"tx_bytes", o.link.measured ? nlohmann::ordered_json(o.link.tx_bytes) : nullptr}};
}

}  // namespace jig::mission
