#include "harness.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace jig::testing {

int TestDomain() {
  const char* d = std::getenv("JIG_TEST_DOMAIN");
  if (!d) throw std::runtime_error("JIG_TEST_DOMAIN is not set (run the test through ctest)");
  return std::atoi(d);
}

std::string TestDir(const std::string& name) {
  std::filesystem::path dir = std::filesystem::path(JIG_TEST_WORK_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string Bin(const std::string& name) { return std::string(JIG_BIN_DIR) + "/" + name; }

Process::Process(const std::vector<std::string>& args, const std::string& log,
                 const std::map<std::string, std::string>& env)
    : log_(log) {
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    std::string kv = *e;
    if (!env.count(kv.substr(0, kv.find('=')))) env_strings.push_back(kv);
  }
  for (const auto& [k, v] : env) env_strings.push_back(k + "=" + v);
  std::vector<char*> argv, envp;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const auto& e : env_strings) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0]);
}

Process::Process(Process&& other) noexcept
    : pid_(other.pid_), status_(other.status_), log_(std::move(other.log_)) {
  other.pid_ = -1;
}

Process::~Process() {
  if (pid_ > 0 && !status_) {
    kill(pid_, SIGKILL);
    int st = 0;
    waitpid(pid_, &st, 0);
  }
}

std::optional<int> Process::Wait(std::chrono::milliseconds timeout) {
  if (status_) return status_;
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int st = 0;
    pid_t r = waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      return status_;
    }
    if (std::chrono::steady_clock::now() > until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void Process::Signal(int sig) {
  if (pid_ > 0 && !status_) kill(pid_, sig);
}

bool Process::running() { return !Wait(std::chrono::milliseconds(0)).has_value(); }

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool WaitForText(const std::string& path, const std::string& needle,
                 std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (ReadFile(path).find(needle) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

Process StartClient(const std::string& dir, const std::string& name, const std::string& script,
                    const std::string& log_suffix) {
  const std::string script_path = dir + "/" + name + log_suffix + ".jig";
  WriteFile(script_path, script);
  return Process({Bin("jig"), "--operator", name, "--domain", std::to_string(TestDomain()),
                  "--json", "--script", script_path},
                 dir + "/" + name + log_suffix + ".log");
}

std::vector<std::string> JsonLines(const std::string& log) {
  std::vector<std::string> out;
  std::stringstream in(ReadFile(log));
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '{') out.push_back(line);
  }
  return out;
}

std::string Field(const std::string& line, const std::string& key) {
  const std::string needle = "\"" + key + "\":";
  auto pos = line.find(needle);
  if (pos == std::string::npos) return "";
  pos += needle.size();
  if (line[pos] == '"') {
    std::string value;
    for (++pos; pos < line.size() && line[pos] != '"'; ++pos) {
      if (line[pos] == '\\' && pos + 1 < line.size()) ++pos;
      value += line[pos];
    }
    return value;
  }
  auto end = line.find_first_of(",}", pos);
  return line.substr(pos, end - pos);
}

std::vector<std::string> Results(const std::string& log, const std::string& command) {
  std::vector<std::string> out;
  for (const auto& l : JsonLines(log)) {
    if (Field(l, "type") == "result" && Field(l, "command") == command) out.push_back(l);
  }
  return out;
}

std::vector<std::string> Events(const std::string& log, const std::string& event) {
  std::vector<std::string> out;
  for (const auto& l : JsonLines(log)) {
    if (Field(l, "type") == "event" && Field(l, "event") == event) out.push_back(l);
  }
  return out;
}

}  // namespace jig::testing
