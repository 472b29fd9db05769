#include <editline/readline.h>
#include <jig/client/terminal.h>
#include <poll.h>
#include <signal.h>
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

void OnSignal(int) {
  if (g_stop) *g_stop = true;
  Wake('s');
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

// Redraws the prompt, with the line being typed and the cursor where they are, when
// its status line changed.
void RefreshStatus() {
  if (g_client == nullptr) return;
  const std::string next = g_client->PromptStatus() + g_prompt;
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
      continue;
    }
    if (ready == 0) {
      RefreshStatus();
      continue;
    }
    if (fds[1].revents & POLLIN) {
      char buf[64];
      [[maybe_unused]] auto n = read(g_wake[0], buf, sizeof buf);
      if (*g_stop) return EOF;
      PrintPending(true);
      RefreshStatus();
    }
    if (fds[0].revents & (POLLIN | POLLHUP)) {
      unsigned char c;
      ssize_t n = read(STDIN_FILENO, &c, 1);
      return n == 1 ? c : EOF;
    }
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
  // '=' must not split words: `radius=` completes as one word.
  static char word_breaks[] = " \t\n\"";
  rl_basic_word_break_characters = word_breaks;
  rl_completer_word_break_characters = word_breaks;
  const char* home = std::getenv("HOME");
  const std::string history = std::string(home ? home : ".") + "/.jig_history";
  read_history(history.c_str());
  std::printf("jig: type `help` for commands, Tab to complete, Ctrl-D to leave.\n");
  while (!stop_ && !client.quit_requested()) {
    // Outside the line editor: drain the wake-ups and print what is queued.
    char buf[256];
    while (poll(std::array<pollfd, 1>{{{g_wake[0], POLLIN, 0}}}.data(), 1, 0) > 0 &&
           read(g_wake[0], buf, sizeof buf) > 0) {
    }
    PrintPending(false);
    g_prompt = prompt;
    g_shown = client.PromptStatus() + prompt;
    char* line = readline(g_shown.c_str());
    if (line == nullptr) break;
    std::string text = line;
    std::free(line);
    if (!text.empty()) add_history(text.c_str());
    // Results are queued like events; the loop shows them before the next prompt.
    client.Execute(text);
  }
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
