// The robot commands of the client: execution, supervision, teleoperation,
// driving, and the robot's state and the executor's status.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>
#include <stdexcept>

#include "jig/client/client.h"
#include "jig/core/clock.h"
#include "jig/client/command_line.h"

namespace jig::client {
namespace {

using core::JsonObject;

std::string Num(double v, int digits = 3) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// `step=K` (1-based on the command line) as a 0-based step; `fallback` if absent.
int StepOption(CommandLine& cmd, int fallback) {
  if (!cmd.options.count("step")) return fallback;
  const std::string& text = cmd.options["step"];
  std::size_t used = 0;
  int step = -1;
  try {
    step = std::stoi(text, &used) - 1;
  } catch (...) {
    used = 0;
  }
  if (used == 0 || used != text.size() || step < 0) {
    throw std::invalid_argument("step must be a whole number >= 1 (got '" + text + "')");
  }
  return step;
}

std::vector<double> Numbers(const std::vector<std::string>& words, std::size_t from, const std::string& usage) {
  std::vector<double> out;
  for (std::size_t i = from; i < words.size(); ++i) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(words[i], &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != words[i].size()) {
      throw std::invalid_argument("'" + words[i] + "' is not a number (usage: " + usage + ")");
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace

bool Client::RunRobot(const std::vector<std::string>& words, const std::string& line) {
  if (!executor_) throw std::runtime_error("robot commands are not available in this client");
  const std::string& verb = words[0];
  // Commands are not kept for executors that have not joined yet: give one that
  // is starting (discovery takes a moment) a few seconds before sending into
  // the void.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (executor_->MatchedExecutors() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const std::string note = executor_->MatchedExecutors() == 0 ? " (no executor is running)" : "";
  auto sent = [&](const std::string& what, JsonObject fields = {}) {
    printer_.Result(verb, true, what + note, fields.Add("executors", executor_->MatchedExecutors()), "");
    return true;
  };
  if (verb == "execute") {
    CommandLine cmd = CommandLine::Parse(line);
    if (cmd.positional.size() != 2) throw std::invalid_argument("usage: execute PLAN [step=K]");
    const int step = StepOption(cmd, -1);
    const std::string& plan = cmd.positional[1];
    if (plans_) {
      auto r = plans_->Get(plan);
      if (!r) throw std::invalid_argument("no plan named '" + plan + "' (see `plans`)");
      if (!r->ok()) throw std::invalid_argument("plan " + plan + " failed (" + plan::StatusName(r->status) + "): nothing to execute");
    }
    executor_->Send("execute", plan, step);
    return sent("executing " + plan + (step >= 0 ? " step " + std::to_string(step + 1) : ""),
                JsonObject().Add("plan", plan).Add("step", step + 1));
  }
  if (verb == "preview") {
    CommandLine cmd = CommandLine::Parse(line);
    if (cmd.positional.size() != 2) throw std::invalid_argument("usage: preview PLAN [step=K]");
    const int step = StepOption(cmd, 0);
    executor_->Send("preview", cmd.positional[1], step);
    return sent("preview of " + cmd.positional[1] + " step " + std::to_string(step + 1) + " requested");
  }
  if (verb == "step" || verb == "pause" || verb == "resume" || verb == "abort" || verb == "clear") {
    if (words.size() != 1) throw std::invalid_argument("usage: " + verb);
    executor_->Send(verb);
    return sent(verb);
  }
  if (verb == "estop") {
    if (words.size() > 2 || (words.size() == 2 && words[1] != "release")) throw std::invalid_argument("usage: estop [release]");
    executor_->Send(words.size() == 2 ? "release" : "estop");
    return sent(words.size() == 2 ? "emergency stop released" : "EMERGENCY STOP");
  }
  if (verb == "teleop") {
    const std::string usage = "teleop DX DY DZ [DROLL DPITCH DYAW]";
    if (words.size() != 4 && words.size() != 7) throw std::invalid_argument("usage: " + usage);
    auto v = Numbers(words, 1, usage);
    last_motion_sent_ns_ = core::WallClockNs();
    executor_->Send("teleop", "", -1, v);
    return sent("teleop sent");
  }
  if (verb == "drive") {
    const std::string usage = "drive DX DY DYAW";
    if (words.size() != 4) throw std::invalid_argument("usage: " + usage);
    const std::vector<double> delta = Numbers(words, 1, usage);
    last_motion_sent_ns_ = core::WallClockNs();
    executor_->Send("drive", "", -1, delta);
    return sent("drive sent");
  }
  if (verb == "gripper") {
    if (words.size() != 2 || (words[1] != "open" && words[1] != "close")) throw std::invalid_argument("usage: gripper open|close");
    executor_->Send("gripper", "", -1, {words[1] == "close" ? 1.0 : 0.0});
    return sent("gripper " + words[1]);
  }
  if (verb == "queue" || verb == "status") {
    const auto s = executor_->status();
    if (!s.valid) throw std::runtime_error("no executor status yet" + note);
    std::ostringstream human;
    human << "mode " << s.mode << ", " << s.state;
    if (!s.current_segment.empty()) human << ", running " << s.current_segment;
    human << ", " << s.queue.size() << " queued";
    for (const auto& q : s.queue) human << "\n  " << q;
    if (verb == "status" && !s.last_stop_reason.empty()) human << "\n  last stop: " << s.last_stop_reason;
    printer_.Result(verb, true, human.str(),
                    JsonObject().Add("mode", s.mode).Add("state", s.state).Add("current", s.current_segment)
                        .Add("queue", s.queue).Add("last_stop_reason", s.last_stop_reason)
                        .Add("events", s.event_count),
                    "");
    return true;
  }
  if (verb == "robot") {
    const auto r = executor_->state();
    if (!r.valid) throw std::runtime_error("no robot state yet" + note);
    std::ostringstream human;
    human << "mode " << r.mode << "  t=" << Num(r.sim_time_s, 2) << " s\n  base " << Num(r.base_x) << " "
          << Num(r.base_y) << " yaw " << Num(r.base_yaw) << "\n  gripper " << r.tcp.ToShortString()
          << (r.grasped.empty() ? "" : " holding") << "\n  wrist force " << Num(r.wrench.head<3>().norm(), 1)
          << " N, torque " << Num(r.wrench.tail<3>().norm(), 2) << " N m";
    std::string q;
    for (Eigen::Index i = 0; i < r.q.size(); ++i) q += (i ? " " : "") + Num(r.q[i], 3);
    human << "\n  joints " << q;
    std::vector<JsonObject> objects;
    for (const auto& o : r.objects) {
      std::string angles;
      for (double a : o.angles) angles += (angles.empty() ? "" : " ") + Num(a * 180 / M_PI, 1);
      human << "\n  " << o.kind << " " << o.name << " at " << o.pose.ToShortString()
            << (angles.empty() ? "" : ", angles " + angles + " deg");
      if (o.kind == "wall") human << "\n    cut trace: " << o.trace.size() << " points";
      objects.push_back(JsonObject().Add("name", o.name).Add("kind", o.kind).Add("pose", o.pose.ToShortString())
                            .Add("angles_deg", angles).Add("trace_points", static_cast<int>(o.trace.size())));
    }
    printer_.Result("robot", true, human.str(),
                    JsonObject().Add("mode", r.mode).Add("sim_time_s", r.sim_time_s).Add("tcp", r.tcp.ToShortString())
                        .Add("wrist_force_n", r.wrench.head<3>().norm()).Add("joints", q)
                        .Add("holding", !r.grasped.empty()).Add("objects", objects),
                    "");
    return true;
  }
  // wait executed PLAN [timeout=S] | wait idle [timeout=S]
  CommandLine cmd = CommandLine::Parse(line);
  const double timeout = cmd.options.count("timeout") ? ParseSeconds("timeout", cmd.options["timeout"]) : 60.0;
  const auto ms = std::chrono::milliseconds(static_cast<long long>(timeout * 1000));
  if (words[1] == "idle") {
    if (!executor_->WaitUntil([](const dds::ExecutorStatusView& s, const auto&) {
          return s.valid && s.state == "idle" && s.queue.empty() && s.current_segment.empty();
        }, ms)) {
      throw std::runtime_error("timed out after " + Num(timeout, 0) + " s waiting for the executor to be idle");
    }
    printer_.Result("wait idle", true, "the executor is idle", {}, "");
    return true;
  }
  const std::string usage = "usage: wait executed PLAN [step=K] [timeout=S]";
  if (words[1] == "motion") {
    // The motion this client's last teleop or drive command started (the
    // executor acknowledges each one with motion_started), then its end.
    if (last_motion_sent_ns_ == 0) throw std::runtime_error("this operator has sent no teleop or drive command");
    std::string outcome;
    bool ok = false;
    const bool done = executor_->WaitUntil([&](const dds::ExecutorStatusView&, const std::vector<dds::ExecutorEventView>& events) {
      bool started = false;
      for (const auto& e : events) {
        if (!started) {
          started = e.type == "motion_started" && e.stamp_ns >= last_motion_sent_ns_;
          continue;
        }
        if (e.type == "motion_ended") {
          ok = true;
          outcome = e.detail + " motion ended";
          return true;
        }
        if (e.type == "stopped" || e.type == "estop" || e.type == "mode_changed") {
          outcome = "the motion was cut short: " + e.type + (e.detail.empty() ? "" : " (" + e.detail + ")");
          return true;
        }
      }
      return false;
    }, ms);
    if (!done) throw std::runtime_error("timed out after " + Num(timeout, 0) + " s waiting for the motion to end");
    printer_.Result("wait motion", ok, outcome, {}, ok ? "" : outcome);
    return ok;
  }
  if (cmd.positional.size() != 3) throw std::invalid_argument(usage);
  const std::string plan = cmd.positional[2];
  std::size_t last_step = 0;
  if (cmd.options.count("step")) {
    last_step = static_cast<std::size_t>(StepOption(cmd, 0));
  } else if (plans_) {
    if (auto r = plans_->Get(plan); r && !r->segments.empty()) last_step = static_cast<std::size_t>(r->segments.back().step);
  }
  const std::string last = plan + "/" + std::to_string(last_step);
  std::string outcome;
  bool ok = false;
  const bool done = executor_->WaitUntil([&](const dds::ExecutorStatusView&, const std::vector<dds::ExecutorEventView>& events) {
    for (const auto& e : events) {
      const bool mine = e.segment.rfind(plan + "/", 0) == 0 || e.detail.find(plan) != std::string::npos;
      if (e.type == "segment_ended" && e.segment == last) {
        ok = true;
        outcome = cmd.options.count("step") ? "plan " + plan + " step " + std::to_string(last_step + 1) + " executed"
                                            : "plan " + plan + " executed";
        return true;
      }
      if (mine && (e.type == "segment_refused" || e.type == "stopped" || e.type == "aborted")) {
        outcome = "plan " + plan + " stopped: " + e.detail;
        return true;
      }
    }
    return false;
  }, ms);
  if (!done) throw std::runtime_error("timed out after " + Num(timeout, 0) + " s waiting for plan " + plan + " to execute");
  printer_.Result("wait executed", ok, outcome, JsonObject().Add("plan", plan).Add("executed", ok), ok ? "" : outcome);
  return ok;
}

}  // namespace jig::client
