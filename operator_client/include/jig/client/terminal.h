#pragma once

#include <jig/client/client.h>
#include <jig/dds/chat_channel.h>
#include <jig/dds/fixture_session.h>

#include <atomic>
#include <chrono>
#include <istream>
#include <optional>
#include <string>

namespace jig::client {

/** The operator's terminal: SIGINT/SIGTERM handling, the interactive line editor
 * (history, Tab completion, events printed above the line being typed) and the
 * script runner. One per process: it owns the signal handlers. */
class Terminal {
 public:
  /** Installs the SIGINT and SIGTERM handlers and ignores SIGPIPE. SIGTERM, and SIGINT
   * outside the line editor's prompt, set stop() and interrupt(); SIGINT at the prompt
   * (Ctrl-C) drops the line being typed, and a second one in a row leaves.
   * @throws std::logic_error if a Terminal already exists;
   *         std::runtime_error if the wake-up pipe cannot be made. */
  Terminal();
  ~Terminal();
  Terminal(const Terminal&) = delete;
  Terminal& operator=(const Terminal&) = delete;

  /** True once a stop signal arrived. */
  const std::atomic<bool>& stop() const { return stop_; }
  /** True once SIGINT or SIGTERM arrived; in interactive mode, since the current command
   * started: commands that can stop early watch it (Client::SetInterrupt). */
  const std::atomic<bool>& interrupt() const { return interrupt_; }

  /** A Printer sink for interactive mode: lines from any thread are queued and
   * printed by the interactive loop above the line being typed. */
  Printer::Sink QueueingSink();

  /** Reads lines with the line editor (history in $HOME/.jig_history) until Ctrl-D,
   * `quit`, two Ctrl-Cs in a row or SIGTERM. A Ctrl-C drops the line being typed (not
   * run, not in the history) and says that a second one leaves; one while a command runs
   * interrupts the command and does not count towards leaving. @return 0. */
  int RunInteractive(Client& client, const std::string& prompt);

  /** Runs every line of `in`. @return 0 when every command succeeded, else 1
   * (after the first failure when `stop_on_error`). */
  int RunScript(Client& client, std::istream& in, bool stop_on_error);

  /** Before leaving: waits until `discovery_window` has passed since `started`
   * (peers running when we started need that long to discover us, or a short
   * script would take its edits with it), then lets every matched peer
   * acknowledge the session's and the chat's last writes (up to 3 s each). */
  void Linger(std::chrono::steady_clock::time_point started, dds::FixtureSession& session,
              dds::ChatChannel& chat,
              std::chrono::milliseconds discovery_window = std::chrono::milliseconds(1500));

 private:
  std::atomic<bool> stop_{false};
  std::atomic<bool> interrupt_{false};
};

/** The robot model for plan previews: `path`, else $JIG_ROBOT, else `fallback`.
 * A model that does not load turns previews off (said on stderr): std::nullopt. */
std::optional<robot::RobotModel> LoadPreviewModel(const std::string& path,
                                                  const std::string& fallback);

}  // namespace jig::client
