// The planning commands of the client: requests in the paper's syntax, wizards,
// results and previews.
#include <fmt/format.h>
#include <jig/client/client.h>
#include <jig/core/text.h>
#include <jig/plan/wizards.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace jig::client {
namespace {

using core::FormatFixed;

constexpr double kDefaultBudget = 5.0;  // s

// The text after the first word, and a trailing `budget=S` taken off it.
std::string RestOf(const std::string& line, const std::string& first, double* budget) {
  std::string rest = line.substr(line.find(first) + first.size());
  const auto b = rest.find("budget=");
  if (b != std::string::npos) {
    std::size_t end = rest.find_first_of(" \t{", b);
    *budget = ParseSeconds(
        "budget", rest.substr(b + 7, end == std::string::npos ? std::string::npos : end - b - 7));
    rest.erase(b, end == std::string::npos ? std::string::npos : end - b);
  }
  return rest;
}

std::vector<std::string> StepTexts(const std::vector<plan::PlanStep>& steps) {
  std::vector<std::string> texts;
  for (const auto& s : steps) texts.push_back(s.ToString());
  return texts;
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
  {
    const std::lock_guard<std::mutex> lock(status_mutex_);
    planning_[request.id] = std::chrono::steady_clock::now();
  }
  const std::string note =
      plans_->MatchedPlanners() == 0
          ? " (no planner is running yet: it will not be answered until one is)"
          : "";
  printer_.Result(
      "plan", true, "sent plan " + request.id + ": " + core::Join(StepTexts(steps), "; ") + note,
      {{"id", request.id}, {"steps", steps.size()}, {"planners", plans_->MatchedPlanners()}}, "");
  return true;
}

std::string Client::Preview(const plan::PlanResult& r, bool joints, Json& json) const {
  std::string out;
  Json segs = Json::array();
  for (const auto& seg : r.segments) {
    Json js = {{"step", seg.step + 1},
               {"constraint", seg.constraint},
               {"controller", seg.controller},
               {"waypoints", seg.waypoints.size()},
               {"duration_s", seg.duration()}};
    Json tags = Json::array();
    std::vector<std::string> tag_texts;
    for (const auto& t : seg.tags) {
      tags.push_back({{"name", t.name}, {"revision", t.revision}});
      tag_texts.push_back(fmt::format("{} r{}", t.name, t.revision));
    }
    js["tags"] = tags;
    out += fmt::format("\n  step {}: {} [{}] {} waypoints, {} s; tags {}", seg.step + 1,
                       seg.constraint, seg.controller, seg.waypoints.size(),
                       FormatFixed(seg.duration(), 2), core::Join(tag_texts));
    if (model_ && !seg.waypoints.empty() &&
        seg.waypoints.front().size() == model_->num_variables()) {
      const int tip = model_->LinkIndex("gripper_tcp");
      if (tip >= 0) {
        std::vector<std::string> path;
        const std::size_t stride = std::max<std::size_t>(1, seg.waypoints.size() / 5);
        for (std::size_t i = 0; i < seg.waypoints.size(); i += stride) {
          const Eigen::Vector3d p = model_->LinkPose(seg.waypoints[i], tip).translation();
          path.push_back(fmt::format("{} {} {}", FormatFixed(p.x(), 3), FormatFixed(p.y(), 3),
                                     FormatFixed(p.z(), 3)));
        }
        const core::Pose end =
            core::Pose::FromIsometry(model_->LinkPose(seg.waypoints.back(), tip));
        js["final_pose"] = end.ToShortString();
        js["tip_path"] = path;
        out += "\n    gripper path: ";
        for (std::size_t i = 0; i < path.size(); ++i) out += (i ? " -> (" : "(") + path[i] + ")";
        out += "\n    final gripper pose: " + end.ToShortString();
      }
    }
    if (joints) {
      Json points = Json::array();
      for (std::size_t i = 0; i < seg.waypoints.size(); ++i) {
        std::vector<std::string> q;
        for (Eigen::Index j = 0; j < seg.waypoints[i].size(); ++j) {
          q.push_back(FormatFixed(seg.waypoints[i][j], 4));
        }
        const std::string text = core::Join(q, " ");
        points.push_back({{"t", seg.times[i]}, {"q", text}});
        out += fmt::format("\n    t={}  {}", FormatFixed(seg.times[i], 3), text);
      }
      js["trajectory"] = points;
    }
    segs.push_back(js);
  }
  json["segment_list"] = segs;
  return out;
}

bool Client::PlanBlockLine(Call& call) {
  // Inside a `plan {` block: collect lines until `}`.
  if (!call.words.empty() && call.words[0] == "}") {
    in_plan_block_ = false;
    std::string block;
    block.swap(plan_block_);
    return SendPlan(plan::ParsePlanSteps(block), plan_block_budget_);
  }
  plan_block_ += call.line + "\n";
  return true;
}

bool Client::PlanCommand(Call& call) {
  if (call.words[0].rfind("Plan(", 0) == 0) {
    return SendPlan(plan::ParsePlanSteps(call.line), kDefaultBudget);
  }
  double budget = kDefaultBudget;
  const std::string rest = RestOf(call.line, "plan", &budget);
  const auto first = rest.find_first_not_of(" \t");
  if (first != std::string::npos && rest[first] == '{') {
    in_plan_block_ = true;
    plan_block_budget_ = budget;
    plan_block_ = rest.substr(first + 1);
    return true;
  }
  if (rest.find("Plan(") == std::string::npos) {
    throw std::invalid_argument(
        "usage: plan Plan(to=F.c)[; Plan(along=F.c, to=G.d) ...] [budget=S] | plan { ... } | "
        "plan show ID | plan send");
  }
  return SendPlan(plan::ParsePlanSteps(rest), budget);
}

bool Client::Plans(Call&) {
  std::vector<std::string> lines;
  Json items = Json::array();
  for (const auto& r : plans_->All()) {
    items.push_back({{"id", r.id},
                     {"operator", r.operator_name},
                     {"status", plan::StatusName(r.status)},
                     {"segments", r.segments.size()},
                     {"planning_ms", r.planning_time_s * 1000}});
    lines.push_back(fmt::format("{}  {}  {}  {} segments  {} ms", r.id, r.operator_name,
                                plan::StatusName(r.status), r.segments.size(),
                                FormatFixed(r.planning_time_s * 1000, 1)));
  }
  const std::string human = lines.empty() ? "no plans yet" : core::Join(lines, "\n");
  printer_.Result("plans", true, human, {{"plans", items}}, "");
  return true;
}

bool Client::Wizard(Call& call) {
  const std::vector<std::string>& w = call.words;
  const std::string kind = w.size() > 1 ? w[1] : "";
  const core::FixtureMap fixtures = [this] {
    core::FixtureMap all;
    session_.Read([&all](const core::FixtureStore& s) { all = s.all(); });
    return all;
  }();
  auto need = [&w, &kind](std::size_t min, std::size_t max, const std::string& args) {
    if (w.size() < min || w.size() > max) {
      throw std::invalid_argument("usage: wizard " + kind + " " + args);
    }
  };
  try {
    if (kind == "valve") {
      need(4, 4, "GRASP AXIS");
      pending_ = plan::TurnSteps(w[2], w[3], fixtures);
    } else if (kind == "hinge") {
      need(5, 5, "GRASP LATCH HINGE");
      pending_ = plan::HingeSteps(w[2], w[3], w[4], fixtures);
    } else if (kind == "pick") {
      need(4, 5, "GRASP LIFT [DROP]");
      pending_ = plan::PickSteps(w[2], w[3], w.size() == 5 ? w[4] : "", fixtures);
    } else if (kind == "place") {
      need(3, 3, "DROP");
      pending_ = plan::PlaceSteps(w[2], fixtures);
    } else if (kind == "cut") {
      need(4, 4, "PATH APPROACH");
      pending_ = plan::CutSteps(w[2], w[3], fixtures);
    } else {
      throw std::invalid_argument("usage: " + UsageOf("wizard"));
    }
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind("usage: ", 0) == 0) throw;
    throw std::invalid_argument("wizard " + kind + ": " + what);
  }
  std::string text;
  for (const auto& s : pending_) text += "\n  " + s.ToString();
  printer_.Result("wizard", true, "request (send it with `plan send`):" + text,
                  {{"steps", StepTexts(pending_)}}, "");
  return true;
}

bool Client::WaitPlan(Call& call) {
  const CommandLine& cmd = call.options();
  const std::string id = cmd.positional.size() > 2 ? cmd.positional[2] : last_plan_id_;
  if (id.empty()) throw std::invalid_argument("no plan was sent yet: wait plan ID");
  double timeout = 0;
  const auto ms = call.Timeout(30.0, &timeout);
  if (!plans_->WaitFor(id, ms)) {
    // Say what to do: a planner that died leaves no answer, and the request goes out
    // again by itself only when one starts.
    const int planners = plans_->MatchedPlanners();
    throw std::runtime_error(
        "timed out after " + FormatFixed(timeout, 0) + " s waiting for plan " + id +
        (planners == 0
             ? ": no planner is running; the request goes out again when one starts "
               "(wait plan " +
                   id + " again, or send the plan again)"
             : " (a planner is running and has not answered: wait plan " + id + " again)"));
  }
  const auto r = *plans_->Get(id);
  const std::string status = plan::StatusName(r.status);
  printer_.Result("wait plan", r.ok(), "plan " + id + ": " + status,
                  {{"id", id}, {"status", status}, {"planning_ms", r.planning_time_s * 1000}},
                  r.ok() ? "" : "plan " + id + " " + status + ": " + r.reason);
  return r.ok();
}

bool Client::PlanShow(Call& call) {
  const std::vector<std::string>& words = call.words;
  if (words.size() < 3 || words.size() > 4 || (words.size() == 4 && words[3] != "joints")) {
    throw std::invalid_argument("usage: " + UsageOf("plan show"));
  }
  auto r = plans_->Get(words[2]);
  if (!r) throw std::invalid_argument("no plan named '" + words[2] + "' (see `plans`)");
  double motion = 0;
  for (const auto& seg : r->segments) motion += seg.duration();
  Json o = {{"id", r->id},
            {"operator", r->operator_name},
            {"status", plan::StatusName(r->status)},
            {"segments", r->segments.size()},
            {"planning_ms", r->planning_time_s * 1000},
            {"duration_s", motion}};
  std::string human =
      fmt::format("plan {} by {}: {}, {} segments, {} s of motion, planned in {} ms", r->id,
                  r->operator_name, plan::StatusName(r->status), r->segments.size(),
                  FormatFixed(motion, 2), FormatFixed(r->planning_time_s * 1000, 1));
  if (!r->ok()) {
    o["failed_step"] = r->failed_step + 1;
    o["reason"] = r->reason;
    human += "\n  failed";
    if (r->failed_step >= 0) human += fmt::format(" at step {}", r->failed_step + 1);
    human += ": " + r->reason;
  }
  human += Preview(*r, words.size() == 4, o);
  printer_.Result("plan show", true, human, {{"plan", o}}, "");
  return true;
}

bool Client::PlanSend(Call& call) {
  if (pending_.empty()) throw std::invalid_argument("nothing to send: run a wizard first");
  double budget = kDefaultBudget;
  RestOf(call.line, "send", &budget);
  return SendPlan(pending_, budget);
}

}  // namespace jig::client
