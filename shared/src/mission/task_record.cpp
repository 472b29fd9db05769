#include <jig/mission/task_record.h>

#include <algorithm>
#include <nlohmann/json.hpp>

namespace jig::mission {
namespace {

std::string StringField(const nlohmann::json& j, const char* key,
                        const std::string& fallback = "") {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : fallback;
}

}  // namespace

ClientLine ClientLine::Parse(const std::string& line) {
  ClientLine out;
  out.text = line;
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return out;
  const std::string type = StringField(j, "type");
  if (type.empty()) return out;
  if (type != "result") {
    out.type = Type::kEvent;
    return out;
  }
  out.type = Type::kResult;
  out.command = StringField(j, "command");
  const auto ok = j.find("ok");
  out.ok = ok != j.end() && ok->is_boolean() && ok->get<bool>();
  out.id = StringField(j, "id");
  if (!out.ok) out.error = StringField(j, "error", "failed");
  out.message = StringField(j, "message");
  return out;
}

double TaskFigures::planning_share() const {
  return breakdown.task_s > 0 ? planning_s / breakdown.task_s : 0;
}

double TaskFigures::waiting_share() const {
  if (breakdown.task_s <= 0) return 0;
  return (breakdown.seconds[static_cast<int>(Activity::kPlanning)] +
          breakdown.seconds[static_cast<int>(Activity::kComms)]) /
         breakdown.task_s;
}

void TaskRecord::Touch(std::int64_t t) {
  if (first_ns_ == 0 || t < first_ns_) first_ns_ = t;
  last_ns_ = std::max(last_ns_, t);
}

void TaskRecord::OnClientResult(const std::string& op, const ClientLine& line,
                                std::int64_t now_ns) {
  if (line.type != ClientLine::Type::kResult) return;
  std::lock_guard<std::mutex> lock(mutex_);
  // An operator's command runs from the end of its previous one: the time an
  // operator spends placing a fixture is the time until the fixture command ends.
  std::int64_t& previous = operator_last_ns_[op];
  const std::int64_t began = previous ? previous : now_ns;
  previous = now_ns;
  if (line.command.rfind("fixture", 0) == 0) {
    timeline_.Add(Activity::kFixturing, began, now_ns);
    Touch(began);
    Touch(now_ns);
  }
  if (!line.ok) {
    operator_error_[op] = line.error;
    if (figures_.first_failure.empty()) {
      figures_.first_failure = "operator " + op + ": " + line.command + " failed: " + line.error;
    }
    return;
  }
  if (line.command == "plan" || line.command == "plan send") {
    if (!line.id.empty()) plan_sent_[line.id] = now_ns;
    Touch(now_ns);
  }
}

void TaskRecord::OnRobotEvent(const RobotEvent& e) {
  const std::int64_t t = e.stamp_ns;
  const std::string& k = e.type;
  std::lock_guard<std::mutex> lock(mutex_);
  Touch(t);
  // The link: the executor measured how long each command took to reach it.
  if (k == "command") {
    timeline_.Add(Activity::kComms, t - static_cast<std::int64_t>(e.delay_ms * 1e6), t);
  }
  if (k == "segment_started") segment_start_[e.segment] = t;
  if (k == "stopped" || k == "estop" || k == "segment_refused") ++figures_.interventions;
  if (k == "segment_ended" || k == "stopped" || k == "aborted" || k == "segment_refused") {
    const auto it = segment_start_.find(e.segment);
    if (it != segment_start_.end()) {
      timeline_.Add(Activity::kTrajExec, it->second, t);
      segment_start_.erase(it);
      if (k == "segment_ended") ++figures_.segments;
    }
    if (k != "segment_ended" && figures_.stop_reason.empty()) figures_.stop_reason = e.detail;
  }
  if (k == "motion_started" && !motion_start_.count(e.detail)) motion_start_[e.detail] = t;
  if (k == "motion_ended" || k == "stopped" || k == "mode_changed") {
    // A stop or a change of mode ends every motion; motion_ended ends its own.
    for (auto it = motion_start_.begin(); it != motion_start_.end();) {
      if (k != "motion_ended" || it->first == e.detail) {
        timeline_.Add(it->first == "drive" ? Activity::kDriving : Activity::kTeleop, it->second, t);
        it = motion_start_.erase(it);
      } else {
        ++it;
      }
    }
  }
}

void TaskRecord::OnTaskStart(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  Touch(now_ns);
}

void TaskRecord::OnFixturing(std::int64_t begin_ns, std::int64_t end_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  timeline_.Add(Activity::kFixturing, begin_ns, end_ns);
  Touch(begin_ns);
  Touch(end_ns);
}

void TaskRecord::OnPlan(const plan::PlanResult& r, std::int64_t now_ns) {
  const auto planning_ns = static_cast<std::int64_t>(r.planning_time_s * 1e9);
  std::lock_guard<std::mutex> lock(mutex_);
  Touch(now_ns);
  timeline_.Add(Activity::kPlanning, now_ns - planning_ns, now_ns);
  // From the request's send to the start of planning: the link, both ways.
  const auto sent = plan_sent_.find(r.id);
  if (sent != plan_sent_.end()) timeline_.Add(Activity::kComms, sent->second, now_ns - planning_ns);
  figures_.planning_s += r.planning_time_s;
  ++figures_.plans;
  if (!r.ok()) ++figures_.plans_failed;
}

std::string TaskRecord::LastError(const std::string& op) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = operator_error_.find(op);
  return it == operator_error_.end() ? "" : it->second;
}

std::string TaskRecord::FirstFailure() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return figures_.first_failure;
}

std::int64_t TaskRecord::last_ns() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_ns_;
}

TaskFigures TaskRecord::Figures(std::int64_t end_ns) const {
  std::lock_guard<std::mutex> lock(mutex_);
  TaskFigures out = figures_;
  out.breakdown = timeline_.Summarize(first_ns_, end_ns);
  return out;
}

}  // namespace jig::mission
