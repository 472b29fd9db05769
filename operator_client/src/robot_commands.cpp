// The robot commands of the client: execution, supervision, teleoperation,
// driving, and the robot's state and the executor's status.
#include <fmt/format.h>
#include <jig/client/client.h>
#include <jig/core/clock.h>
#include <jig/core/text.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

namespace jig::client {
namespace {

using core::FormatFixed;

// `step=K` (1-based on the command line) as a 0-based step; `fallback` if absent.
int StepOption(CommandLine& cmd, int fallback) {
  if (!cmd.options.count("step")) return fallback;
  const std::string& text = cmd.options["step"];
  long long step = -1;
  try {
    step = core::ParseInteger(text, "step") - 1;
  } catch (const std::invalid_argument&) {
    step = -1;
  }
  if (step < 0 || step > std::numeric_limits<int>::max()) {
    throw std::invalid_argument("step must be a whole number >= 1 (got '" + text + "')");
  }
  return static_cast<int>(step);
}

// The numbers of words[from...]; "'x' is not a number (usage: ...)".
std::vector<double> Numbers(const std::vector<std::string>& words, std::size_t from,
                            const std::string& usage) {
  std::vector<double> out;
  for (std::size_t i = from; i < words.size(); ++i) {
    double v = 0;
    if (!core::ParseNumberToken(words[i], false, &v)) {
      throw std::invalid_argument("'" + words[i] + "' is not a number (usage: " + usage + ")");
    }
    out.push_back(v);
  }
  return out;
}

std::string Numbers(const Eigen::VectorXd& v, int digits, double scale = 1) {
  std::vector<std::string> texts;
  for (Eigen::Index i = 0; i < v.size(); ++i) texts.push_back(FormatFixed(v[i] * scale, digits));
  return core::Join(texts, " ");
}

}  // namespace

void Client::WaitForExecutor() {
  // Commands are not kept for executors that have not joined yet: give one that
  // is starting (discovery takes a moment) a few seconds before sending into
  // the void.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (executor_->MatchedExecutors() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::string Client::ExecutorNote() const {
  return executor_->MatchedExecutors() == 0 ? " (no executor is running)" : "";
}

bool Client::Sent(const Call& call, const std::string& what, Json fields) {
  fields["executors"] = executor_->MatchedExecutors();
  printer_.Result(call.words[0], true, what + ExecutorNote(), fields, "");
  return true;
}

bool Client::ExecutePlan(Call& call) {
  CommandLine& cmd = call.options();
  if (cmd.positional.size() != 2) throw std::invalid_argument("usage: " + UsageOf("execute"));
  const int step = StepOption(cmd, -1);
  const std::string& plan = cmd.positional[1];
  if (plans_) {
    auto r = plans_->Get(plan);
    if (!r) throw std::invalid_argument("no plan named '" + plan + "' (see `plans`)");
    if (!r->ok()) {
      throw std::invalid_argument("plan " + plan + " failed (" + plan::StatusName(r->status) +
                                  "): nothing to execute");
    }
  }
  executor_->Send("execute", plan, step);
  return Sent(call, "executing " + plan + (step >= 0 ? " step " + std::to_string(step + 1) : ""),
              {{"plan", plan}, {"step", step + 1}});
}

bool Client::PreviewCommand(Call& call) {
  CommandLine& cmd = call.options();
  if (cmd.positional.size() != 2) throw std::invalid_argument("usage: " + UsageOf("preview"));
  const int step = StepOption(cmd, 0);
  executor_->Send("preview", cmd.positional[1], step);
  return Sent(call, fmt::format("preview of {} step {} requested", cmd.positional[1], step + 1));
}

bool Client::Supervise(Call& call) {
  const std::string& verb = call.words[0];
  if (call.words.size() != 1) throw std::invalid_argument("usage: " + verb);
  executor_->Send(verb);
  return Sent(call, verb);
}

bool Client::EStop(Call& call) {
  const auto& w = call.words;
  if (w.size() > 2 || (w.size() == 2 && w[1] != "release")) {
    throw std::invalid_argument("usage: " + UsageOf("estop"));
  }
  const bool release = w.size() == 2;
  executor_->Send(release ? "release" : "estop");
  return Sent(call, release ? "emergency stop released" : "EMERGENCY STOP");
}

bool Client::Teleop(Call& call) {
  const std::string usage = UsageOf("teleop");
  if (call.words.size() != 4 && call.words.size() != 7) {
    throw std::invalid_argument("usage: " + usage);
  }
  const std::vector<double> delta = Numbers(call.words, 1, usage);
  last_motion_sent_ns_ = core::WallClockNs();
  executor_->Send("teleop", "", -1, delta);
  return Sent(call, "teleop sent");
}

bool Client::Drive(Call& call) {
  const std::string usage = UsageOf("drive");
  if (call.words.size() != 4) throw std::invalid_argument("usage: " + usage);
  const std::vector<double> delta = Numbers(call.words, 1, usage);
  last_motion_sent_ns_ = core::WallClockNs();
  executor_->Send("drive", "", -1, delta);
  return Sent(call, "drive sent");
}

bool Client::Gripper(Call& call) {
  const auto& w = call.words;
  if (w.size() != 2 || (w[1] != "open" && w[1] != "close")) {
    throw std::invalid_argument("usage: " + UsageOf("gripper"));
  }
  executor_->Send("gripper", "", -1, {w[1] == "close" ? 1.0 : 0.0});
  return Sent(call, "gripper " + w[1]);
}

bool Client::Queue(Call& call) {
  const std::string& verb = call.words[0];
  const auto s = executor_->status();
  if (!s.valid) throw std::runtime_error("no executor status yet" + ExecutorNote());
  std::string human = "mode " + s.mode + ", " + s.state;
  if (!s.current_segment.empty()) human += ", running " + s.current_segment;
  human += fmt::format(", {} queued", s.queue.size());
  for (const auto& q : s.queue) human += "\n  " + q;
  if (verb == "status" && !s.last_stop_reason.empty()) {
    human += "\n  last stop: " + s.last_stop_reason;
  }
  printer_.Result(verb, true, human,
                  {{"mode", s.mode},
                   {"state", s.state},
                   {"current", s.current_segment},
                   {"queue", s.queue},
                   {"last_stop_reason", s.last_stop_reason},
                   {"events", s.event_count}},
                  "");
  return true;
}

bool Client::Robot(Call&) {
  // A client started a moment ago has no state yet: give discovery and the first sample
  // their moment, as the hand's start does.
  const auto r = executor_->WaitForState();
  if (!r.valid) throw std::runtime_error("no robot state yet" + ExecutorNote());
  std::string human = fmt::format(
      "mode {}  t={} s\n  base {} {} yaw {}\n  gripper {}{}\n  wrist force {} N, torque {} N m",
      r.mode, FormatFixed(r.sim_time_s, 2), FormatFixed(r.base_x, 3), FormatFixed(r.base_y, 3),
      FormatFixed(r.base_yaw, 3), r.tcp.ToShortString(), r.grasped.empty() ? "" : " holding",
      FormatFixed(r.wrench.head<3>().norm(), 1), FormatFixed(r.wrench.tail<3>().norm(), 2));
  const std::string q = Numbers(r.q, 3);
  human += "\n  joints " + q;
  printer_.Result("robot", true, human,
                  {{"mode", r.mode},
                   {"sim_time_s", r.sim_time_s},
                   {"tcp", r.tcp.ToShortString()},
                   {"wrist_force_n", r.wrench.head<3>().norm()},
                   {"joints", q},
                   {"holding", !r.grasped.empty()}},
                  "");
  return true;
}

bool Client::WaitIdle(Call& call) {
  double timeout = 0;
  const auto ms = call.Timeout(60.0, &timeout);
  if (!executor_->WaitUntil(
          [](const dds::ExecutorStatusView& s, const auto&) {
            return s.valid && s.state == "idle" && s.queue.empty() && s.current_segment.empty();
          },
          ms)) {
    throw std::runtime_error("timed out after " + FormatFixed(timeout, 0) +
                             " s waiting for the executor to be idle");
  }
  printer_.Result("wait idle", true, "the executor is idle", {}, "");
  return true;
}

bool Client::WaitMotion(Call& call) {
  double timeout = 0;
  const auto ms = call.Timeout(60.0, &timeout);
  // The motion this client's last teleop or drive command started (the
  // executor acknowledges each one with motion_started), then its end.
  if (last_motion_sent_ns_ == 0) {
    throw std::runtime_error("this operator has sent no teleop or drive command");
  }
  std::string outcome;
  bool ok = false;
  const bool done = executor_->WaitUntil(
      [&](const dds::ExecutorStatusView&, const std::vector<dds::ExecutorEventView>& events) {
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
            outcome = "the motion was cut short: " + e.type +
                      (e.detail.empty() ? "" : " (" + e.detail + ")");
            return true;
          }
        }
        return false;
      },
      ms);
  if (!done) {
    throw std::runtime_error("timed out after " + FormatFixed(timeout, 0) +
                             " s waiting for the motion to end");
  }
  printer_.Result("wait motion", ok, outcome, {}, ok ? "" : outcome);
  return ok;
}

bool Client::WaitExecuted(Call& call) {
  CommandLine& cmd = call.options();
  double timeout = 0;
  const auto ms = call.Timeout(60.0, &timeout);
  if (cmd.positional.size() != 3) throw std::invalid_argument("usage: " + UsageOf("wait executed"));
  const std::string plan = cmd.positional[2];
  const bool one_step = cmd.options.count("step") > 0;
  std::size_t last_step = 0;
  if (one_step) {
    last_step = static_cast<std::size_t>(StepOption(cmd, 0));
  } else if (plans_) {
    if (auto r = plans_->Get(plan); r && !r->segments.empty()) {
      last_step = static_cast<std::size_t>(r->segments.back().step);
    }
  }
  const std::string last = plan + "/" + std::to_string(last_step);
  std::string outcome;
  bool ok = false;
  const bool done = executor_->WaitUntil(
      [&](const dds::ExecutorStatusView&, const std::vector<dds::ExecutorEventView>& events) {
        for (const auto& e : events) {
          const bool mine =
              e.segment.rfind(plan + "/", 0) == 0 || e.detail.find(plan) != std::string::npos;
          if (e.type == "segment_ended" && e.segment == last) {
            ok = true;
            outcome = one_step ? fmt::format("plan {} step {} executed", plan, last_step + 1)
                               : "plan " + plan + " executed";
            return true;
          }
          if (mine && (e.type == "segment_refused" || e.type == "stopped" || e.type == "aborted")) {
            outcome = "plan " + plan + " stopped: " + e.detail;
            return true;
          }
        }
        return false;
      },
      ms);
  if (!done) {
    throw std::runtime_error("timed out after " + FormatFixed(timeout, 0) + " s waiting for plan " +
                             plan + " to execute");
  }
  printer_.Result("wait executed", ok, outcome, {{"plan", plan}, {"executed", ok}},
                  ok ? "" : outcome);
  return ok;
}

}  // namespace jig::client
