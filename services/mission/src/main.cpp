// jig-mission: one DRC task end to end. Starts the world service, the planner,
// the executor with the simulated robot (and the scenario's model error) and
// one `jig` client per operator, each running its share of the scenario's
// playbook; shows who does what as it happens; then judges the result against
// the simulator's truth and breaks the task time down as the paper's Fig. 12.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "jig/core/cli.h"
#include "jig/core/clock.h"
#include "jig/core/json_writer.h"
#include "jig/dds/executor_channel.h"
#include "jig/dds/participant.h"
#include "jig/dds/plan_channel.h"
#include "jig/mission/judge.h"
#include "jig/mission/scenario.h"
#include "jig/mission/timeline.h"
#include "jig/world/scene.h"
#include "processes.h"

namespace {

namespace fs = std::filesystem;
using jig::core::JsonObject;
using jig::mission::Activity;

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

const char* kUsage =
    "usage: jig-mission [SCENARIO] [--operators N] [--fast | --speed X] [--json]\n"
    "                   [--domain N] [--link PROFILE] [--model-error OBJECT=POSE]...\n"
    "                   [--timeout S] [--keep DIR]\n"
    "\n"
    "Runs a DRC manipulation task end to end on this machine: jig-world, jig-planner,\n"
    "jig-executor (the simulated robot, with the scenario's model error) and N jig\n"
    "operator clients, each running its roles of the scenario's playbook. Prints who\n"
    "does what, then the score against the simulator's truth, the task time and its\n"
    "breakdown (trajectory execution, teleoperation, driving, planning, comms,\n"
    "fixturing, other). Every process it started is stopped when it ends, also on\n"
    "Ctrl-C. Exit status: 0 full points, 1 fewer points or a stop, 2 bad input,\n"
    "130 / 143 interrupted by SIGINT / SIGTERM. The task time is wall-clock time:\n"
    "with --fast the robot's motion takes a twentieth of it, planning does not.\n"
    "\n"
    "  SCENARIO            valve (default), door, debris, wall, or a scenario directory\n"
    "  --operators N       2, 3 (default) or 4 operators\n"
    "  --fast              run the simulation 20x faster than real time (= --speed 20)\n"
    "  --speed X           simulated seconds per wall second (default 1)\n"
    "  --json              the last line is a JSON summary\n"
    "  --domain N          DDS domain id (default: $JIG_DOMAIN, else a random one in 200..229)\n"
    "  --link PROFILE      the link to the robot, which sets the rate of its state messages\n"
    "                      (local, drc-good, drc-bad, teleprogramming; see jig-executor --help)\n"
    "  --model-error O=P   replaces the scenario's model error of object O (\"x y z r p y\")\n"
    "  --timeout S         give up after S wall seconds (default 900)\n"
    "  --keep DIR          keep every process' log in DIR (default: a temporary directory,\n"
    "                      removed at the end unless the task stopped or lost points)\n"
    "  --help              this text\n";

std::string Fixed(double v, int digits = 1) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The value of a flat "key":"string" or "key":literal field of a JSON line.
std::optional<std::string> JsonField(const std::string& line, const std::string& key) {
  const std::string pattern = "\"" + key + "\":";
  const auto at = line.find(pattern);
  if (at == std::string::npos) return std::nullopt;
  std::size_t i = at + pattern.size();
  if (i < line.size() && line[i] == '"') {
    std::string out;
    for (++i; i < line.size() && line[i] != '"'; ++i) {
      if (line[i] == '\\' && i + 1 < line.size()) {
        const char c = line[++i];
        if (c == 'n') out += '\n';
        else if (c == 't') out += '\t';
        else if (c == 'u' && i + 4 < line.size()) i += 4, out += '?';
        else out += c;
      } else {
        out += line[i];
      }
    }
    return out;
  }
  const auto end = line.find_first_of(",}", i);
  return line.substr(i, end == std::string::npos ? std::string::npos : end - i);
}

// One operator's running record, fed by its client's output.
struct OperatorLog {
  std::string name;
  std::vector<std::string> roles;
  std::int64_t last_ns = 0;  // when its previous command ended
  std::string last_error;
  int commands = 0;
};

struct Run {
  std::mutex mutex;
  jig::mission::Timeline timeline;
  std::int64_t first_ns = 0, last_ns = 0;  // the task: first to last activity
  // Plans sent: id -> when.
  std::map<std::string, std::int64_t> plan_sent;
  std::map<std::string, std::int64_t> segment_start;
  std::map<std::string, std::int64_t> motion_start;
  double planning_s = 0;
  int plans = 0, plans_failed = 0, segments = 0;
  std::string stop_reason;
  std::string first_failure;  // the first operator command that failed
  bool json = false;

  void Touch(std::int64_t t) {
    if (first_ns == 0 || t < first_ns) first_ns = t;
    last_ns = std::max(last_ns, t);
  }
};

void Say(const std::string& line) {
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  std::cout << line << std::endl;
}

bool WaitForText(const std::string& path, const std::string& text, std::chrono::seconds timeout,
                 jig::mission::Process& p) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline && !g_stop) {
    if (jig::mission::ReadText(path).find(text) != std::string::npos) return true;
    if (p.Poll()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// Handles one line of a client's --json output: progress for the user, and the
// timeline (fixturing by the operators, the link delay of their commands).
void OnClientLine(Run& run, OperatorLog& op, const std::string& line) {
  const std::int64_t now = jig::core::WallClockNs();
  const auto type = JsonField(line, "type");
  if (!type) {
    if (!line.empty()) Say("[" + op.name + "] " + line);
    return;
  }
  if (*type != "result") return;  // events: the mission shows the robot's and the planner's itself
  const std::string command = JsonField(line, "command").value_or("");
  const bool ok = JsonField(line, "ok").value_or("false") == "true";
  std::lock_guard<std::mutex> lock(run.mutex);
  const std::int64_t began = op.last_ns ? op.last_ns : now;
  op.last_ns = now;
  ++op.commands;
  if (command.rfind("fixture", 0) == 0) {
    run.timeline.Add(Activity::kFixturing, began, now);
    run.Touch(began);
    run.Touch(now);
  }
  if (!ok && run.first_failure.empty()) {
    run.first_failure = "operator " + op.name + ": " + command + " failed: " +
                        JsonField(line, "error").value_or("failed");
  }
  if (ok && (command == "plan" || command == "plan send")) {
    if (auto id = JsonField(line, "id")) run.plan_sent[*id] = now;
    run.Touch(now);
  }
  if (!ok) {
    op.last_error = JsonField(line, "error").value_or("failed");
    Say("[" + op.name + "] " + command + " failed: " + op.last_error);
    return;
  }
  if (command == "sleep" || command == "status" || command == "robot" || command == "queue") return;
  std::string text = JsonField(line, "message").value_or("");
  const auto nl = text.find('\n');
  if (nl != std::string::npos) text = text.substr(0, nl) + " ...";
  Say("[" + op.name + "] " + (text.empty() ? command : text));
}

void OnExecutorEvent(Run& run, const jig::dds::ExecutorEventView& e) {
  const std::int64_t t = e.stamp_ns;
  std::lock_guard<std::mutex> lock(run.mutex);
  run.Touch(t);
  const std::string& k = e.type;
  // The link: the executor measured how long each command took to reach it.
  if (k == "command") {
    const auto comma = e.detail.rfind(", ");
    const double ms = comma == std::string::npos ? 0 : std::atof(e.detail.c_str() + comma + 2);
    run.timeline.Add(Activity::kComms, t - static_cast<std::int64_t>(ms * 1e6), t);
  }
  if (k == "segment_started") run.segment_start[e.segment] = t;
  if (k == "segment_ended" || k == "stopped" || k == "aborted" || k == "segment_refused") {
    auto it = run.segment_start.find(e.segment);
    if (it != run.segment_start.end()) {
      run.timeline.Add(Activity::kTrajExec, it->second, t);
      run.segment_start.erase(it);
      if (k == "segment_ended") ++run.segments;
    }
    if (k != "segment_ended" && run.stop_reason.empty()) run.stop_reason = e.detail;
  }
  if (k == "motion_started" && !run.motion_start.count(e.detail)) run.motion_start[e.detail] = t;
  if (k == "motion_ended" || k == "stopped" || k == "mode_changed") {
    for (auto it = run.motion_start.begin(); it != run.motion_start.end();) {
      if (k != "motion_ended" || it->first == e.detail) {
        run.timeline.Add(it->first == "drive" ? Activity::kDriving : Activity::kTeleop, it->second, t);
        it = run.motion_start.erase(it);
      } else {
        ++it;
      }
    }
  }
  static const std::set<std::string> kShown = {"segment_started", "segment_ended", "segment_refused",
                                               "segment_adjusted", "stopped", "aborted", "estop",
                                               "motion_started", "motion_ended", "gripper"};
  if (kShown.count(k)) {
    Say("[robot t=" + Fixed(e.sim_time_s, 1) + "] " + k + (e.segment.empty() ? "" : " " + e.segment) +
        (e.detail.empty() ? "" : ": " + e.detail));
  }
}

void OnPlan(Run& run, const jig::plan::PlanResult& r) {
  const std::int64_t now = jig::core::WallClockNs();
  const std::int64_t planning_ns = static_cast<std::int64_t>(r.planning_time_s * 1e9);
  double motion = 0;
  for (const auto& s : r.segments) motion += s.duration();
  {
    std::lock_guard<std::mutex> lock(run.mutex);
    run.Touch(now);
    run.timeline.Add(Activity::kPlanning, now - planning_ns, now);
    auto sent = run.plan_sent.find(r.id);
    if (sent != run.plan_sent.end()) run.timeline.Add(Activity::kComms, sent->second, now - planning_ns);
    run.planning_s += r.planning_time_s;
    ++run.plans;
    if (!r.ok()) ++run.plans_failed;
  }
  Say("[planner] " + r.id + ": " + (r.ok() ? "success, " + std::to_string(r.segments.size()) + " segments, " +
                                                  Fixed(motion) + " s of motion"
                                            : std::string(jig::plan::StatusName(r.status)) + ": " + r.reason) +
      ", planned in " + Fixed(r.planning_time_s * 1000, 1) + " ms");
}

std::vector<jig::mission::ObjectTruth> Truth(const jig::dds::RobotStateView& s) {
  std::vector<jig::mission::ObjectTruth> out;
  for (const auto& o : s.objects) out.push_back({o.name, o.kind, o.pose, o.angles, o.trace});
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_arg = "valve", link = "local", keep;
  int operators = 3, domain = -1;
  double speed = 1, timeout_s = 900;
  bool json = false;
  std::vector<std::pair<std::string, jig::core::Pose>> overrides;
  std::optional<jig::mission::Scenario> scenario;
  std::optional<jig::mission::Playbook> playbook;
  std::optional<jig::world::Scene> scene;
  std::optional<jig::mission::Judge> judge;
  std::map<std::string, std::vector<std::string>> roles;
  const std::string config_dir = JIG_CONFIG_DIR;
  try {
    jig::core::ArgReader args(argc, argv);
    auto number = [](const std::string& name, const std::string& text, double lo, double hi) {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) {
        char range[64];
        std::snprintf(range, sizeof range, "[%g, %g]", lo, hi);
        throw std::invalid_argument(name + " must be a number in " + range + " (got '" + text + "')");
      }
      return v;
    };
    bool positional = false, speed_given = false;
    while (args.Next()) {
      const std::string& o = args.option();
      if (args.IsHelp()) {
        std::cout << kUsage;
        return 0;
      } else if (args.Is("--operators")) {
        const std::string v = args.Value();
        if (v != "2" && v != "3" && v != "4") throw std::invalid_argument("--operators must be 2, 3 or 4 (got '" + v + "')");
        operators = std::stoi(v);
      } else if (args.Is("--fast")) {
        if (speed_given) throw std::invalid_argument("--fast and --speed: give one of them");
        speed = 20;
        speed_given = true;
      } else if (args.Is("--speed")) {
        if (speed_given) throw std::invalid_argument("--fast and --speed: give one of them");
        speed = number("--speed", args.Value(), 0.1, 1000);
        speed_given = true;
      } else if (args.Is("--json")) {
        json = true;
      } else if (args.Is("--domain")) {
        domain = jig::dds::ParseDomain(args.Value());
      } else if (args.Is("--link")) {
        link = args.Value();
        if (link != "local" && link != "drc-good" && link != "drc-bad" && link != "teleprogramming") {
          throw std::invalid_argument("--link must be local, drc-good, drc-bad or teleprogramming (got '" + link + "')");
        }
      } else if (args.Is("--timeout")) {
        timeout_s = number("--timeout", args.Value(), 1, 86400);
      } else if (args.Is("--keep")) {
        keep = args.Value();
      } else if (args.Is("--model-error")) {
        overrides.push_back(jig::core::ParseNamedPose("--model-error", args.Value()));
      } else if (!o.empty() && o[0] != '-' && !positional) {
        scenario_arg = o;
        positional = true;
      } else {
        args.Unknown();
      }
    }
    std::string dir = scenario_arg;
    if (scenario_arg.find('/') == std::string::npos) dir = config_dir + "/scenarios/" + scenario_arg;
    if (!fs::is_regular_file(dir + "/scenario")) {
      std::string known;
      for (const auto& e : fs::directory_iterator(config_dir + "/scenarios")) {
        if (fs::is_regular_file(e.path() / "scenario")) known += (known.empty() ? "" : ", ") + e.path().filename().string();
      }
      throw std::invalid_argument("no scenario '" + scenario_arg + "' (known: " + known + ")");
    }
    scenario = jig::mission::Scenario::FromFile(dir + "/scenario", config_dir);
    for (const auto& [object, pose] : overrides) {
      bool replaced = false;
      for (auto& [name, error] : scenario->model_errors) {
        if (name == object) error = pose, replaced = true;
      }
      if (!replaced) scenario->model_errors.emplace_back(object, pose);
    }
    playbook = jig::mission::Playbook::FromFile(scenario->playbook_path);
    scene = jig::world::Scene::FromFile(scenario->scene_path);
    for (const auto& [object, pose] : scenario->model_errors) {
      if (!scene->Find(object)) {
        throw std::invalid_argument("model error: the scene " + scenario->scene_path + " has no object '" + object + "'");
      }
    }
    judge.emplace(*scenario, *scene);
    roles = jig::mission::AssignRoles(operators);
    if (domain < 0) domain = jig::dds::DomainFromEnv(-1);
    if (domain < 0) domain = 200 + static_cast<int>(std::random_device{}() % 30);
  } catch (const std::exception& e) {
    std::cerr << "jig-mission: " << e.what() << "\n\n" << kUsage;
    return 2;
  }
  struct sigaction sa {};
  sa.sa_handler = [](int sig) {
    g_signal = sig;
    g_stop = true;
  };
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  const std::string bin = jig::core::ExecutableDir();
  std::string work = keep;
  bool remove_work = false;
  if (work.empty()) {
    char tmpl[] = "/tmp/jig-mission.XXXXXX";
    if (!mkdtemp(tmpl)) {
      std::cerr << "jig-mission: cannot make a temporary directory\n";
      return 1;
    }
    work = tmpl;
    remove_work = true;
  } else {
    fs::create_directories(work);
  }

  Run run;
  run.json = json;
  std::vector<std::unique_ptr<jig::mission::Process>> services;
  std::vector<std::unique_ptr<jig::mission::Process>> clients;
  std::vector<std::unique_ptr<OperatorLog>> ops;
  int exit_code = 0;
  std::string failure;
  const std::string d = std::to_string(domain);
  Say("== jig mission '" + scenario->name + "': " + scenario->description + " ==");
  Say("   " + std::to_string(operators) + " operators, simulation at " + Fixed(speed, speed < 10 ? 1 : 0) +
      "x real time, DDS domain " + d + ", logs in " + work);
  try {
    std::vector<std::string> executor_args = {bin + "/jig-executor", "--domain", d, "--scene", scenario->scene_path,
                                              "--speed", Fixed(speed, 3), "--base", scenario->base.ToString(),
                                              "--link", link};
    for (const auto& [object, error] : scenario->model_errors) {
      executor_args.push_back("--model-error");
      executor_args.push_back(object + "=" + error.ToString());
      const auto rpy = error.Rpy();
      Say("   model error: the true " + object + " is off by " + Fixed(error.position.norm() * 100, 1) + " cm / " +
          Fixed(std::acos(std::clamp(std::abs(error.orientation.w()), 0.0, 1.0)) * 2 * 180 / M_PI, 1) + " deg");
      (void)rpy;
    }
    services.push_back(std::make_unique<jig::mission::Process>(
        "world", std::vector<std::string>{bin + "/jig-world", "--domain", d, "--scene", scenario->scene_path, "--no-watch"},
        work + "/world.log"));
    services.push_back(std::make_unique<jig::mission::Process>(
        "planner", std::vector<std::string>{bin + "/jig-planner", "--domain", d}, work + "/planner.log"));
    services.push_back(std::make_unique<jig::mission::Process>("executor", executor_args, work + "/executor.log"));

    jig::dds::Participant participant(jig::dds::ParticipantOptions::FromEnv(domain, "jig-mission"));
    jig::dds::PlanClient plans(participant, [&run](const jig::plan::PlanResult& r) { OnPlan(run, r); });
    jig::dds::ExecutorClient executor(participant, "mission",
                                      [&run](const jig::dds::ExecutorEventView& e) { OnExecutorEvent(run, e); });

    if (!WaitForText(work + "/executor.log", "ready", std::chrono::seconds(30), *services[2])) {
      throw std::runtime_error("jig-executor did not start:\n" + jig::mission::ReadText(work + "/executor.log"));
    }
    // The operators start once the planner has the world and the robot's
    // state: a plan made before would start from a guess.
    if (!WaitForText(work + "/planner.log", "robot state from the executor", std::chrono::seconds(30), *services[1]) ||
        !WaitForText(work + "/planner.log", "world '", std::chrono::seconds(30), *services[1])) {
      throw std::runtime_error("jig-planner did not get the world:\n" + jig::mission::ReadText(work + "/planner.log") +
                               jig::mission::ReadText(work + "/world.log"));
    }
    Say("[mission] world, planner and robot are up; the operators start");
    for (const auto& [name, role_list] : roles) {
      const std::string script = work + "/" + name + ".jig";
      std::ofstream(script) << playbook->ScriptFor(role_list);
      std::string joined;
      for (const auto& r : role_list) joined += (joined.empty() ? "" : "+") + r;
      Say("   " + name + " plays " + joined);
      ops.push_back(std::make_unique<OperatorLog>());
      ops.back()->name = name;
      ops.back()->roles = role_list;
      OperatorLog* op = ops.back().get();
      clients.push_back(std::make_unique<jig::mission::Process>(
          name,
          std::vector<std::string>{bin + "/jig", "--operator", name, "--domain", d, "--json", "--stop-on-error",
                                   "--script", script},
          work + "/" + name + ".log", [&run, op](const std::string& line) { OnClientLine(run, *op, line); }));
    }

    // Until every operator is done, one fails, or the user stops it.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000));
    std::size_t done = 0;
    std::set<std::string> finished;
    while (done < clients.size() && failure.empty()) {
      if (g_stop) {
        failure = std::string("interrupted (") + (g_signal == SIGTERM ? "SIGTERM" : "SIGINT") + ")";
        break;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        failure = "timed out after " + Fixed(timeout_s, 0) + " s";
        break;
      }
      for (std::size_t i = 0; i < clients.size(); ++i) {
        if (finished.count(clients[i]->name())) continue;
        if (auto st = clients[i]->Poll()) {
          finished.insert(clients[i]->name());
          ++done;
          if (*st != 0) {
            std::lock_guard<std::mutex> lock(run.mutex);
            failure = "operator " + clients[i]->name() + " stopped: " +
                      (ops[i]->last_error.empty() ? "exit status " + std::to_string(*st) : ops[i]->last_error);
          }
        }
      }
      {
        std::lock_guard<std::mutex> lock(run.mutex);
        if (!run.first_failure.empty()) failure = run.first_failure;
      }
      for (auto& s : services) {
        if (auto st = s->Poll(); st && failure.empty()) {
          failure = "jig-" + s->name() + " exited (status " + std::to_string(*st) + "): " +
                    jig::mission::ReadText(s->log());
        }
      }
      // The at=max rules need the truth as it goes.
      const auto state = executor.state();
      if (state.valid) judge->Observe(Truth(state));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // Stop every operator at once (one still running would go on moving the
    // robot), and a robot left mid-segment by a stop.
    for (auto& c : clients) c->Terminate();
    if (!failure.empty()) executor.Send("abort");
    for (auto& c : clients) c->Stop(1000);

    // The final truth: a robot state published after the last activity.
    const std::int64_t end_ns = [&] {
      std::lock_guard<std::mutex> lock(run.mutex);
      return run.last_ns;
    }();
    jig::dds::RobotStateView final_state;
    const auto wait_until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    const double sim_now = executor.state().sim_time_s;
    while (std::chrono::steady_clock::now() < wait_until) {
      final_state = executor.state();
      bool traces_complete = true;
      for (const auto& o : final_state.objects) traces_complete = traces_complete && o.trace.size() == o.trace_count;
      if (final_state.valid && final_state.sim_time_s > sim_now && traces_complete) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (final_state.valid) judge->Observe(Truth(final_state));
    if (!final_state.valid) Say("[mission] no robot state came from the simulator: nothing to judge against");
    const jig::mission::ScoreSheet sheet = judge->Score(final_state.valid ? Truth(final_state)
                                                                          : std::vector<jig::mission::ObjectTruth>{});
    jig::mission::Breakdown breakdown;
    double planning_s = 0, waiting_s = 0;
    int plan_count = 0, segment_count = 0;
    std::string stop_reason;
    {
      std::lock_guard<std::mutex> lock(run.mutex);
      breakdown = run.timeline.Summarize(run.first_ns, end_ns);
      planning_s = run.planning_s;
      plan_count = run.plans;
      segment_count = run.segments;
      stop_reason = run.stop_reason;
      waiting_s = breakdown.seconds[static_cast<int>(Activity::kPlanning)] +
                  breakdown.seconds[static_cast<int>(Activity::kComms)];
    }
    const double task_s = breakdown.task_s;
    const double planning_share = task_s > 0 ? planning_s / task_s : 0;
    const bool stopped = !failure.empty();
    const std::string executor_status = executor.status().last_stop_reason;
    if (stopped && stop_reason.empty()) stop_reason = executor_status;

    Say("");
    Say("== result: " + scenario->name + (stopped ? " (stopped)" : "") + " ==");
    if (stopped) {
      Say("the task stopped: " + failure);
      if (!stop_reason.empty()) Say("the executor's reason: " + stop_reason);
    }
    for (const auto& s : sheet.subtasks) {
      Say("  " + std::to_string(s.points) + "/" + std::to_string(s.max_points) + "  " + s.label + ": " + s.detail);
    }
    Say("score " + std::to_string(sheet.points) + " of " + std::to_string(sheet.max_points) + " points in " +
        Fixed(task_s) + " s of wall-clock time at " + Fixed(speed, speed < 10 ? 1 : 0) + "x real time (" +
        std::to_string(plan_count) + (plan_count == 1 ? " plan, " : " plans, ") + std::to_string(segment_count) +
        (segment_count == 1 ? " segment" : " segments") + " executed)");
    Say("time on the critical path (the paper's Fig. 12):");
    for (int a = 0; a < jig::mission::kActivities; ++a) {
      const auto act = static_cast<Activity>(a);
      char row[128];
      std::snprintf(row, sizeof row, "  %-10s %8.2f s  %5.1f%%", jig::mission::ActivityName(act), breakdown.seconds[a],
                    100 * breakdown.share(act));
      Say(row);
    }
    Say("planning took " + Fixed(planning_s * 1000, 0) + " ms in all: " + Fixed(100 * planning_share, 2) +
        "% of the task (CHIMP at the DRC Trials: 7.5% to 23.7%)");
    if (speed > 1.5) {
      Say("(at " + Fixed(speed, 0) + "x the robot's motion shrinks and planning does not: compare shares at real "
          "time, as `scripts/bench tasks` measures them)");
    }
    if (json) {
      JsonObject shares;
      for (int a = 0; a < jig::mission::kActivities; ++a) {
        shares.Add(jig::mission::ActivityName(static_cast<Activity>(a)), breakdown.seconds[a]);
      }
      std::vector<JsonObject> subtasks;
      for (const auto& s : sheet.subtasks) {
        subtasks.push_back(JsonObject().Add("label", s.label).Add("points", s.points).Add("max_points", s.max_points)
                               .Add("detail", s.detail));
      }
      JsonObject summary;
      summary.Add("scenario", scenario->name).Add("points", sheet.points).Add("max_points", sheet.max_points)
          .Add("task_s", task_s).Add("planning_share", planning_share).Add("planning_s", planning_s)
          .Add("waiting_share", task_s > 0 ? waiting_s / task_s : 0).Add("operators", operators).Add("speed", speed)
          .Add("plans", plan_count).Add("segments", segment_count)
          .Add("stopped", stopped).Add("stop", failure).Add("stop_reason", stop_reason).Add("seconds", shares)
          .Add("subtasks", subtasks);
      std::cout << summary.str() << std::endl;
    }
    exit_code = (!stopped && sheet.points == sheet.max_points) ? 0 : 1;
    if (g_stop) exit_code = g_signal == SIGTERM ? 143 : 130;
    if (exit_code != 0 && remove_work) {
      remove_work = false;
      Say("the logs of every process are kept in " + work);
    }
  } catch (const std::exception& e) {
    std::cerr << "jig-mission: " << e.what() << "\n";
    exit_code = 1;
  }
  clients.clear();
  for (auto it = services.rbegin(); it != services.rend(); ++it) (*it)->Stop();
  services.clear();
  if (remove_work) {
    std::error_code ec;
    fs::remove_all(work, ec);
  }
  return exit_code;
}
