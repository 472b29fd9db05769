// jig: the operator's terminal client.
#include <editline/readline.h>
#include <jig/client/client.h>
#include <jig/core/cli.h>
#include <jig/dds/executor_channel.h>
#include <jig/dds/participant.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>

namespace {

std::atomic<bool> g_stop{false};
bool g_stop_on_error = false;
int g_wake[2] = {-1, -1};

void OnSignal(int) {
  g_stop = true;
  if (g_wake[1] >= 0) {
    const char c = 's';
    [[maybe_unused]] auto n = write(g_wake[1], &c, 1);
  }
}

const char* kDescription =
    "The jig operator client: create, edit and watch the fixtures shared by every\n"
    "operator on a DDS domain.";

const char* kFooter =
    "Environment: JIG_DDS_TRANSPORT=udp|shm|builtin (default udp), JIG_DDS_PEERS=ip,ip\n"
    "(unicast discovery peers), JIG_DDS_INTERFACES=all|ip,ip (default: loopback only),\n"
    "JIG_DDS_MAX_MESSAGE=bytes.\n"
    "Type `help` inside the client for its commands.";

// ---- Interactive mode: events from middleware threads are queued and printed by
// the main loop, which redraws the line being typed around them.
std::mutex g_pending_mutex;
std::deque<std::string> g_pending;
jig::client::Client* g_client = nullptr;

void PrintPending(bool redraw);

// Reads one key for the line editor, printing queued events while it waits so
// they appear above the line being typed, which is then redrawn intact.
int GetKey(FILE*) {
  for (;;) {
    pollfd fds[2] = {{STDIN_FILENO, POLLIN, 0}, {g_wake[0], POLLIN, 0}};
    if (poll(fds, 2, -1) < 0) {
      if (g_stop) return EOF;
      continue;
    }
    if (fds[1].revents & POLLIN) {
      char buf[64];
      [[maybe_unused]] auto n = read(g_wake[0], buf, sizeof buf);
      if (g_stop) return EOF;
      PrintPending(true);
    }
    if (fds[0].revents & (POLLIN | POLLHUP)) {
      unsigned char c;
      ssize_t n = read(STDIN_FILENO, &c, 1);
      return n == 1 ? c : EOF;
    }
  }
}

std::vector<std::string> g_matches;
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

int RunInteractive(jig::client::Client& client, const std::string& prompt) {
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
  while (!g_stop && !client.quit_requested()) {
    // Outside the line editor: drain the wake-ups and print what is queued.
    char buf[256];
    while (poll(std::array<pollfd, 1>{{{g_wake[0], POLLIN, 0}}}.data(), 1, 0) > 0 &&
           read(g_wake[0], buf, sizeof buf) > 0) {
    }
    PrintPending(false);
    char* line = readline((client.PromptStatus() + prompt).c_str());
    if (line == nullptr) break;
    std::string text = line;
    std::free(line);
    if (!text.empty()) add_history(text.c_str());
    client.Execute(text);
    // Results were queued like events; show them before the next prompt.
  }
  write_history(history.c_str());
  std::printf("\n");
  return 0;
}

int RunScript(jig::client::Client& client, std::istream& in) {
  int failures = 0;
  std::string line;
  while (!g_stop && !client.quit_requested() && std::getline(in, line)) {
    if (!client.Execute(line)) {
      ++failures;
      if (g_stop_on_error) break;
    }
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string operator_name;
  std::string script;
  bool json = false;
  int domain = 0;
  std::string robot_path;
  CLI::App app{kDescription, "jig"};
  app.footer(kFooter);
  app.add_option_function<std::string>(
         "--operator",
         [&operator_name](const std::string& name) {
           jig::core::CheckName(name);
           operator_name = name;
         },
         "your operator name (letters, digits, _ and -)")
      ->type_name("NAME")
      ->required();
  jig::core::AddDomainOption(app, &domain, false)
      ->description("DDS domain id 0..232 (default: $JIG_DOMAIN, else 0)");
  app.add_option("--script", script,
                 "run the commands in FILE, one a line, then exit; '-' reads standard input. Exit "
                 "status 1 if any command failed.")
      ->type_name("FILE");
  app.add_flag("--stop-on-error", g_stop_on_error,
               "in a script, stop at the first command that fails");
  app.add_flag("--json", json, "print one JSON object per line for results and events");
  app.add_option("--robot", robot_path,
                 "the robot, for plan previews (default: $JIG_ROBOT, else the built-in "
                 "CHIMP-like robot)")
      ->type_name("URDF");
  if (const auto exit = jig::core::ParseCommandLine(app, argc, argv)) return *exit;

  std::ifstream script_file;
  const bool interactive = script.empty() && isatty(STDIN_FILENO);
  if (!script.empty() && script != "-") {
    script_file.open(script);
    if (!script_file) {
      std::cerr << "jig: cannot open script '" << script << "': " << std::strerror(errno) << "\n";
      return 2;
    }
  }

  if (pipe(g_wake) != 0) return 3;
  // Our own handler: besides setting the flag it wakes the interactive loop.
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);

  int status = 0;
  const auto started = std::chrono::steady_clock::now();
  try {
    std::random_device rd;
    jig::core::Author author{operator_name, (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
                                                static_cast<std::uint64_t>(getpid())};
    jig::dds::Participant participant(
        jig::dds::ParticipantOptions::FromEnv(domain, "jig:" + operator_name));
    jig::client::Printer::Sink sink;
    if (interactive) {
      sink = [](const std::string& line) {
        std::lock_guard<std::mutex> lock(g_pending_mutex);
        g_pending.push_back(line);
        const char c = 'e';
        [[maybe_unused]] auto n = write(g_wake[1], &c, 1);
      };
    }
    jig::client::Printer printer(json, sink);
    jig::client::Printer* events = &printer;
    jig::dds::FixtureSession session(
        participant, author, [events](const jig::dds::SessionEvent& e) { events->Event(e); });
    jig::client::Client client(session, printer);
    jig::dds::PlanClient plans(participant,
                               [events](const jig::plan::PlanResult& r) { events->PlanEvent(r); });
    std::optional<jig::robot::RobotModel> model;
    if (robot_path.empty()) {
      const char* env = std::getenv("JIG_ROBOT");
      robot_path = env && *env ? env : JIG_DEFAULT_ROBOT;
    }
    try {
      model = jig::robot::RobotModel::FromUrdfFile(robot_path);
    } catch (const std::exception& e) {
      std::cerr << "jig: plan previews are off: " << e.what() << "\n";
    }
    client.SetPlanning(&plans, model ? &*model : nullptr);
    jig::dds::ExecutorClient executor(
        participant, operator_name,
        [events](const jig::dds::ExecutorEventView& e) { events->ExecutorEvent(e); });
    client.SetExecutor(&executor);
    jig::dds::ChatChannel chat(participant, operator_name, author.session,
                               [events](const jig::dds::ChatLine& l) { events->ChatEvent(l); });
    client.SetChat(&chat);
    client.SetInterrupt(&g_stop);
    if (interactive) {
      status = RunInteractive(client, operator_name + "@" + std::to_string(domain) + "> ");
    } else if (script.empty() || script == "-") {
      status = RunScript(client, std::cin);
    } else {
      status = RunScript(client, script_file);
    }
    // Peers that were running when we started need a moment to discover us; a
    // short script that left at once would take its edits with it. Then let
    // every matched peer acknowledge our last writes.
    const auto discovery_window = std::chrono::milliseconds(1500);
    while (!g_stop && std::chrono::steady_clock::now() - started < discovery_window) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    session.Flush(std::chrono::milliseconds(3000));
    chat.Flush(std::chrono::milliseconds(3000));
  } catch (const std::exception& e) {
    std::cerr << "jig: " << e.what() << "\n";
    return 3;
  }
  return status;
}
