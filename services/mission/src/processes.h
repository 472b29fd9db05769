// The processes a mission starts: each in its own process group (so a Ctrl-C at
// the terminal reaches only the mission, which then stops them in order), and
// each told to die with the mission (PR_SET_PDEATHSIG) should it be killed.
#pragma once

#include <sys/types.h>

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace jig::mission {

class Process {
 public:
  /** Starts argv[0] with its stdout and stderr appended to `log`. When `on_line`
   * is set, output is read line by line from a pipe instead, written to `log`
   * and handed to `on_line` (from a reader thread).
   * @throws std::runtime_error if it cannot be started. */
  Process(std::string name, const std::vector<std::string>& argv, const std::string& log,
          std::function<void(const std::string&)> on_line = {});
  ~Process();  ///< stops it (Stop) if still running
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  const std::string& name() const { return name_; }
  const std::string& log() const { return log_; }
  /** The exit status once it ended (128 + signal when killed), else nullopt. */
  std::optional<int> Poll();
  /** SIGTERM to its group, without waiting. */
  void Terminate();
  /** SIGTERM to its group, then SIGKILL after `grace_ms`; waits for it. */
  void Stop(int grace_ms = 3000);

 private:
  std::string name_, log_;
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::thread reader_;
};

/** From now on SIGINT and SIGTERM ask the mission to stop (see StopSignal). */
void CatchStopSignals();
/** The signal that asked for a stop (SIGINT or SIGTERM), 0 while none did. */
int StopSignal();

/** Reads a whole file ("" if it cannot). */
std::string ReadText(const std::string& path);

}  // namespace jig::mission
