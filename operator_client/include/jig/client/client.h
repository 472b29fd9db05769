#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "jig/core/json_writer.h"
#include "jig/dds/chat_channel.h"
#include "jig/dds/fixture_session.h"
#include "jig/dds/executor_channel.h"
#include "jig/dds/plan_channel.h"
#include "jig/plan/plan_request.h"
#include "jig/robot/robot_model.h"

namespace jig::client {

/** Where the client's results and events go: human text or one JSON object per
 * line. Thread-safe: events arrive from middleware threads. */
class Printer {
 public:
  using Sink = std::function<void(const std::string& line)>;
  /** `sink` writes one line (no trailing newline); default: stdout. */
  explicit Printer(bool json, Sink sink = {});

  bool json() const { return json_; }
  void Result(const std::string& command, bool ok, const std::string& human,
              const core::JsonObject& fields, const std::string& error);
  void Event(const dds::SessionEvent& event);
  void Text(const std::string& line);
  void PlanEvent(const plan::PlanResult& result);
  void ExecutorEvent(const dds::ExecutorEventView& event);
  void ChatEvent(const dds::ChatLine& line);

 private:
  void Emit(const std::string& line);
  bool json_;
  Sink sink_;
  std::mutex mutex_;
};

/** The `jig` command language, executed against a fixture session. */
class Client {
 public:
  Client(dds::FixtureSession& session, Printer& printer);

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

  /** Enables `say` and `wait said`. */
  void SetChat(dds::ChatChannel* chat) { chat_ = chat; }

  /** A flag that, once true, cuts `sleep` short (set from a signal handler). */
  void SetInterrupt(const std::atomic<bool>* interrupt) { interrupt_ = interrupt; }

  /** Completions of the word being typed (`word`) after `before` (the line up to it). */
  std::vector<std::string> Complete(const std::string& before, const std::string& word) const;

  /** Help text: the command list, or one command's usage. */
  static std::string Help(const std::string& command);

 private:
  bool Run(const std::vector<std::string>& words, const std::string& line);
  bool RunPlan(const std::vector<std::string>& words, const std::string& line);
  bool RunRobot(const std::vector<std::string>& words, const std::string& line);
  bool RunChat(const std::vector<std::string>& words);
  bool SendPlan(const std::vector<plan::PlanStep>& steps, double budget);
  std::string Preview(const plan::PlanResult& result, bool joints, core::JsonObject& json) const;
  dds::FixtureSession& session_;
  Printer& printer_;
  bool quit_ = false;
  std::string activity_fixture_;  // what this operator last announced editing
  dds::PlanClient* plans_ = nullptr;
  dds::ExecutorClient* executor_ = nullptr;
  dds::ChatChannel* chat_ = nullptr;
  std::int64_t last_motion_sent_ns_ = 0;  // wall clock of the last teleop/drive command
  const robot::RobotModel* model_ = nullptr;
  bool in_plan_block_ = false;     // between `plan {` and `}`
  std::string plan_block_;
  double plan_block_budget_ = 5.0;
  std::vector<plan::PlanStep> pending_;  // the last wizard's expansion
  int plan_counter_ = 0;
  std::string last_plan_id_;
  const std::atomic<bool>* interrupt_ = nullptr;
};

}  // namespace jig::client
