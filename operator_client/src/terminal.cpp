#include <editline/readline.h>
#include <jig/client/terminal.h>
#include <poll.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace jig::client {
namespace {

// The line editor and the signal handlers are process-wide, so is their state.
std::atomic<bool>* g_stop = nullptr;
std::atomic<bool>* g_interrupt = nullptr;
// In interactive mode Ctrl-C never stops the client by itself: at the prompt it drops the
// line (twice in a row: leave), while a command runs it interrupts the command. In a script
// it stops the script.
std::atomic<bool> g_interactive{false};
std::atomic<int> g_sigints{0};  // Ctrl-Cs received, counted by the handler
int g_sigints_seen = 0;         // ... of which the line editor has acted on
bool g_line_dropped = false;    // the line editor ended the line for a Ctrl-C
bool g_second_leaves = false;   // a Ctrl-C now leaves: the last key was a Ctrl-C
int g_wake[2] = {-1, -1};
std::mutex g_pending_mutex;
std::deque<std::string> g_pending;
Client* g_client = nullptr;
std::vector<std::string> g_matches;
std::string g_prompt;  // the prompt after the status line
std::string g_shown;   // the whole prompt the line editor shows now

// How often the status line at the start of the prompt is looked at again while the
// operator types or waits (the hand moves, the executor changes mode).
constexpr int kStatusRefreshMs = 200;

void Wake(char c) {
  if (g_wake[1] < 0) return;
  [[maybe_unused]] auto n = write(g_wake[1], &c, 1);
}

void OnSignal(int signal) {
  if (g_interrupt) *g_interrupt = true;
  if (signal == SIGINT && g_interactive) {
    g_sigints.fetch_add(1);
  } else if (g_stop) {
    *g_stop = true;
  }
  Wake('s');
}

// A Ctrl-C reached the line editor: the key GetKey returns for it.
int OnCtrlC() {
  g_sigints_seen = g_sigints.load();
  if (g_second_leaves) return EOF;  // the line editor ends as on Ctrl-D
  // Ending the line is the only way to drop it from this editor's loop; the caller
  // discards what it returns.
  g_line_dropped = true;
  g_second_leaves = true;
  return '\n';
}

void PrintPending(bool redraw) {
  std::deque<std::string> lines;
  {
    std::lock_guard<std::mutex> lock(g_pending_mutex);
    lines.swap(g_pending);
  }
  if (lines.empty()) return;
  if (redraw) std::fputs("\r\033[K", stdout);
  for (const auto& l : lines) std::printf("%s\n", l.c_str());
  std::fflush(stdout);
  if (redraw) rl_forced_update_display();
}

// The prompt: the status line and `prompt`, on one row of the terminal with room left to
// type in. A prompt that wrapped would leave a row behind at every redraw, so a status
// line too long for the terminal is cut short.
std::string PromptLine(const std::string& status, const std::string& prompt) {
  constexpr std::size_t kRoomToType = 20;
  winsize size{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) != 0 || size.ws_col == 0) return status + prompt;
  const std::size_t columns = size.ws_col;
  const std::size_t room =
      columns > prompt.size() + kRoomToType ? columns - prompt.size() - kRoomToType : 0;
  if (status.size() <= room) return status + prompt;
  if (room < 8) return prompt;
  return status.substr(0, room - 5) + "...] " + prompt;
}

// Redraws the prompt, with the line being typed and the cursor where they are, when
// its status line changed.
void RefreshStatus() {
  if (g_client == nullptr) return;
  const std::string next = PromptLine(g_client->PromptStatus(), g_prompt);
  if (next == g_shown) return;
  g_shown = next;
  rl_set_prompt(g_shown.c_str());
  std::fputs("\r\033[K", stdout);
  rl_forced_update_display();
}

// Reads one key for the line editor, printing queued events while it waits so
// they appear above the line being typed, which is then redrawn intact; the
// status line in the prompt is kept up to date meanwhile.
int GetKey(FILE*) {
  for (;;) {
    pollfd fds[2] = {{STDIN_FILENO, POLLIN, 0}, {g_wake[0], POLLIN, 0}};
    const int ready = poll(fds, 2, kStatusRefreshMs);
    if (ready < 0) {
      if (*g_stop) return EOF;
      if (g_sigints.load() != g_sigints_seen) return OnCtrlC();
      continue;
    }
    if (ready == 0) {
      // A Ctrl-C whose wake-up was drained between two lines is still one.
      if (g_sigints.load() != g_sigints_seen) return OnCtrlC();
      RefreshStatus();
      continue;
    }
    if (fds[1].revents & POLLIN) {
      char buf[64];
      [[maybe_unused]] auto n = read(g_wake[0], buf, sizeof buf);
      if (*g_stop) return EOF;
      if (g_sigints.load() != g_sigints_seen) return OnCtrlC();
      PrintPending(true);
      RefreshStatus();
    }
    if (fds[0].revents & (POLLIN | POLLHUP)) {
      unsigned char c;
      ssize_t n = read(STDIN_FILENO, &c, 1);
      g_second_leaves = false;  // a key between two Ctrl-Cs: the second drops a line again
      return n == 1 ? c : EOF;
    }
  }
}

// While a command runs (outside the line editor): prints what is queued as it comes and,
// once the command has taken a moment, the status line on the last row with what runs,
// redrawn as it changes; that row is cleared when the command ends.
void ShowWhileRunning(const Client& client, const std::string& command,
                      const std::atomic<bool>& running) {
  constexpr auto kQuiet = std::chrono::milliseconds(500);  // quick commands show nothing
  const auto started = std::chrono::steady_clock::now();
  const std::string what = "... " +
                           (command.size() > 40 ? command.substr(0, 37) + "..." : command) +
                           " (Ctrl-C stops it)";
  std::string shown;
  while (running) {
    pollfd fd{g_wake[0], POLLIN, 0};
    if (poll(&fd, 1, kStatusRefreshMs) > 0) {
      char buf[64];
      [[maybe_unused]] auto n = read(g_wake[0], buf, sizeof buf);
    }
    if (!running) break;
    // A command that reads the keys itself (jogging) draws its own line.
    if (client.TerminalTaken()) {
      PrintPending(false);
      shown.clear();
      continue;
    }
    bool printed = false;
    {
      std::lock_guard<std::mutex> lock(g_pending_mutex);
      printed = !g_pending.empty();
    }
    if (printed) {
      if (!shown.empty()) std::fputs("\r\033[K", stdout);
      PrintPending(false);
      shown.clear();
    }
    if (std::chrono::steady_clock::now() - started < kQuiet) continue;
    const std::string line = PromptLine(client.PromptStatus(), what);
    if (line == shown) continue;
    shown = line;
    std::fputs(("\r\033[K" + line).c_str(), stdout);
    std::fflush(stdout);
  }
  if (!shown.empty()) {
    std::fputs("\r\033[K", stdout);
    std::fflush(stdout);
  }
}

char* CompletionGenerator(const char*, int state) {
  if (state >= static_cast<int>(g_matches.size())) return nullptr;
  return strdup(g_matches[state].c_str());
}

char** Complete(const char* text, int start, int) {
  rl_attempted_completion_over = 1;
  std::string before(rl_line_buffer, rl_line_buffer + start);
  g_matches = g_client->Complete(before, text);
  if (g_matches.size() == 1 && !g_matches[0].empty() && g_matches[0].back() == '=') {
    rl_completion_append_character = '\0';
  } else {
    rl_completion_append_character = ' ';
  }
  return rl_completion_matches(text, CompletionGenerator);
}

}  // namespace

Terminal::Terminal() {
  if (g_stop) throw std::logic_error("a Terminal already exists in this process");
  if (pipe(g_wake) != 0) {
    throw std::runtime_error(std::string("cannot make the wake-up pipe: ") + std::strerror(errno));
  }
  g_stop = &stop_;
  g_interrupt = &interrupt_;
  // Our own handler: besides setting the flag it wakes the interactive loop.
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

Terminal::~Terminal() {
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  g_stop = nullptr;
  g_interrupt = nullptr;
  close(g_wake[0]);
  close(g_wake[1]);
  g_wake[0] = g_wake[1] = -1;
}

Printer::Sink Terminal::QueueingSink() {
  return [](const std::string& line) {
    {
      std::lock_guard<std::mutex> lock(g_pending_mutex);
      g_pending.push_back(line);
    }
    Wake('e');
  };
}

int Terminal::RunInteractive(Client& client, const std::string& prompt) {
  g_client = &client;
  rl_readline_name = "jig";
  rl_attempted_completion_function = Complete;
  rl_getc_function = GetKey;
  // The line editor's own handlers would put the terminal in cooked mode and raise the
  // signal again; ours alone see it, and the line editor reads Ctrl-C from GetKey.
  rl_catch_signals = 0;
  // '=' must not split words: `radius=` completes as one word.
  static char word_breaks[] = " \t\n\"";
  rl_basic_word_break_characters = word_breaks;
  rl_completer_word_break_characters = word_breaks;
  const char* home = std::getenv("HOME");
  const std::string history = std::string(home ? home : ".") + "/.jig_history";
  read_history(history.c_str());
  std::printf(
      "jig: type `help` for commands, Tab to complete; Ctrl-C drops the line or stops a "
      "command, Ctrl-C twice or Ctrl-D leaves.\n");
  g_second_leaves = false;
  g_sigints_seen = g_sigints.load();
  g_interactive = true;
  while (!stop_ && !client.quit_requested()) {
    // Outside the line editor: drain the wake-ups and print what is queued.
    char buf[256];
    while (poll(std::array<pollfd, 1>{{{g_wake[0], POLLIN, 0}}}.data(), 1, 0) > 0 &&
           read(g_wake[0], buf, sizeof buf) > 0) {
    }
    PrintPending(false);
    g_prompt = prompt;
    g_shown = PromptLine(client.PromptStatus(), prompt);
    g_line_dropped = false;
    char* line = readline(g_shown.c_str());
    if (line == nullptr) break;
    std::string text = line;
    std::free(line);
    if (g_line_dropped) {
      std::printf("^C (Ctrl-C again or Ctrl-D to leave)\n");
      continue;
    }
    if (!text.empty()) add_history(text.c_str());
    // A Ctrl-C while it runs stops what can stop early (sleep, the hand's moves and waits).
    interrupt_ = false;
    // Results are queued like events; they and the status line are shown while it runs.
    std::atomic<bool> running{true};
    std::thread shower([&client, &text, &running] { ShowWhileRunning(client, text, running); });
    client.Execute(text);
    running = false;
    Wake('d');
    shower.join();
    interrupt_ = false;
    // Ctrl-Cs that came while the command ran were that command's. (Not after a dropped
    // line: a second Ctrl-C typed while "^C ..." is printed must still leave.)
    g_sigints_seen = g_sigints.load();
  }
  g_interactive = false;
  write_history(history.c_str());
  g_client = nullptr;
  std::printf("\n");
  return 0;
}

int Terminal::RunScript(Client& client, std::istream& in, bool stop_on_error) {
  int failures = 0;
  std::string line;
  while (!stop_ && !client.quit_requested() && std::getline(in, line)) {
    if (!client.Execute(line)) {
      ++failures;
      if (stop_on_error) break;
    }
  }
  return failures == 0 ? 0 : 1;
}

void Terminal::Linger(std::chrono::steady_clock::time_point started, dds::FixtureSession& session,
                      dds::ChatChannel& chat, std::chrono::milliseconds discovery_window) {
  while (!stop_ && std::chrono::steady_clock::now() - started < discovery_window) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  session.Flush(std::chrono::milliseconds(3000));
  chat.Flush(std::chrono::milliseconds(3000));
}

std::optional<robot::RobotModel> LoadPreviewModel(const std::string& path,
                                                  const std::string& fallback) {
  std::string chosen = path;
  if (chosen.empty()) {
    const char* env = std::getenv("JIG_ROBOT");
    chosen = env && *env ? env : fallback;
  }
  try {
    return robot::RobotModel::FromUrdfFile(chosen);
  } catch (const std::exception& e) {
    std::cerr << "jig: plan previews are off: " << e.what() << "\n";
    return std::nullopt;
  }
}

}  // namespace jig::client
