// The planning commands of the client: requests in the paper's syntax, wizards,
// results and previews.
#include <thread>
#include <chrono>
#include <functional>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "jig/client/client.h"
#include "jig/client/command_line.h"

namespace jig::client {
namespace {

using core::JsonObject;

std::string Num(double v, int digits = 3) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The text after the first word, and a trailing `budget=S` taken off it.
std::string RestOf(const std::string& line, const std::string& first, double* budget) {
  std::string rest = line.substr(line.find(first) + first.size());
  const auto b = rest.find("budget=");
  if (b != std::string::npos) {
    std::size_t end = rest.find_first_of(" \t{", b);
    *budget = ParseSeconds("budget", rest.substr(b + 7, end == std::string::npos ? std::string::npos : end - b - 7));
    rest.erase(b, end == std::string::npos ? std::string::npos : end - b);
  }
  return rest;
}

// `path_vertices`: the PlanarPath's point count and whether it is closed (for `cut`).
std::vector<plan::PlanStep> Wizard(const std::vector<std::string>& w,
                                       const std::function<std::pair<int, bool>(const std::string&)>& path_vertices) {
  auto need = [&w](std::size_t n, const std::string& usage) {
    if (w.size() != n) throw std::invalid_argument("usage: " + usage);
  };
  const std::string kind = w.size() > 1 ? w[1] : "";
  std::string text;
  if (kind == "valve" || kind == "hinge") {
    need(4, "wizard " + kind + " GRASP AXIS");
    const std::string& g = w[2];
    const std::string& a = w[3];
    text = "Plan(to=" + g + ".pregrasp); Plan(along=" + g + ".approach, to=" + g + ".grasp); " +
           "Plan(along=" + a + ".initial_to_goal, to=" + a + ".goal); Plan(along=" + g +
           ".approach, to=" + g + ".pregrasp)";
  } else if (kind == "pick") {
    if (w.size() != 4 && w.size() != 5) throw std::invalid_argument("usage: wizard pick GRASP LIFT [DROP]");
    const std::string& g = w[2];
    const std::string& v = w[3];
    text = "Plan(to=" + g + ".pregrasp); Plan(along=" + g + ".approach, to=" + g + ".grasp); " +
           "Plan(along=" + v + ".along, to=" + v + ".end)";
    // The place: the gripper into the drop Box.
    if (w.size() == 5) text += "; Plan(to=" + w[4] + ".inside)";
  } else if (kind == "cut") {
    need(4, "wizard cut PATH APPROACH");
    const std::string& path = w[2];
    const std::string& v = w[3];
    // Tool tip to the first vertex, in by the approach vector, every edge, out again.
    const auto [points, closed] = path_vertices(path);
    text = "Plan(to=" + path + ".start); Plan(along=" + v + ".along, to=" + v + ".end)";
    const int edges = closed ? points : points - 1;
    for (int k = 0; k < edges; ++k) {
      text += "; Plan(along=" + path + ".segment" + std::to_string(k) + ", to=" + path + ".vertex" +
              std::to_string((k + 1) % points) + ")";
    }
    text += "; Plan(along=" + v + ".along, to=" + v + ".start)";
  } else {
    throw std::invalid_argument("usage: wizard valve|hinge GRASP AXIS | pick GRASP LIFT [DROP] | cut PATH APPROACH");
  }
  return plan::ParsePlanSteps(text);
}

}  // namespace

bool Client::SendPlan(const std::vector<plan::PlanStep>& steps, double budget) {
  if (!plans_) throw std::runtime_error("planning is not available in this client");
  plan::PlanRequest request;
  request.id = session_.author().name + "-" + std::to_string(++plan_counter_);
  request.operator_name = session_.author().name;
  request.time_budget_s = budget;
  request.steps = steps;
  // A planner that is starting, or that this client has not discovered yet,
  // gets a few seconds (the request would be re-sent when it appears anyway).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (plans_->MatchedPlanners() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  plans_->Send(request);
  last_plan_id_ = request.id;
  std::string text;
  for (const auto& s : steps) text += (text.empty() ? "" : "; ") + s.ToString();
  std::string note = plans_->MatchedPlanners() == 0 ? " (no planner is running yet: it will not be answered until one is)" : "";
  printer_.Result("plan", true, "sent plan " + request.id + ": " + text + note,
                  JsonObject().Add("id", request.id).Add("steps", static_cast<std::uint64_t>(steps.size()))
                      .Add("planners", plans_->MatchedPlanners()),
                  "");
  return true;
}

std::string Client::Preview(const plan::PlanResult& r, bool joints, JsonObject& json) const {
  std::ostringstream out;
  std::vector<JsonObject> segs;
  for (const auto& seg : r.segments) {
    JsonObject js;
    js.Add("step", seg.step + 1).Add("constraint", seg.constraint).Add("controller", seg.controller)
        .Add("waypoints", static_cast<std::uint64_t>(seg.waypoints.size())).Add("duration_s", seg.duration());
    std::vector<JsonObject> tags;
    std::string tag_text;
    for (const auto& t : seg.tags) {
      tags.push_back(JsonObject().Add("name", t.name).Add("revision", t.revision));
      tag_text += (tag_text.empty() ? "" : ", ") + t.name + " r" + std::to_string(t.revision);
    }
    js.Add("tags", tags);
    out << "\n  step " << seg.step + 1 << ": " << seg.constraint << " [" << seg.controller << "] "
        << seg.waypoints.size() << " waypoints, " << Num(seg.duration(), 2) << " s; tags " << tag_text;
    if (model_ && !seg.waypoints.empty() && seg.waypoints.front().size() == model_->num_variables()) {
      const int tip = model_->LinkIndex("gripper_tcp");
      if (tip >= 0) {
        std::vector<std::string> path;
        const std::size_t stride = std::max<std::size_t>(1, seg.waypoints.size() / 5);
        for (std::size_t i = 0; i < seg.waypoints.size(); i += stride) {
          const auto p = model_->LinkPose(seg.waypoints[i], tip).position;
          path.push_back(Num(p.x()) + " " + Num(p.y()) + " " + Num(p.z()));
        }
        const core::Pose end = model_->LinkPose(seg.waypoints.back(), tip);
        js.Add("final_pose", end.ToShortString()).Add("tip_path", path);
        out << "\n    gripper path: ";
        for (std::size_t i = 0; i < path.size(); ++i) out << (i ? " -> " : "") << "(" << path[i] << ")";
        out << "\n    final gripper pose: " << end.ToShortString();
      }
    }
    if (joints) {
      std::vector<JsonObject> points;
      for (std::size_t i = 0; i < seg.waypoints.size(); ++i) {
        std::string q;
        for (Eigen::Index j = 0; j < seg.waypoints[i].size(); ++j) q += (j ? " " : "") + Num(seg.waypoints[i][j], 4);
        points.push_back(JsonObject().Add("t", seg.times[i]).Add("q", q));
        out << "\n    t=" << Num(seg.times[i], 3) << "  " << q;
      }
      js.Add("trajectory", points);
    }
    segs.push_back(js);
  }
  json.Add("segment_list", segs);
  return out.str();
}

bool Client::RunPlan(const std::vector<std::string>& words, const std::string& line) {
  // Inside a `plan {` block: collect lines until `}`.
  if (in_plan_block_) {
    const std::string trimmed = words.empty() ? "" : words[0];
    if (trimmed == "}") {
      in_plan_block_ = false;
      std::string block;
      block.swap(plan_block_);
      return SendPlan(plan::ParsePlanSteps(block), plan_block_budget_);
    }
    plan_block_ += line + "\n";
    return true;
  }
  if (!plans_) throw std::runtime_error("planning is not available in this client");
  const std::string& verb = words[0];
  if (verb.rfind("Plan(", 0) == 0) return SendPlan(plan::ParsePlanSteps(line), 5.0);
  if (verb == "plans") {
    std::ostringstream human;
    std::vector<JsonObject> items;
    for (const auto& r : plans_->All()) {
      items.push_back(JsonObject().Add("id", r.id).Add("operator", r.operator_name)
                          .Add("status", plan::StatusName(r.status))
                          .Add("segments", static_cast<std::uint64_t>(r.segments.size()))
                          .Add("planning_ms", r.planning_time_s * 1000));
      human << (human.tellp() > 0 ? "\n" : "") << r.id << "  " << r.operator_name << "  "
            << plan::StatusName(r.status) << "  " << r.segments.size() << " segments  "
            << Num(r.planning_time_s * 1000, 1) << " ms";
    }
    if (items.empty()) human << "no plans yet";
    printer_.Result("plans", true, human.str(), JsonObject().Add("plans", items), "");
    return true;
  }
  if (verb == "wizard") {
    pending_ = Wizard(words, [this](const std::string& name) -> std::pair<int, bool> {
      auto f = session_.Get(name);
      if (!f || f->kind != "PlanarPath") {
        throw std::invalid_argument("wizard cut: '" + name + "' is not a PlanarPath fixture");
      }
      const auto& points = std::get<core::Points>(f->params.at("points"));
      return {static_cast<int>(points.size()), std::get<double>(f->params.at("closed")) != 0};
    });
    std::string text;
    for (const auto& s : pending_) text += "\n  " + s.ToString();
    std::vector<std::string> steps;
    for (const auto& s : pending_) steps.push_back(s.ToString());
    printer_.Result("wizard", true, "request (send it with `plan send`):" + text,
                    JsonObject().Add("steps", steps), "");
    return true;
  }
  if (verb == "wait") {  // wait plan [ID] [timeout=S]
    CommandLine cmd = CommandLine::Parse(line);
    const std::string id = cmd.positional.size() > 2 ? cmd.positional[2] : last_plan_id_;
    if (id.empty()) throw std::invalid_argument("no plan was sent yet: wait plan ID");
    const double timeout = cmd.options.count("timeout") ? ParseSeconds("timeout", cmd.options["timeout"]) : 30.0;
    if (!plans_->WaitFor(id, std::chrono::milliseconds(static_cast<long long>(timeout * 1000)))) {
      throw std::runtime_error("timed out after " + Num(timeout, 0) + " s waiting for plan " + id);
    }
    const auto r = *plans_->Get(id);
    printer_.Result("wait plan", r.ok(), "plan " + id + ": " + plan::StatusName(r.status),
                    JsonObject().Add("id", id).Add("status", plan::StatusName(r.status))
                        .Add("planning_ms", r.planning_time_s * 1000),
                    r.ok() ? "" : "plan " + id + " " + plan::StatusName(r.status) + ": " + r.reason);
    return r.ok();
  }
  // verb == "plan"
  const std::string sub = words.size() > 1 ? words[1] : "";
  if (sub == "show") {
    if (words.size() < 3 || words.size() > 4 || (words.size() == 4 && words[3] != "joints")) {
      throw std::invalid_argument("usage: plan show ID [joints]");
    }
    auto r = plans_->Get(words[2]);
    if (!r) throw std::invalid_argument("no plan named '" + words[2] + "' (see `plans`)");
    JsonObject o;
    o.Add("id", r->id).Add("operator", r->operator_name).Add("status", plan::StatusName(r->status))
        .Add("segments", static_cast<std::uint64_t>(r->segments.size())).Add("planning_ms", r->planning_time_s * 1000);
    double motion = 0;
    for (const auto& seg : r->segments) motion += seg.duration();
    o.Add("duration_s", motion);
    std::ostringstream human;
    human << "plan " << r->id << " by " << r->operator_name << ": " << plan::StatusName(r->status)
          << ", " << r->segments.size() << " segments, " << Num(motion, 2) << " s of motion, planned in "
          << Num(r->planning_time_s * 1000, 1) << " ms";
    if (!r->ok()) {
      o.Add("failed_step", r->failed_step + 1).Add("reason", r->reason);
      human << "\n  failed";
      if (r->failed_step >= 0) human << " at step " << r->failed_step + 1;
      human << ": " << r->reason;
    }
    human << Preview(*r, words.size() == 4, o);
    printer_.Result("plan show", true, human.str(), JsonObject().Add("plan", o), "");
    return true;
  }
  if (sub == "send") {
    if (pending_.empty()) throw std::invalid_argument("nothing to send: run a wizard first");
    double budget = 5.0;
    RestOf(line, "send", &budget);
    auto steps = pending_;
    return SendPlan(steps, budget);
  }
  double budget = 5.0;
  std::string rest = RestOf(line, "plan", &budget);
  const auto first = rest.find_first_not_of(" \t");
  if (first != std::string::npos && rest[first] == '{') {
    in_plan_block_ = true;
    plan_block_budget_ = budget;
    plan_block_ = rest.substr(first + 1);
    return true;
  }
  if (rest.find("Plan(") == std::string::npos) {
    throw std::invalid_argument("usage: plan Plan(to=F.c)[; Plan(along=F.c, to=G.d) ...] [budget=S] | plan { ... } | plan show ID | plan send");
  }
  return SendPlan(plan::ParsePlanSteps(rest), budget);
}

}  // namespace jig::client
