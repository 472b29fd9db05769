#include "processes.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace jig::mission {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

void OnStopSignal(int sig) { g_stop_signal = sig; }

}  // namespace

void CatchStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int StopSignal() { return g_stop_signal; }

Process::Process(std::string name, const std::vector<std::string>& argv, const std::string& log,
                 std::function<void(const std::string&)> on_line)
    : name_(std::move(name)), log_(log) {
  int fds[2] = {-1, -1};
  if (on_line && pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0)
    throw std::runtime_error("cannot write the log '" + log + "': " + std::strerror(errno));
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  if (pid_ == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    const int out = on_line ? fds[1] : log_fd;
    dup2(out, STDOUT_FILENO);
    dup2(out, STDERR_FILENO);
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, STDIN_FILENO);
    execv(args[0], args.data());
    const std::string msg = "cannot run " + argv[0] + ": " + std::strerror(errno) + "\n";
    [[maybe_unused]] auto n = write(STDERR_FILENO, msg.data(), msg.size());
    _exit(127);
  }
  setpgid(pid_, pid_);
  if (on_line) {
    close(fds[1]);
    const int in = fds[0];
    reader_ = std::thread([in, log_fd, on_line] {
      std::string pending;
      char buf[4096];
      ssize_t n;
      while ((n = read(in, buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR)) {
        if (n <= 0) continue;
        [[maybe_unused]] auto w = write(log_fd, buf, static_cast<std::size_t>(n));
        pending.append(buf, static_cast<std::size_t>(n));
        std::size_t nl;
        while ((nl = pending.find('\n')) != std::string::npos) {
          on_line(pending.substr(0, nl));
          pending.erase(0, nl + 1);
        }
      }
      if (!pending.empty()) on_line(pending);
      close(in);
      close(log_fd);
    });
  } else {
    close(log_fd);
  }
}

Process::~Process() {
  Stop();
  if (reader_.joinable()) reader_.join();
}

std::optional<int> Process::Poll() {
  if (status_ || pid_ <= 0) return status_;
  int st = 0;
  const pid_t r = waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    // Whatever it left in its group (it should have none) goes with it.
    kill(-pid_, SIGKILL);
    if (reader_.joinable()) reader_.join();
  }
  return status_;
}

void Process::Terminate() {
  if (pid_ > 0 && !Poll()) kill(-pid_, SIGTERM);
}

void Process::Stop(int grace_ms) {
  if (pid_ <= 0 || Poll()) return;
  kill(-pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(grace_ms);
  while (!Poll() && std::chrono::steady_clock::now() < deadline) usleep(20000);
  if (!Poll()) {
    kill(-pid_, SIGKILL);
    int st = 0;
    waitpid(pid_, &st, 0);
    status_ = 128 + SIGKILL;
  }
  if (reader_.joinable()) reader_.join();
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace jig::mission
