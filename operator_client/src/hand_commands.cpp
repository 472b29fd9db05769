// The operator's guided hand: hand start/stop/status/move, camera and fact.
#include <fmt/format.h>
#include <jig/client/client.h>
#include <jig/core/clock.h>
#include <jig/core/text.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "hand_session.h"
#include "teleprog_session.h"

namespace jig::client {
namespace {

using core::FormatFixed;

// Refuses options other than `allowed` ("unknown option 'x' (usage: ...)").
void OnlyOptions(const CommandLine& cmd, const std::vector<std::string>& allowed,
                 const std::string& usage) {
  for (const auto& key : cmd.option_order) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw std::invalid_argument("unknown option '" + key + "' (usage: " + usage + ")");
    }
  }
}

Json PoseJson(const core::Pose& p) { return p.ToString(); }

// The byte read within `ms` on standard input, -1 if none came.
int ReadByteWithin(int ms) {
  pollfd pfd{STDIN_FILENO, POLLIN, 0};
  unsigned char c = 0;
  if (poll(&pfd, 1, ms) > 0 && read(STDIN_FILENO, &c, 1) == 1) return c;
  return -1;
}

// After an Esc: the jogging key an arrow or page key stands for, 0 for a lone Esc
// (leave), -1 for another sequence (ignored). Arrows move left/right/up/down on the
// screen, Page Up/Down towards and away from you.
int EscapeKey() {
  const int first = ReadByteWithin(30);
  if (first < 0) return 0;
  if (first != '[' && first != 'O') return -1;
  const int code = ReadByteWithin(30);
  switch (code) {
    case 'A':
      return 'w';
    case 'B':
      return 's';
    case 'C':
      return 'd';
    case 'D':
      return 'a';
    case '5':
    case '6':
      ReadByteWithin(30);  // the closing '~'
      return code == '5' ? 'r' : 'f';
    default:
      // The rest of a longer sequence (function keys, modifiers), up to its end.
      while (code >= 0 && code < 0x40) {
        const int next = ReadByteWithin(30);
        if (next < 0 || next >= 0x40) break;
      }
      return -1;
  }
}

Json Vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

std::string Newtons(const Eigen::Vector3d& f) {
  return fmt::format("{} {} {} N", FormatFixed(f.x(), 3), FormatFixed(f.y(), 3),
                     FormatFixed(f.z(), 3));
}

}  // namespace

Client::~Client() = default;

HandSession& Client::Hand() {
  if (!hand_) {
    auto hand = std::make_unique<HandSession>(session_, *executor_, facts_, model_);
    const std::lock_guard<std::mutex> lock(status_mutex_);
    hand_ = std::move(hand);
  }
  return *hand_;
}

// The status line: one bracketed part each, in this order; a part with nothing to say is
// left out. Each part is composed by a function of its own.
std::string Client::PromptStatus() const {
  const std::lock_guard<std::mutex> lock(status_mutex_);
  std::string line;
  const auto part = [&line](const std::string& text) {
    if (!text.empty()) line += "[" + text + "] ";
  };
  part(ExecutorPart());  // the executor's mode, state and queue; the robot state's age
  part(LinkPart());      // the link: round trip, bytes received and sent per second
  part(ProgressPart());  // this operator's plans being computed; the segment running
  part(OthersPart());    // what the other operators are editing
  return line + (hand_ ? hand_->PromptLine() : "");  // the guided hand, when it is on
}

std::string Client::ExecutorPart() const {
  if (executor_ == nullptr || executor_->MatchedExecutors() == 0) return "";
  const dds::ExecutorStatusView s = executor_->status();
  if (!s.valid) return "";
  std::string text = fmt::format("{} {}, {} queued", s.mode, s.state, s.queue.size());
  // The age of the newest robot state: what the link and the state rate delay it by.
  const dds::RobotStateView state = executor_->state();
  if (state.valid) {
    const double age_s = static_cast<double>(core::WallClockNs() - state.stamp_ns) * 1e-9;
    if (age_s >= 0.1) text += ", robot seen " + FormatFixed(age_s, 1) + " s ago";
  }
  return text;
}

std::string Client::ProgressPart() const {
  std::vector<std::string> items;
  const auto now = std::chrono::steady_clock::now();
  // A spinner that turns while something is being computed, a quarter turn per 0.2 s.
  static constexpr char kSpinner[] = {'|', '/', '-', '\\'};
  const auto spin_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count();
  const char spinner = kSpinner[(spin_ms / 200) % 4];
  if (plans_ != nullptr) {
    for (auto it = planning_.begin(); it != planning_.end();) {
      if (plans_->Get(it->first)) {
        it = planning_.erase(it);
        continue;
      }
      const double waited = std::chrono::duration<double>(now - it->second).count();
      items.push_back(
          fmt::format("{} planning {} {} s", spinner, it->first, FormatFixed(waited, 1)));
      ++it;
    }
  }
  if (executor_ == nullptr || executor_->MatchedExecutors() == 0) return core::Join(items, "; ");
  const dds::ExecutorStatusView s = executor_->status();
  if (!s.valid || s.current_segment.empty()) return core::Join(items, "; ");
  // The segment running: "PLAN/STEP". Which of its plan's segments it is, and how far along
  // its trajectory in time (robot time since it started, of the trajectory's duration).
  const std::string& id = s.current_segment;
  const std::size_t slash = id.rfind('/');
  const std::string plan_id = slash == std::string::npos ? id : id.substr(0, slash);
  int step = -1;
  if (slash != std::string::npos) {
    try {
      step = std::stoi(id.substr(slash + 1));
    } catch (const std::exception&) {
      step = -1;
    }
  }
  // The plan's segments: which of them is running and its duration.
  std::vector<std::pair<int, double>> segments;
  if (plans_ != nullptr) {
    if (const auto result = plans_->Get(plan_id)) {
      for (const auto& seg : result->segments) segments.emplace_back(seg.step, seg.duration());
    }
  }
  double started = -1;
  for (const auto& e : s.recent_events) {
    if (e.type == "segment_started" && e.segment == id) started = e.sim_time_s;
  }
  if (started < 0) {
    for (const auto& e : executor_->events()) {
      if (e.type == "segment_started" && e.segment == id) started = e.sim_time_s;
    }
  }
  const dds::RobotStateView state = executor_->state();
  const double elapsed =
      started >= 0 && state.valid ? std::max(0.0, state.sim_time_s - started) : -1;
  std::string text = "running " + id;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (segments[i].first != step) continue;
    text = fmt::format("{} segment {}/{}", plan_id, i + 1, segments.size());
    const double duration = segments[i].second;
    if (elapsed >= 0 && duration > 0) {
      text += fmt::format(" {:.0f}% {}/{} s", 100 * std::min(1.0, elapsed / duration),
                          FormatFixed(std::min(elapsed, duration), 1), FormatFixed(duration, 1));
    }
    break;
  }
  if (text.rfind("running ", 0) == 0 && elapsed >= 0) text += " " + FormatFixed(elapsed, 1) + " s";
  items.push_back(text);
  return core::Join(items, "; ");
}

std::string Client::OthersPart() const {
  std::vector<std::string> items;
  for (const auto& [name, activity] : session_.Activities()) {
    if (activity.fixture.empty()) continue;
    items.push_back(fmt::format("{} {} {}", name, activity.action, activity.fixture));
  }
  return core::Join(items, ", ");
}

bool Client::HandStart(Call& call) {
  CommandLine& cmd = call.options();
  const std::string usage = UsageOf("hand start");
  if (cmd.positional.size() != 2) throw std::invalid_argument("usage: " + usage);
  OnlyOptions(cmd, {"device", "tool"}, usage);
  const std::string device = cmd.options.count("device") ? cmd.options["device"] : "sim";
  const std::string tool = cmd.options.count("tool") ? cmd.options["tool"] : "gripper";
  const guidance::DeviceKind kind = guidance::ParseDevice(device);
  core::GetTool(tool);  // refuses an unknown tool before anything starts
  WaitForExecutor();
  HandSession& hand = Hand();
  hand.Start(kind, tool);
  hand.OnFired([this](const FiredCommand& f) { printer_.Fired(f.fixture, f.action, f.time_s); });
  std::string human = fmt::format("hand started: device {}, tool {}", device, tool);
  if (kind != guidance::DeviceKind::kSim) {
    human += "; no force feedback: clue forces move the hand (admittance) and are printed";
  }
  printer_.Result(
      "hand start", true, human + ExecutorNote(),
      {{"device", device}, {"tool", tool}, {"executors", executor_->MatchedExecutors()}}, "");
  if (kind == guidance::DeviceKind::kKeys && isatty(STDIN_FILENO) && !printer_.json()) {
    JogWithKeys();
  }
  return true;
}

bool Client::HandStop(Call& call) {
  if (call.words.size() != 2) throw std::invalid_argument("usage: " + UsageOf("hand stop"));
  const bool was = hand_ && hand_->running();
  if (hand_) hand_->Stop();
  printer_.Result("hand stop", true, was ? "hand stopped" : "the hand was not started",
                  {{"was_running", was}}, "");
  return true;
}

bool Client::HandStatus(Call& call) {
  if (call.words.size() != 2) throw std::invalid_argument("usage: " + UsageOf("hand status"));
  const client::HandStatus s = hand_ ? hand_->status() : client::HandStatus{};
  Json active = Json::array(), distances = Json::object(), fired = Json::array();
  std::string human;
  if (!s.running) {
    human = "the hand is not started (see `hand start`)";
  } else {
    human = fmt::format("hand on: device {}, tool {}, zoom {}", s.device, s.tool,
                        core::FormatNumber(s.zoom));
    human += "\n  commanded " + s.commanded.ToShortString() +
             (s.snapped.empty() ? "" : " (snapped on " + s.snapped + ")");
    human += "\n  hand      " + s.hand.ToShortString();
    human += "\n  clue " + Newtons(s.force);
    if (s.active.empty()) human += "\n  no fixture is active";
  }
  for (const auto& a : s.active) {
    active.push_back(a.name);
    distances[a.name] = a.distance_m;
    human += fmt::format("\n  {} at {} mm", a.name, FormatFixed(a.distance_m * 1000, 1));
  }
  for (const auto& f : s.fired) {
    fired.push_back({{"fixture", f.fixture}, {"action", f.action}, {"time_s", f.time_s}});
    human += fmt::format("\n  fired {}: {} at {} s", f.fixture, f.action, FormatFixed(f.time_s, 2));
  }
  if (!s.facts.empty()) human += "\n  facts: " + core::Join(s.facts);
  for (const auto& why : s.skipped) human += "\n  not guiding: " + why;
  printer_.Result("hand status", true, human,
                  {{"active", active},
                   {"snapped", s.snapped.empty() ? Json(nullptr) : Json(s.snapped)},
                   {"commanded", s.running ? PoseJson(s.commanded) : Json(nullptr)},
                   {"force", Vec(s.force)},
                   {"fired", fired},
                   {"running", s.running},
                   {"device", s.device},
                   {"tool", s.tool},
                   {"distances", distances},
                   {"commanded_tcp", s.running ? PoseJson(s.commanded_tcp) : Json(nullptr)},
                   {"hand", s.running ? PoseJson(s.hand) : Json(nullptr)},
                   {"torque", Vec(s.torque)},
                   {"facts", s.facts},
                   {"zoom", s.zoom}},
                  "");
  return true;
}

bool Client::HandMove(Call& call) {
  CommandLine& cmd = call.options();
  const std::string usage = UsageOf("hand move");
  OnlyOptions(cmd, {"speed", "timeout", "wait"}, usage);
  const auto& p = cmd.positional;
  if (p.size() != 5 && p.size() != 8) throw std::invalid_argument("usage: " + usage);
  double v[6] = {0, 0, 0, 0, 0, 0};
  for (std::size_t i = 2; i < p.size(); ++i) {
    if (!core::ParseNumberToken(p[i], false, &v[i - 2])) {
      throw std::invalid_argument("'" + p[i] + "' is not a number (usage: " + usage + ")");
    }
  }
  double speed = 0.05;
  if (cmd.options.count("speed")) {
    speed = core::ParseNumberIn(cmd.options["speed"], "speed", 1e-4, 0.1);
  }
  bool wait = true;
  if (cmd.options.count("wait")) {
    const std::string& w = cmd.options["wait"];
    if (w != "true" && w != "false") {
      throw std::invalid_argument("wait is true or false (got '" + w + "'; usage: " + usage + ")");
    }
    wait = w == "true";
  }
  double timeout = 0;
  const auto ms = call.Timeout(30.0, &timeout);
  if (!hand_ || !hand_->running()) {
    throw std::runtime_error("the hand is not started (see `hand start`)");
  }
  hand_->Move(Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5]), speed);
  if (!wait) {
    printer_.Result("hand move", true, "hand moving (`hand status` shows where it is)",
                    {{"waited", false}}, "");
    return true;
  }
  if (!hand_->WaitSettled(ms, interrupt_)) {
    throw std::runtime_error("timed out after " + FormatFixed(timeout, 0) +
                             " s waiting for the hand to come to rest");
  }
  const client::HandStatus s = hand_->status();
  printer_.Result("hand move", true,
                  "hand at rest, commanded " + s.commanded.ToShortString() +
                      (s.snapped.empty() ? "" : " (snapped on " + s.snapped + ")"),
                  {{"commanded", PoseJson(s.commanded)},
                   {"snapped", s.snapped.empty() ? Json(nullptr) : Json(s.snapped)}},
                  "");
  return true;
}

bool Client::CameraCommand(Call& call) {
  CommandLine& cmd = call.options();
  const std::string usage = UsageOf("camera");
  OnlyOptions(cmd, {"pose", "zoom"}, usage);
  if (cmd.positional.size() != 1) throw std::invalid_argument("usage: " + usage);
  HandSession& hand = Hand();
  const guidance::CameraView now = hand.camera();
  const core::Pose pose =
      cmd.options.count("pose") ? core::Pose::Parse(cmd.options["pose"]) : now.pose();
  double zoom = now.zoom();
  if (cmd.options.count("zoom")) {
    const std::string& text = cmd.options["zoom"];
    if (!core::ParseNumberToken(text, false, &zoom)) {
      throw std::invalid_argument("zoom must be a number > 0 (got '" + text + "')");
    }
  }
  hand.SetCamera(pose, zoom);
  printer_.Result(
      "camera", true,
      fmt::format("camera at {}, zoom {}", pose.ToShortString(), core::FormatNumber(zoom)),
      {{"pose", pose.ToString()}, {"zoom", zoom}}, "");
  return true;
}

namespace {

// NAME true|false or NAME=true|false, from the words after the command's.
std::pair<std::string, bool> FactWords(const std::vector<std::string>& w, std::size_t first,
                                       const std::string& usage) {
  std::string name, value;
  if (w.size() == first + 1 && w[first].find('=') != std::string::npos) {
    name = w[first].substr(0, w[first].find('='));
    value = w[first].substr(w[first].find('=') + 1);
  } else if (w.size() == first + 2) {
    name = w[first];
    value = w[first + 1];
  } else {
    throw std::invalid_argument("usage: " + usage);
  }
  guidance::CheckFactName(name);
  if (value != "true" && value != "false") {
    throw std::invalid_argument("a fact is true or false (got '" + value + "' for " + name +
                                "; usage: " + usage + ")");
  }
  return {name, value == "true"};
}

}  // namespace

bool Client::Fact(Call& call) {
  const auto& w = call.words;
  if (w.size() == 1) {
    Json list = Json::array();
    std::string human;
    if (facts_) {
      for (const auto& [name, f] : facts_->settings()) {
        list.push_back({{"fact", name}, {"holds", f.holds}, {"operator", f.operator_name}});
        human += fmt::format("{}{} {} (set by {})", human.empty() ? "" : "\n", name,
                             f.holds ? "holds" : "does not hold", f.operator_name);
      }
    } else if (hand_) {
      for (const auto& name : hand_->facts()) {
        list.push_back({{"fact", name}, {"holds", true}, {"operator", ""}});
        human += (human.empty() ? "" : "\n") + name + " holds";
      }
    }
    printer_.Result("fact", true, human.empty() ? "no fact is set" : human, {{"facts", list}}, "");
    return true;
  }
  const auto [name, holds] = FactWords(w, 1, UsageOf("fact"));
  std::vector<std::string> holding;
  if (facts_) {
    facts_->Set(name, holds);
    if (hand_) hand_->SyncFacts();
    holding = facts_->holding();
  } else {
    Hand().SetFact(name, holds);
    holding = Hand().facts();
  }
  printer_.Result("fact", true, name + (holds ? " holds" : " does not hold"),
                  {{"fact", name}, {"holds", holds}, {"facts", holding}}, "");
  return true;
}

bool Client::WaitFact(Call& call) {
  double timeout = 10;
  std::vector<std::string> w = call.words;
  if (w.size() > 3 && w.back().rfind("timeout=", 0) == 0) {
    if (!core::ParseNumberToken(w.back().substr(8), false, &timeout) || timeout < 0) {
      throw std::invalid_argument("timeout must be a number of seconds >= 0 (got '" +
                                  w.back().substr(8) + "')");
    }
    w.pop_back();
  }
  const auto [name, holds] = FactWords(w, 2, UsageOf("wait fact"));
  if (!facts_) throw std::runtime_error("facts are not shared in this client");
  std::string who;
  const bool ok = facts_->WaitUntil(
      [&, name = name, holds = holds](const std::map<std::string, dds::FactSetting>& facts) {
        const auto it = facts.find(name);
        if (it == facts.end() ? holds : it->second.holds != holds) return false;
        who = it == facts.end() ? "" : it->second.operator_name;
        return true;
      },
      std::chrono::milliseconds(static_cast<long long>(timeout * 1000)));
  if (!ok) {
    throw std::runtime_error(fmt::format("timed out after {} s waiting for {} to be {}",
                                         core::FormatNumber(timeout), name, holds));
  }
  if (hand_) hand_->SyncFacts();
  printer_.Result(
      "wait fact", true,
      name + (holds ? " holds" : " does not hold") + (who.empty() ? "" : " (set by " + who + ")"),
      {{"fact", name}, {"holds", holds}, {"operator", who}}, "");
  return true;
}

void Client::JogWithKeys() {
  KeysDevice* keys = hand_ ? hand_->keys() : nullptr;
  if (keys == nullptr) return;
  termios old{};
  if (tcgetattr(STDIN_FILENO, &old) != 0) return;
  termios raw = old;
  raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  tcsetattr(STDIN_FILENO, TCSANOW, &raw);
  terminal_taken_ = true;
  std::printf(
      "jogging: a/d or arrows left/right, w/s or arrows up/down, r/f or Page Up/Down towards/"
      "away from you, i/k j/l u/o turn, +/- speed; q or Esc leaves (the hand stays on until "
      "`hand stop`)\n");
  while (!(interrupt_ && *interrupt_)) {
    const int c = ReadByteWithin(50);
    if (c == 'q' || c == 4) break;
    if (c == 27) {
      const int key = EscapeKey();
      if (key == 0) break;
      if (key > 0) keys->Key(static_cast<char>(key));
    } else if (c > 0) {
      keys->Key(static_cast<char>(c));
    }
    std::printf("\r\033[K%s(speed %s m/s)", hand_->PromptLine().c_str(),
                FormatFixed(keys->speed(), 4).c_str());
    std::fflush(stdout);
  }
  tcsetattr(STDIN_FILENO, TCSANOW, &old);
  terminal_taken_ = false;
  std::printf("\n");
}

}  // namespace jig::client
