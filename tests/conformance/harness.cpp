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

std::vector<Json> JsonLines(const std::string& log) {
  std::vector<Json> out;
  std::stringstream in(ReadFile(log));
  std::string line;
  while (std::getline(in, line)) {
    Json j = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_object()) out.push_back(std::move(j));
  }
  return out;
}

std::string Field(const Json& object, const std::string& key) {
  const auto it = object.find(key);
  if (it == object.end()) return "";
  return it->is_string() ? it->get<std::string>() : it->dump();
}

std::vector<Json> Results(const std::string& log, const std::string& command) {
  std::vector<Json> out;
  for (auto& l : JsonLines(log)) {
    if (Field(l, "type") == "result" && Field(l, "command") == command) out.push_back(std::move(l));
  }
  return out;
}

std::vector<Json> Events(const std::string& log, const std::string& event) {
  std::vector<Json> out;
  for (auto& l : JsonLines(log)) {
    if (Field(l, "type") == "event" && Field(l, "event") == event) out.push_back(std::move(l));
  }
  return out;
}

bool WaitForResult(const std::string& log, const std::string& command,
                   std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    for (const auto& r : Results(log, command)) {
      if (Field(r, "ok") == "true") return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::vector<std::string> Names(const Json& object, const std::string& key,
                               const std::string& name) {
  std::vector<std::string> out;
  const auto it = object.find(key);
  if (it == object.end() || !it->is_array()) return out;
  for (const auto& item : *it) {
    if (item.is_object()) out.push_back(Field(item, name));
  }
  return out;
}

}  // namespace jig::testing
