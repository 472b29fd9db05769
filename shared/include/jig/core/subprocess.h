#pragma once

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace jig::core {

/** How a Subprocess is started. */
struct SubprocessOptions {
  /** Variables set (or replaced) in the child's environment, which is otherwise ours. */
  std::map<std::string, std::string> env;
  /** Its own process group: Signal, Kill and Stop then reach everything it started,
   * and a Ctrl-C at the terminal reaches only us. */
  bool own_group = false;
  /** The signal the child gets when this process dies (PR_SET_PDEATHSIG); 0: none. */
  int parent_death_signal = 0;
  /** When set, the output is read line by line from a pipe (by a reader thread),
   * appended to the log and handed to this function, from that thread. */
  std::function<void(const std::string& line)> on_line;
};

/** One started child process: `argv[0]` (a path) run with `argv`, standard input
 * from /dev/null, standard output and error appended to a log file. Killed
 * (SIGKILL) and reaped on destruction if still running. */
class Subprocess {
 public:
  /** @throws std::runtime_error "cannot start PATH: REASON" (no such program, the
   *         log cannot be written, ...); nothing is left running then. */
  Subprocess(const std::vector<std::string>& argv, const std::string& log,
             SubprocessOptions options = {});
  ~Subprocess();
  Subprocess(Subprocess&& other) noexcept;
  Subprocess& operator=(Subprocess&& other) noexcept;
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  /** The exit code, 128 + signal when a signal ended it, or nullopt if it still runs. */
  std::optional<int> Poll();
  /** Poll until it ends or `timeout` passes. */
  std::optional<int> Wait(std::chrono::milliseconds timeout);
  bool running() { return !Poll().has_value(); }
  /** Sends `sig` (to its group with own_group) unless it has ended. */
  void Signal(int sig);
  /** SIGKILL (to its group with own_group) and reaps it; its status is then 128 + 9. */
  void Kill();
  /** SIGTERM, then Kill after `grace` if it is still running; waits either way. */
  void Stop(std::chrono::milliseconds grace);

  pid_t pid() const;
  const std::string& log() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace jig::core
