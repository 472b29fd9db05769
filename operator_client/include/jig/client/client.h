#pragma once

#include <jig/client/command_line.h>
#include <jig/core/frames.h>
#include <jig/dds/chat_channel.h>
#include <jig/dds/executor_channel.h>
#include <jig/dds/fact_channel.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/link_stats_channel.h>
#include <jig/dds/plan_channel.h>
#include <jig/plan/plan_request.h>
#include <jig/robot/robot_model.h>
#include <jig/world/world_map.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace jig::client {

class HandSession;
class TeleprogSession;

/** The fields of a result or an event, in the order they are added. */
using Json = nlohmann::ordered_json;

/** Where the client's results and events go: human text or one JSON object per
 * line. Thread-safe: events arrive from middleware threads. */
class Printer {
 public:
  using Sink = std::function<void(const std::string& line)>;
  /** `sink` writes one line (no trailing newline); default: stdout. */
  explicit Printer(bool json, Sink sink = {});

  bool json() const { return json_; }
  /** A command's outcome: `human` when it succeeded, `error` when not; in JSON
   * {"type":"result","command":...,"ok":...} then `fields` (an object). */
  void Result(const std::string& command, bool ok, const std::string& human, const Json& fields,
              const std::string& error);
  void Event(const dds::SessionEvent& event);
  void Text(const std::string& line);
  void PlanEvent(const plan::PlanResult& result);
  void ExecutorEvent(const dds::ExecutorEventView& event);
  void ChatEvent(const dds::ChatLine& line);
  void FactEvent(const dds::FactSetting& fact);
  /** A command fixture of the guided hand fired (`time_s` since the hand started). */
  void Fired(const std::string& fixture, const std::string& action, double time_s);
  /** An event of the client's own: `fields` (with "event") as JSON, else `human`. */
  void JsonEvent(const Json& fields, const std::string& human);

 private:
  void Emit(const std::string& line);
  void EmitJson(const Json& object);
  bool json_;
  Sink sink_;
  std::mutex mutex_;
};

/** The `jig` command language, executed against a fixture session. */
class Client {
 public:
  Client(dds::FixtureSession& session, Printer& printer);
  ~Client();

  /** Runs one line (empty lines and comments do nothing and succeed).
   * @return false if the command failed (the reason was printed). */
  bool Execute(const std::string& line);

  bool quit_requested() const { return quit_; }

  /** Enables the planning commands; `model` (optional) enables previews. */
  void SetPlanning(dds::PlanClient* plans, const robot::RobotModel* model) {
    plans_ = plans;
    model_ = model;
  }

  /** Enables the robot commands (execute, step, teleop, robot, status, ...). */
  void SetExecutor(dds::ExecutorClient* executor) { executor_ = executor; }

  /** The latest world map (nullopt until one came), for `plan render` and `fixture render`;
   * `latest` is called on the client's thread. */
  void SetWorldMap(std::function<std::optional<world::WorldMap>()> latest) {
    world_map_ = std::move(latest);
  }
  /** Enables teleprogramming (`teleprogram`, `history`, `rewind`, ...) on `participant`. */
  void SetTeleprog(dds::Participant* participant) { participant_ = participant; }

  /** Enables `say` and `wait said`. */
  void SetChat(dds::ChatChannel* chat) { chat_ = chat; }

  /** Enables `link` and `wait link`, the link figure in the status line and the warning
   * before a command that will take longer than link::kSlowCommandS to reach the robot. */
  void SetLinkStats(const dds::LinkStatsChannel* link) { link_ = link; }

  /** Shares `fact` with every operator (without it, facts stay in this client). */
  void SetFacts(dds::FactChannel* facts) { facts_ = facts; }

  /** A flag that, once true, cuts `sleep` short (set from a signal handler). */
  void SetInterrupt(const std::atomic<bool>* interrupt) { interrupt_ = interrupt; }

  /** Completions of the word being typed (`word`) after `before` (the line up to it). */
  std::vector<std::string> Complete(const std::string& before, const std::string& word) const;

  /** Help text: the command list, or one command's usage. */
  static std::string Help(const std::string& command);

  /** The status line the prompt starts with, one bracketed part each: the executor's mode,
   * state and queue (and how old the robot's latest state is, from 0.1 s on); the progress
   * of this operator's plans being computed (a spinner and the seconds waited) and of the
   * segment running (its plan, segment i/n, the fraction of its trajectory's time); what the
   * other operators are editing; the guided hand's active fixtures and the distance to the
   * nearest. "" when there is none of these. */
  std::string PromptStatus() const;

  /** True while a command reads the keys and draws on the terminal itself (key jogging):
   * nothing else should draw a status line then. Thread-safe. */
  bool TerminalTaken() const { return terminal_taken_; }

  /** Tells the other operators this one no longer edits anything, if it said it did
   * (`fixture edit`, `fixture set`): for a client that leaves. */
  void EndActivity();

 private:
  /** One command line being run: its words, the line, and its key=value options
   * (parsed when first asked for). */
  struct Call {
    std::vector<std::string> words;
    std::string line;
    std::string name;  ///< the command's name in results ("fixture create")
    std::optional<CommandLine> parsed;
    CommandLine& options();
    /** Positional word `i` ("" when absent). */
    std::string arg(std::size_t i);
    /** The `timeout=S` option in milliseconds, else `fallback_s`. */
    std::chrono::milliseconds Timeout(double fallback_s, double* seconds = nullptr);
  };
  using Handler = bool (Client::*)(Call&);
  /** What a command needs of the client before it runs. */
  enum class Needs { kSession, kPlanning, kExecutor, kChat, kTeleprog };
  /** What the first word after a command's name completes to. */
  enum class Completes { kNothing, kKind, kFixture, kPlan, kCommand, kWizard };
  /** One command of the language: dispatch, `help` and Tab completion read it. */
  struct Command {
    const char* name;  ///< one or two words
    const char* usage;
    const char* help;
    Handler run;
    Needs needs;
    Completes completes = Completes::kNothing;
    bool params = false;  ///< later words complete to the fixture's parameters
  };
  static const std::vector<Command>& Commands();
  static const Command* Find(const std::vector<std::string>& words);
  static std::string UsageOf(const std::string& name);

  // The parts of the status line (hand_commands.cpp), "" when a part has nothing to say.
  std::string ExecutorPart() const;
  std::string ProgressPart() const;
  std::string OthersPart() const;

  // The session's commands (client.cpp).
  bool FixtureCreate(Call& call);
  bool FixtureSet(Call& call);
  bool FixtureAttach(Call& call);
  bool FixtureDelete(Call& call);
  bool FixtureList(Call& call);
  bool FixtureShow(Call& call);
  bool FixtureEdit(Call& call);
  bool FixtureDone(Call& call);
  bool FixtureDigest(Call& call);
  bool Kinds(Call& call);
  bool Activity(Call& call);
  std::chrono::milliseconds StartWait(Call& call, const std::vector<std::string>& allowed,
                                      double* timeout);
  bool WaitFixture(Call& call);
  bool WaitFixtures(Call& call);
  bool WaitReaders(Call& call);
  bool WaitGone(Call& call);
  bool Sleep(Call& call);
  bool HelpCommand(Call& call);
  bool Quit(Call& call);
  bool Say(Call& call);
  bool WaitSaid(Call& call);
  // Planning (plan_commands.cpp).
  bool PlanCommand(Call& call);
  bool PlanBlockLine(Call& call);
  bool PlanSend(Call& call);
  bool PlanShow(Call& call);
  bool Plans(Call& call);
  bool Wizard(Call& call);
  bool WaitPlan(Call& call);
  bool SendPlan(const std::vector<plan::PlanStep>& steps, double budget);
  std::string Preview(const plan::PlanResult& result, bool joints, Json& json) const;
  // The robot (robot_commands.cpp).
  bool ExecutePlan(Call& call);
  bool PreviewCommand(Call& call);
  bool Supervise(Call& call);
  bool EStop(Call& call);
  bool Teleop(Call& call);
  bool Drive(Call& call);
  bool Gripper(Call& call);
  bool Queue(Call& call);
  bool Robot(Call& call);
  bool WaitIdle(Call& call);
  bool WaitMotion(Call& call);
  bool WaitExecuted(Call& call);
  void WaitForExecutor();
  std::string ExecutorNote() const;
  bool Sent(const Call& call, const std::string& what, Json fields = Json::object());
  // The guided hand (hand_commands.cpp).
  bool HandStart(Call& call);
  bool HandStop(Call& call);
  bool HandStatus(Call& call);
  bool HandMove(Call& call);
  bool CameraCommand(Call& call);
  bool Fact(Call& call);
  bool WaitFact(Call& call);
  HandSession& Hand();
  void JogWithKeys();
  // The link (link_commands.cpp).
  bool LinkCommand(Call& call);
  bool WaitLink(Call& call);
  /** "rtt 2.0 s, Rx 1.2 kB/s, Tx 310 B/s" for the status line; "" without link stats. */
  std::string LinkPart() const;
  /** Warns when `command` will take longer than link::kSlowCommandS to reach the robot. */
  void WarnIfSlow(const std::string& command);
  // Pictures (picture_commands.cpp).
  bool PlanRender(Call& call);
  bool FixtureRender(Call& call);
  core::LinkPoseProvider PictureLinks() const;
  // Teleprogramming (teleprog_commands.cpp).
  bool TeleprogramStart(Call& call);
  bool TeleprogramConnect(Call& call);
  bool TeleprogramStop(Call& call);
  bool TeleprogramStatus(Call& call);
  bool TeleprogramMove(Call& call);
  bool TeleprogramSearch(Call& call);
  bool TeleprogramWait(Call& call);
  bool History(Call& call);
  bool Rewind(Call& call);
  bool StepThrough(Call& call);
  bool ShowCommand(Call& call);
  bool Override(Call& call);
  bool Conservativeness(Call& call);
  /** `resume`: teleprogramming's after a failure, else the executor's. */
  bool ResumeCommand(Call& call);
  TeleprogSession& Teleprog();

  dds::FixtureSession& session_;
  Printer& printer_;
  bool quit_ = false;
  std::string activity_fixture_;  // what this operator last announced editing
  dds::PlanClient* plans_ = nullptr;
  dds::ExecutorClient* executor_ = nullptr;
  dds::ChatChannel* chat_ = nullptr;
  dds::FactChannel* facts_ = nullptr;
  const dds::LinkStatsChannel* link_ = nullptr;
  std::int64_t last_motion_sent_ns_ = 0;  // wall clock of the last teleop/drive command
  const robot::RobotModel* model_ = nullptr;
  bool in_plan_block_ = false;  // between `plan {` and `}`
  std::string plan_block_;
  double plan_block_budget_ = 5.0;
  std::vector<plan::PlanStep> pending_;  // the last wizard's expansion
  int plan_counter_ = 0;
  std::string last_plan_id_;
  // This client's plan requests not answered yet, with when they were sent (the status line
  // forgets them once answered).
  mutable std::map<std::string, std::chrono::steady_clock::time_point> planning_;
  // PromptStatus runs on the terminal's thread while a command runs: this guards what it
  // reads that commands change (planning_, hand_ being made).
  mutable std::mutex status_mutex_;
  std::atomic<bool> terminal_taken_{false};
  const std::atomic<bool>* interrupt_ = nullptr;
  std::unique_ptr<HandSession> hand_;  // made by the first hand command
  std::function<std::optional<world::WorldMap>()> world_map_;
  dds::Participant* participant_ = nullptr;
  std::unique_ptr<TeleprogSession> teleprog_;  // made by the first teleprogramming command
};

}  // namespace jig::client
