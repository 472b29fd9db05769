// The processes a mission starts: each in its own process group (so a Ctrl-C at
// the terminal reaches only the mission, which then stops them in order), and
// each told to die with the mission (PR_SET_PDEATHSIG) should it be killed.
#pragma once

#include <jig/core/subprocess.h>
#include <signal.h>

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace jig::mission {

/** A service or an operator of the mission, by name. */
class Process {
 public:
  /** Starts argv[0] with its stdout and stderr appended to `log`. When `on_line`
   * is set, output is read line by line from a pipe instead, written to `log`
   * and handed to `on_line` (from a reader thread).
   * @throws std::runtime_error if it cannot be started. */
  Process(std::string name, const std::vector<std::string>& argv, const std::string& log,
          std::function<void(const std::string&)> on_line = {},
          std::map<std::string, std::string> env = {});
  ~Process() { Stop(); }

  const std::string& name() const { return name_; }
  const std::string& log() const { return process_.log(); }
  /** The exit status once it ended (128 + signal when killed), else nullopt. */
  std::optional<int> Poll() { return process_.Poll(); }
  /** SIGKILL to its group (a crash), and reaps it. */
  void Kill() { process_.Kill(); }
  /** SIGTERM to its group, without waiting. */
  void Terminate() { process_.Signal(SIGTERM); }
  /** SIGTERM to its group, then SIGKILL after `grace_ms`; waits for it. */
  void Stop(int grace_ms = 3000) { process_.Stop(std::chrono::milliseconds(grace_ms)); }

 private:
  std::string name_;
  core::Subprocess process_;
};

/** From now on SIGINT and SIGTERM ask the mission to stop (see StopSignal). */
void CatchStopSignals();
/** The signal that asked for a stop (SIGINT or SIGTERM), 0 while none did. */
int StopSignal();

/** Reads a whole file ("" if it cannot). */
std::string ReadText(const std::string& path);

}  // namespace jig::mission
