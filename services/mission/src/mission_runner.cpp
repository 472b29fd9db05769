#include "mission_runner.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/clock.h>
#include <jig/core/text.h>
#include <jig/dds/executor_channel.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/link_stats_channel.h>
#include <jig/dds/participant.h>
#include <jig/dds/plan_channel.h>
#include <jig/dds/truth_channel.h>
#include <jig/dds/world_map_channel.h>
#include <jig/link/harness.h>
#include <jig/mission/judge.h>
#include <jig/mission/report.h>
#include <jig/mission/task_record.h>
#include <sched.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "processes.h"

namespace jig::mission {
namespace {

namespace fs = std::filesystem;
using core::FormatFixed;
using Clock = std::chrono::steady_clock;

void Say(const std::string& line) {
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  std::cout << line << std::endl;
}

void SayIfAny(const std::string& line) {
  if (!line.empty()) Say(line);
}

RobotEvent ToRobotEvent(const dds::ExecutorEventView& e) {
  return {e.stamp_ns, e.sim_time_s, e.type, e.segment, e.detail, e.delay_ms};
}

std::vector<ObjectTruth> Truth(const dds::TaskTruthView& s) {
  std::vector<ObjectTruth> out;
  for (const auto& o : s.objects) out.push_back({o.name, o.kind, o.pose, o.angles, o.trace});
  return out;
}

// Until `ready` holds; false if `process` exits, a stop is asked for or `timeout` passes first.
bool WaitUntil(const std::function<bool()>& ready, std::chrono::seconds timeout, Process& process) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline && !StopSignal()) {
    if (ready()) return true;
    if (process.Poll()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// The logs' directory: `keep`, or a temporary one removed at the end unless kept.
class WorkDir {
 public:
  explicit WorkDir(const std::string& keep) : path_(keep) {
    if (!path_.empty()) {
      fs::create_directories(path_);
      return;
    }
    char tmpl[] = "/tmp/jig-mission.XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error("cannot make a temporary directory");
    path_ = tmpl;
    remove_ = true;
  }
  ~WorkDir() {
    std::error_code ec;
    if (remove_) fs::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }
  /** True the first time, when the directory would have been removed. */
  bool Keep() { return std::exchange(remove_, false); }

 private:
  std::string path_;
  bool remove_ = false;
};

class Runner {
 public:
  Runner(const MissionSetup& setup, const RunOptions& options)
      : setup_(setup),
        options_(options),
        judge_(setup.scenario, setup.scene),
        bin_(core::ExecutableDir()),
        work_(options.keep) {}

  int Run() {
    const Scenario& scenario = setup_.scenario;
    Say("== jig mission '" + scenario.name + "': " + scenario.description + " ==");
    Say(fmt::format("   {}, simulation at {}x real time, DDS domain {}, logs in {}",
                    people() ? std::string("people are the operators")
                             : std::to_string(options_.operators) + " operators",
                    SpeedText(options_.speed), options_.domain, work_.path()));
    if (!options_.recording.empty()) Say("   recording the run to " + options_.recording);
    int exit_code = 1;
    int home_ns = -1;
    try {
      if (link::FindLinkProfile(options_.link).shaped()) home_ns = JoinRobotSide();
      exit_code = RunTask();
    } catch (const std::exception& e) {
      std::cerr << "jig-mission: " << e.what() << "\n";
      exit_code = 1;
    }
    clients_.clear();
    StopServices();
    if (home_ns >= 0) {
      // Back home before the link goes, so that its namespaces go with it.
      if (setns(home_ns, CLONE_NEWNET) != 0) std::cerr << "jig-mission: cannot leave the link\n";
      close(home_ns);
    }
    link_.reset();
    return exit_code;
  }

 private:
  // The run's timeline picture beside its recording; "" (and why, for people) if none came.
  std::string DrawTimeline(const std::string& recording) {
    const std::string png = fs::path(recording).replace_extension(".png").string();
    if (fs::exists(png)) {
      Say("[mission] no timeline drawn: " + png + " exists");
      return "";
    }
    const std::string log = work_.path() + "/timeline.log";
    core::Subprocess draw({bin_ + "/jig-timeline", recording, "--out", png, "--scenario",
                           options_.scenario, "--title",
                           setup_.scenario.name + ", " + std::to_string(options_.operators) +
                               " operators at " + SpeedText(options_.speed) + "x"},
                          log);
    const auto status = draw.Wait(std::chrono::seconds(120));
    if (status != 0) {
      Say("[mission] jig-timeline failed: " + ReadText(log));
      return "";
    }
    return png;
  }

  // In reverse order: the recorder, started first, hears the others stop.
  void StopServices() {
    for (auto it = services_.rbegin(); it != services_.rend(); ++it) (*it)->Stop();
    services_.clear();
  }

  // The recorder first, so that it hears every sample of the run; it is ready
  // when it reads the volatile topics the mission writes (plan requests,
  // executor commands). Those readers are counted apart from the planner's and
  // the executor's, which are waited for afterwards.
  void StartRecorder(dds::ExecutorClient& executor, dds::PlanClient& plans) {
    if (options_.recording.empty()) return;
    recorder_ = Start("recorder", {bin_ + "/jig-recorder", "--domain",
                                   std::to_string(options_.domain), "--out", options_.recording});
    const auto recorder_up = [&] {
      return executor.MatchedExecutors() > 0 && plans.MatchedPlanners() > 0;
    };
    if (!WaitUntil(recorder_up, std::chrono::seconds(30), *recorder_)) {
      throw std::runtime_error("jig-recorder did not start:\n" + ReadText(recorder_->log()));
    }
    recorder_readers_ = 1;
  }

  void StartServices() {
    const Scenario& scenario = setup_.scenario;
    const std::string d = std::to_string(options_.domain);
    std::vector<std::string> executor_args = {bin_ + "/jig-executor",
                                              "--domain",
                                              d,
                                              "--scene",
                                              scenario.scene_path,
                                              "--speed",
                                              FormatFixed(options_.speed, 3),
                                              "--base",
                                              scenario.base.ToString(),
                                              "--link",
                                              options_.link};
    for (const auto& [object, error] : scenario.model_errors) {
      executor_args.push_back("--model-error");
      executor_args.push_back(object + "=" + error.ToString());
      const double angle = std::acos(std::clamp(std::abs(error.orientation.w()), 0.0, 1.0)) * 2;
      Say("   model error: the true " + object + " is off by " +
          FormatFixed(error.position.norm() * 100, 1) + " cm / " +
          FormatFixed(angle * 180 / M_PI, 1) + " deg");
    }
    if (faults()) {
      // What a restarted executor starts from.
      executor_args.push_back("--state");
      executor_args.push_back(work_.path() + "/executor.state");
    }
    if (people() || faults()) {
      store_ = Start("store", {bin_ + "/jig-store", "--domain", d, "--db",
                               work_.path() + "/fixtures.db", "--quiet"});
    }
    world_ = Start("world", {bin_ + "/jig-world", "--domain", d, "--scene", scenario.scene_path,
                             "--no-watch"});
    // Plans outlive a planner's crash: an executor that restarts later still finds them,
    // and a planner started again after a crash answers the requests still open.
    std::vector<std::string> planner_args = {bin_ + "/jig-planner", "--domain", d, "--state",
                                             work_.path() + "/planner.state"};
    planner_ = Start("planner", planner_args);
    executor_ = Start("executor", executor_args);
  }

  // A shaped link: the robot's services and the mission (which judges the simulator's
  // truth) in the robot's namespace, the operators in theirs, every packet between them
  // shaped. Returns this thread's own namespace, to come back to.
  int JoinRobotSide() {
    link::HarnessOptions options;
    options.profile = link::FindLinkProfile(options_.link);
    if (options_.link_period_s > 0) options.profile.period_s = options_.link_period_s;
    options.on_change = [](const link::LinkState& s) {
      Say("[link] the link is now " + link::DescribeState(s));
    };
    if (options_.gateway) {
      options.bridge = bin_ + "/jig-bridge";
      options.domain = options_.domain;
      options.bridge_log_dir = work_.path();
    }
    link_ = std::make_unique<link::LinkHarness>(options);
    Say(fmt::format("   link {}: {} ({}), robot side {}, operators {}{}", options_.link,
                    link::DescribeState(link_->state()), link::ShaperName(link_->shaper()),
                    link_->ns(link::Side::kRobot), link_->ns(link::Side::kOperator),
                    options_.gateway ? ", one jig-bridge per side" : ""));
    // The mission's participant is made by this thread, and Fast DDS' threads inherit
    // its namespace; the environment sizes it as the robot side's.
    for (const auto& [key, value] : link_->Environment(link::Side::kRobot)) {
      setenv(key.c_str(), value.c_str(), 1);
    }
    const int home = open("/proc/self/ns/net", O_RDONLY | O_CLOEXEC);
    const int robot =
        open(("/run/netns/" + link_->ns(link::Side::kRobot)).c_str(), O_RDONLY | O_CLOEXEC);
    const bool joined = home >= 0 && robot >= 0 && setns(robot, CLONE_NEWNET) == 0;
    if (robot >= 0) close(robot);
    if (!joined) {
      if (home >= 0) close(home);
      throw std::runtime_error("cannot enter the robot side's namespace " +
                               link_->ns(link::Side::kRobot));
    }
    return home;
  }

  // argv run on `side` of the link (as it is without one), with that side's environment.
  std::unique_ptr<Process> Launch(link::Side side, const std::string& name,
                                  const std::vector<std::string>& argv,
                                  std::function<void(const std::string&)> on_line = {}) {
    const std::string log = work_.path() + "/" + name + ".log";
    if (!link_) return std::make_unique<Process>(name, argv, log, std::move(on_line));
    return std::make_unique<Process>(name, link_->Command(side, argv), log, std::move(on_line),
                                     link_->Environment(side));
  }

  Process* Start(const std::string& name, const std::vector<std::string>& argv) {
    argv_[name] = argv;
    services_.push_back(Launch(link::Side::kRobot, name, argv));
    return services_.back().get();
  }

  bool faults() const { return !options_.faults.empty(); }

  // A planner that died by a signal (Debian's Fast DDS 2.9 aborts now and then on an
  // assertion in its participant discovery) is started again, as an operator would: it
  // keeps its answers on file, and answers the requests still open. Says so; true when it
  // was started again. Any other service that ends, or a planner ending a fourth time,
  // ends the task.
  bool Restarted(std::unique_ptr<Process>& service, int status) {
    if (service->name() != "planner" || status <= 128 || planner_restarts_ >= 3) return false;
    ++planner_restarts_;
    Say("[mission] jig-planner died (status " + std::to_string(status) +
        "); starting it again, its answers kept in " + work_.path() + "/planner.state");
    std::ofstream(service->log(), std::ios::app)
        << "[mission] started again after status " << status << "\n";
    service = Launch(link::Side::kRobot, "planner", argv_.at("planner"));
    planner_ = service.get();
    return true;
  }

  // The service `name` killed (SIGKILL) and started again with the same arguments, its
  // output appended to the same log.
  void Crash(const std::string& name) {
    for (auto& s : services_) {
      if (s->name() != name) continue;
      s->Kill();
      s = Launch(link::Side::kRobot, name, argv_.at(name));
      Process* p = s.get();
      if (name == "world") world_ = p;
      if (name == "planner") planner_ = p;
      if (name == "executor") executor_ = p;
      if (name == "store") store_ = p;
      return;
    }
    throw std::runtime_error("no service '" + name + "' to crash");
  }

  // eve, an extra operator with a fixture of her own that she edits without pause until
  // she is killed; started again, she goes on from the version she finds.
  void StartEve(bool again) {
    const std::string script = work_.path() + "/eve" + (again ? "-2" : "") + ".jig";
    std::ofstream out(script);
    if (!again) out << "fixture create GraspCylinder EveMark radius=0.05 length=0.3\n";
    if (again) out << "wait fixture EveMark timeout=30\n";
    for (int k = 0; k < 100000; ++k) {
      out << "fixture set EveMark radius=0.0" << (k % 9 + 1) << "\nsleep 0.02\n";
    }
    out.close();
    eve_ = Launch(
        link::Side::kOperator, again ? "eve-2" : "eve",
        std::vector<std::string>{bin_ + "/jig", "--operator", "eve", "--domain",
                                 std::to_string(options_.domain), "--json", "--script", script});
  }

  struct Fault {
    std::string kind;
    double at_s = 0;     // drawn
    double done_s = -1;  // when it happened (an executor crash may wait for a still robot)
  };

  void DrawFaults() {
    std::mt19937 random(options_.fault_seed);
    std::uniform_real_distribution<double> moment(2.0, std::max(2.5, options_.fault_window_s));
    for (const auto& kind : options_.faults) faults_.push_back({kind, moment(random)});
    std::sort(faults_.begin(), faults_.end(),
              [](const Fault& a, const Fault& b) { return a.at_s < b.at_s; });
    for (const auto& f : faults_) {
      Say(fmt::format("[fault] jig-{} is to be killed at {:.1f} s",
                      f.kind == "operator" ? "client eve" : f.kind, f.at_s));
    }
  }

  // The faults that are due, each once.
  void InjectFaults(const dds::ExecutorClient& executor) {
    const double now = std::chrono::duration<double>(Clock::now() - faults_start_).count();
    for (auto& f : faults_) {
      if (f.done_s >= 0 || now < f.at_s) continue;
      if (f.kind == "executor") {
        const auto status = executor.status();
        const bool still = status.valid && status.state == "idle" &&
                           status.current_segment.empty() && status.queue.empty() && !moving_;
        if (!still) continue;
      }
      if (f.kind == "operator") {
        if (eve_) eve_->Kill();
        StartEve(true);
      } else {
        Crash(f.kind);
      }
      f.done_s = now;
      Say(fmt::format("[fault] killed {} (SIGKILL) at {:.1f} s and started it again",
                      f.kind == "operator" ? "the client of eve" : "jig-" + f.kind, now));
    }
  }

  // Fixtures the mission saw (live, with their revision) that a participant joining now
  // does not get the same: what the crashes lost.
  int LostFixtures(std::unique_ptr<dds::FixtureSession> witness) {
    std::map<std::string, std::uint64_t> seen;
    for (const auto& f : witness->Live()) seen[f.name] = f.stamp.revision;
    // Gone before the check, so that it serves nothing to the late joiner.
    witness.reset();
    dds::Participant late(dds::ParticipantOptions::FromEnv(options_.domain, "jig-mission-check"));
    dds::FixtureSession joined(late, {"mission-check", dds::NewSessionId()},
                               [](const dds::SessionEvent&) {});
    std::map<std::string, std::uint64_t> got;
    const auto until = Clock::now() + std::chrono::seconds(15);
    while (Clock::now() < until) {
      got.clear();
      for (const auto& f : joined.Live()) got[f.name] = f.stamp.revision;
      if (got == seen) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    int lost = 0;
    for (const auto& [name, revision] : seen) {
      const auto it = got.find(name);
      if (it == got.end() || it->second != revision) {
        ++lost;
        Say("[fault] lost: " + name + " r" + std::to_string(revision) +
            (it == got.end() ? " (missing)" : " (r" + std::to_string(it->second) + ")"));
      }
    }
    return lost;
  }

  // Readiness as the topics show it: the executor matched on commands and
  // publishing its status and the robot's state; a planner matched on plan
  // requests. The planner gets the world map and the robot's state from the
  // same (durable) topics; it waits for the first state before its first plan.
  void WaitForServices(dds::ExecutorClient& executor, dds::PlanClient& plans,
                       const dds::TruthSubscriber& truth,
                       const std::atomic<bool>& world_published) {
    // The world map is durable: the planner and the mission both get it once
    // jig-world has published it.
    if (!WaitUntil([&] { return world_published.load(); }, std::chrono::seconds(30), *world_)) {
      throw std::runtime_error("jig-world published no world map:\n" + ReadText(world_->log()));
    }
    const auto executor_up = [&] {
      return executor.MatchedExecutors() > recorder_readers_ && executor.status().valid &&
             executor.state().valid && truth.truth().valid;
    };
    if (!WaitUntil(executor_up, std::chrono::seconds(30), *executor_)) {
      throw std::runtime_error("jig-executor did not start:\n" + ReadText(executor_->log()));
    }
    const auto planner_up = [&] { return plans.MatchedPlanners() > recorder_readers_; };
    if (!WaitUntil(planner_up, std::chrono::seconds(30), *planner_)) {
      throw std::runtime_error("jig-planner did not start:\n" + ReadText(planner_->log()) +
                               ReadText(world_->log()));
    }
  }

  bool people() const { return options_.operators == 0; }

  // jig-store reads the fixtures (beside the recorder) before anyone joins, so
  // that no fixture is lost when its author leaves.
  void WaitForStore(dds::Participant& participant) {
    if (!people() && !faults()) return;
    dds::FixtureSession session(participant, {"mission", dds::NewSessionId()},
                                [](const dds::SessionEvent&) {});
    const auto store_up = [&] { return session.MatchedReaders() > recorder_readers_; };
    if (!WaitUntil(store_up, std::chrono::seconds(30), *store_)) {
      throw std::runtime_error("jig-store did not start:\n" + ReadText(store_->log()));
    }
  }

  void TellPeopleHowToJoin() {
    const std::string d = std::to_string(options_.domain);
    Say("[mission] the robot side is up: world, planner, robot (" + setup_.scenario.name +
        "), store" + (options_.recording.empty() ? "" : ", recorder") + ".");
    Say("[mission] each person joins in a terminal of their own, with a name of their own:");
    for (const char* name : {"ana", "ben"}) {
      Say(std::string("    ") + bin_ + "/jig --operator " + name + " --domain " + d);
    }
    Say("[mission] type 'help' there for the commands. The run ends when the task has full "
        "points, or with Ctrl-C here; then the score is printed.");
  }

  // Until the truth earns full points, the time is up, a service exits or the
  // user stops it; "" when the task was done.
  std::string FollowPeople(const dds::TruthSubscriber& truth) {
    const auto deadline =
        Clock::now() + std::chrono::milliseconds(static_cast<long long>(options_.timeout_s * 1000));
    auto next_score = Clock::now();
    int points = 0;
    while (true) {
      if (const int sig = StopSignal()) {
        return std::string("interrupted (") + (sig == SIGTERM ? "SIGTERM" : "SIGINT") + ")";
      }
      if (Clock::now() > deadline)
        return "timed out after " + FormatFixed(options_.timeout_s, 0) + " s";
      for (auto& s : services_) {
        if (auto st = s->Poll(); st && !Restarted(s, *st)) {
          return "jig-" + s->name() + " exited (status " + std::to_string(*st) +
                 "): " + ReadText(s->log());
        }
      }
      const auto now = truth.truth();
      if (TimeIsUp(now)) return TimeLimitText();
      if (now.valid) {
        judge_.Observe(Truth(now));
        if (Clock::now() >= next_score) {
          next_score = Clock::now() + std::chrono::milliseconds(500);
          const ScoreSheet sheet = judge_.Score(Truth(now));
          if (sheet.points > points) {
            points = sheet.points;
            Say(fmt::format("[mission] {} of {} points", points, sheet.max_points));
          }
          if (sheet.max_points > 0 && sheet.points == sheet.max_points) return "";
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  void StartOperators() {
    const std::string d = std::to_string(options_.domain);
    for (const auto& [name, roles] : AssignRoles(options_.operators)) {
      const std::string script = work_.path() + "/" + name + ".jig";
      std::ofstream(script) << setup_.playbook.ScriptFor(roles);
      Say("   " + name + " plays " + core::Join(roles, "+"));
      const std::string op = name;
      clients_.push_back(
          Launch(link::Side::kOperator, name,
                 std::vector<std::string>{bin_ + "/jig", "--operator", name, "--domain", d,
                                          "--json", "--stop-on-error", "--script", script},
                 [this, op](const std::string& text) {
                   const ClientLine line = ClientLine::Parse(text);
                   record_.OnClientResult(op, line, core::WallClockNs());
                   SayIfAny(DescribeClientLine(op, line));
                 }));
    }
  }

  // The Trials' limit on the task's time, counted in simulated seconds from the
  // first truth seen once the operators start (at any --speed).
  bool TimeIsUp(const dds::TaskTruthView& now) {
    if (!now.valid) return false;
    if (!task_start_sim_s_) task_start_sim_s_ = now.sim_time_s;
    if (now.sim_time_s - *task_start_sim_s_ < options_.time_limit_s) return false;
    time_limit_reached_ = true;
    return true;
  }
  std::string TimeLimitText() const {
    return "the task's time limit (" + FormatFixed(options_.time_limit_s / 60, 0) +
           " min of task time) is up";
  }

  // Until every operator is done, one fails, a service exits, the time is up or
  // the user stops it; "" when all finished well.
  std::string Follow(const dds::TruthSubscriber& truth, const dds::ExecutorClient& executor) {
    const auto deadline =
        Clock::now() + std::chrono::milliseconds(static_cast<long long>(options_.timeout_s * 1000));
    std::set<std::string> finished;
    std::string failure;
    while (finished.size() < clients_.size() && failure.empty()) {
      if (faults()) InjectFaults(executor);
      if (const int sig = StopSignal()) {
        return std::string("interrupted (") + (sig == SIGTERM ? "SIGTERM" : "SIGINT") + ")";
      }
      if (Clock::now() > deadline)
        return "timed out after " + FormatFixed(options_.timeout_s, 0) + " s";
      for (auto& client : clients_) {
        if (finished.count(client->name())) continue;
        if (auto st = client->Poll()) {
          finished.insert(client->name());
          if (*st != 0) {
            const std::string error = record_.LastError(client->name());
            failure = "operator " + client->name() +
                      " stopped: " + (error.empty() ? "exit status " + std::to_string(*st) : error);
          }
        }
      }
      if (const std::string first = record_.FirstFailure(); !first.empty()) failure = first;
      for (auto& s : services_) {
        if (auto st = s->Poll(); st && failure.empty() && !Restarted(s, *st)) {
          failure = "jig-" + s->name() + " exited (status " + std::to_string(*st) +
                    "): " + ReadText(s->log());
        }
      }
      // The at=max rules need the truth as it goes.
      const auto now = truth.truth();
      if (now.valid) judge_.Observe(Truth(now));
      if (TimeIsUp(now)) return TimeLimitText();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return failure;
  }

  // The truth published after the last activity, with every cut trace whole.
  dds::TaskTruthView FinalTruth(const dds::TruthSubscriber& truth) {
    dds::TaskTruthView state;
    const auto wait_until = Clock::now() + std::chrono::seconds(5);
    const double sim_now = truth.truth().sim_time_s;
    while (Clock::now() < wait_until) {
      state = truth.truth();
      if (state.valid && state.sim_time_s > sim_now && state.TracesComplete()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return state;
  }

  // The executor's figures (bytes it received and sent, its round trip to the operators),
  // the operators' round trip when the executor has none yet.
  static LinkSummary LinkFigures(const dds::LinkStatsChannel& channel) {
    LinkSummary summary;
    double operators_rtt_s = -1;
    for (const auto& [node, s] : channel.peers()) {
      if (node == "jig-executor") {
        summary.measured = true;
        summary.source = node;
        summary.rx_bytes = s.rx_bytes;
        summary.tx_bytes = s.tx_bytes;
        if (s.rtt_s >= 0) summary.rtt_ms = s.rtt_s * 1000;
      } else if (node.rfind("jig:", 0) == 0) {
        operators_rtt_s = std::max(operators_rtt_s, s.rtt_s);
      }
    }
    if (summary.rtt_ms < 0 && operators_rtt_s >= 0) summary.rtt_ms = operators_rtt_s * 1000;
    return summary;
  }

  int RunTask() {
    dds::Participant participant(dds::ParticipantOptions::FromEnv(options_.domain, "jig-mission"));
    dds::PlanClient plans(participant, [this](const plan::PlanResult& r) {
      record_.OnPlan(r, core::WallClockNs());
      Say(DescribePlan(r));
    });
    dds::ExecutorClient executor(participant, "mission", [this](const dds::ExecutorEventView& e) {
      if (e.type == "motion_started") moving_ = true;
      if (e.type == "motion_ended" || e.type == "stopped" || e.type == "mode_changed" ||
          e.type == "estop") {
        moving_ = false;
      }
      if (e.type == "segment_started") {
        std::lock_guard<std::mutex> lock(starts_mutex_);
        ++starts_[e.segment];
      }
      const RobotEvent event = ToRobotEvent(e);
      record_.OnRobotEvent(event);
      SayIfAny(DescribeRobotEvent(event));
    });
    // The link as its ends measure it, for the summary: only listening.
    dds::LinkStatsChannel link_stats(participant, "jig-mission", {0, /*publish=*/false});
    // The judge's own channel: the operators' processes have no truth.
    dds::TruthSubscriber truth(participant);
    std::atomic<bool> world_published{false};
    dds::WorldMapSubscriber world_map(
        participant, [&world_published](world::WorldMap) { world_published = true; });
    // With faults, the mission's own copy of every fixture: what no crash may lose.
    auto witness = std::make_unique<dds::FixtureSession>(
        participant, core::Author{"mission", dds::NewSessionId()}, [](const dds::SessionEvent&) {});
    StartRecorder(executor, plans);
    StartServices();
    WaitForServices(executor, plans, truth, world_published);
    WaitForStore(participant);
    std::string failure;
    if (people()) {
      TellPeopleHowToJoin();
      record_.OnTaskStart(core::WallClockNs());
      failure = FollowPeople(truth);
    } else {
      Say("[mission] world, planner and robot are up; the operators start");
      if (faults()) {
        DrawFaults();
        if (std::count(options_.faults.begin(), options_.faults.end(), "operator")) {
          StartEve(false);
        }
      }
      faults_start_ = Clock::now();
      StartOperators();
      failure = Follow(truth, executor);
    }

    // Stop every operator at once (one still running would go on moving the
    // robot), and a robot left mid-segment by a stop.
    for (auto& c : clients_) c->Terminate();
    if (!failure.empty()) executor.Send("abort");
    for (auto& c : clients_) c->Stop(1000);
    if (eve_) eve_->Stop(1000);
    // Every operator has gone: what a late joiner gets is what the store and the services
    // kept.
    const int lost = faults() ? LostFixtures(std::move(witness)) : 0;

    // People's work shows only in part to the mission: their task ends now.
    const std::int64_t end_ns = people() ? core::WallClockNs() : record_.last_ns();
    const dds::TaskTruthView final_state = FinalTruth(truth);
    if (final_state.valid) {
      judge_.Observe(Truth(final_state));
    } else {
      Say("[mission] no truth came from the simulator: nothing to judge against");
    }
    MissionOutcome outcome;
    outcome.scenario = setup_.scenario.name;
    outcome.operators = options_.operators;
    outcome.speed = options_.speed;
    outcome.sheet =
        judge_.Score(final_state.valid ? Truth(final_state) : std::vector<ObjectTruth>{});
    outcome.figures = record_.Figures(end_ns);
    outcome.stopped = !failure.empty();
    outcome.failure = failure;
    outcome.recording = options_.recording;
    outcome.time_limit_s = options_.time_limit_s;
    outcome.time_limit_reached = time_limit_reached_;
    if (outcome.stopped && outcome.figures.stop_reason.empty()) {
      outcome.figures.stop_reason = executor.status().last_stop_reason;
    }
    outcome.link = LinkFigures(link_stats);
    for (const std::string& line : ReportLines(outcome)) Say(line);
    StopServices();
    if (!outcome.recording.empty()) {
      Say("the run's recording: " + outcome.recording + " (jig-replay plays it back)");
      outcome.timeline = DrawTimeline(outcome.recording);
      if (!outcome.timeline.empty()) Say("the run's timeline: " + outcome.timeline);
    }
    auto summary = SummaryJson(outcome);
    summary["link"] = options_.link;
    if (faults()) {
      std::set<std::string> kinds;
      nlohmann::json crashes = nlohmann::json::array();
      for (const auto& f : faults_) {
        if (f.done_s < 0) continue;
        kinds.insert(f.kind);
        crashes.push_back({{"kind", f.kind}, {"drawn_s", f.at_s}, {"at_s", f.done_s}});
      }
      int duplicates = 0;
      {
        std::lock_guard<std::mutex> lock(starts_mutex_);
        for (const auto& [id, n] : starts_) duplicates += n > 1 ? 1 : 0;
      }
      summary["faults"] = kinds.size();
      summary["crashes"] = crashes;
      summary["points_full"] =
          outcome.sheet.max_points > 0 && outcome.sheet.points == outcome.sheet.max_points;
      summary["lost_fixtures"] = lost;
      summary["duplicate_segments"] = duplicates;
      Say(fmt::format("   faults: {} kinds crashed, {} fixtures lost, {} segments started twice",
                      kinds.size(), lost, duplicates));
    }
    if (link_) {
      // Bytes the link delivered (IP packets, headers included), as the robot's side sees
      // them: received from the operators, sent to them.
      const auto rx = link_->Delivered(link::Side::kRobot);
      const auto tx = link_->Delivered(link::Side::kOperator);
      summary["shaper"] = link::ShaperName(link_->shaper());
      summary["rx_bytes"] = rx.bytes;
      summary["tx_bytes"] = tx.bytes;
      summary["link_dropped_packets"] = rx.dropped + tx.dropped;
      Say(fmt::format("   link {}: {} B from the operators, {} B to them ({} packets dropped)",
                      options_.link, rx.bytes, tx.bytes, rx.dropped + tx.dropped));
    }
    if (options_.json) Say(summary.dump());

    int exit_code = !outcome.stopped && outcome.sheet.points == outcome.sheet.max_points ? 0 : 1;
    if (const int sig = StopSignal()) exit_code = sig == SIGTERM ? 143 : 130;
    if (exit_code != 0 && work_.Keep())
      Say("the logs of every process are kept in " + work_.path());
    return exit_code;
  }

  const MissionSetup& setup_;
  const RunOptions options_;
  Judge judge_;
  std::optional<double> task_start_sim_s_;
  bool time_limit_reached_ = false;
  TaskRecord record_;
  const std::string bin_;
  WorkDir work_;
  std::unique_ptr<link::LinkHarness> link_;  // before the processes: they go first
  std::vector<std::unique_ptr<Process>> services_;
  int planner_restarts_ = 0;
  std::vector<std::unique_ptr<Process>> clients_;
  Process* recorder_ = nullptr;
  int recorder_readers_ = 0;  ///< readers of plan requests and commands that are the recorder's
  Process* store_ = nullptr;
  Process* world_ = nullptr;
  Process* planner_ = nullptr;
  Process* executor_ = nullptr;
  std::map<std::string, std::vector<std::string>> argv_;  // each service's, for a restart
  std::vector<Fault> faults_;
  Clock::time_point faults_start_;
  std::unique_ptr<Process> eve_;
  std::atomic<bool> moving_{false};  // a teleoperation or driving motion is under way
  std::mutex starts_mutex_;
  std::map<std::string, int> starts_;  // segment_started events by segment id
};

}  // namespace

const std::vector<std::string>& FaultKinds() {
  static const std::vector<std::string> kKinds = {"executor", "planner", "world", "store",
                                                  "operator"};
  return kKinds;
}

int RunMission(const MissionSetup& setup, const RunOptions& options) {
  return Runner(setup, options).Run();
}

}  // namespace jig::mission
