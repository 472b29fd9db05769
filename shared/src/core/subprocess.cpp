#include <fcntl.h>
#include <jig/core/subprocess.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace jig::core {

struct Subprocess::State {
  pid_t pid = -1;
  bool own_group = false;
  std::optional<int> status;
  std::string log;
  std::thread reader;

  void Send(int sig) const { kill(own_group ? -pid : pid, sig); }
  void Reaped(int st) {
    status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    // Whatever it left in its group (it should have left none) goes with it.
    if (own_group) kill(-pid, SIGKILL);
    if (reader.joinable()) reader.join();
  }
};

namespace {

// Forwards a pipe to the log and, a line at a time, to `on_line` until the
// child and everything it started have closed their ends.
void ReadLines(int in, int log_fd, const std::function<void(const std::string&)>& on_line) {
  std::string pending;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(in, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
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
}

void CloseBoth(int fds[2]) {
  for (int i = 0; i < 2; ++i) {
    if (fds[i] >= 0) close(fds[i]);
    fds[i] = -1;
  }
}

}  // namespace

Subprocess::Subprocess(const std::vector<std::string>& argv, const std::string& log,
                       SubprocessOptions options)
    : state_(std::make_unique<State>()) {
  if (argv.empty()) throw std::invalid_argument("a subprocess needs a program to run");
  const std::string& path = argv[0];
  state_->log = log;
  state_->own_group = options.own_group;
  const auto fail = [&path](const std::string& why) {
    return std::runtime_error("cannot start " + path + ": " + why);
  };

  // Everything the child needs is made before fork: between fork and exec only
  // async-signal-safe calls are allowed (other threads may hold locks).
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    if (!options.env.count(kv.substr(0, kv.find('=')))) env_strings.push_back(kv);
  }
  for (const auto& [k, v] : options.env) env_strings.push_back(k + "=" + v);
  std::vector<char*> args, envp;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  for (const auto& e : env_strings) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);

  const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0) throw fail("cannot write the log '" + log + "': " + std::strerror(errno));
  int out[2] = {-1, -1};    // the output pipe, with on_line
  int error[2] = {-1, -1};  // the child's errno if exec fails; closed by a successful exec
  if ((options.on_line && pipe2(out, O_CLOEXEC) != 0) || pipe2(error, O_CLOEXEC) != 0) {
    const int e = errno;
    CloseBoth(out);
    close(log_fd);
    throw fail(std::string("pipe: ") + std::strerror(e));
  }
  const pid_t parent = getpid();
  const int death_signal = options.parent_death_signal;
  const bool own_group = options.own_group;
  const int out_fd = options.on_line ? out[1] : log_fd;
  const pid_t pid = fork();
  if (pid == 0) {
    if (own_group) setpgid(0, 0);
    if (death_signal != 0) {
      prctl(PR_SET_PDEATHSIG, death_signal);
      // The parent may have died before prctl took effect.
      if (getppid() != parent) _exit(127);
    }
    dup2(out_fd, STDOUT_FILENO);
    dup2(out_fd, STDERR_FILENO);
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, STDIN_FILENO);
    execve(args[0], args.data(), envp.data());
    const int e = errno;
    [[maybe_unused]] auto n = write(error[1], &e, sizeof e);
    _exit(127);
  }
  const int fork_errno = errno;
  close(error[1]);
  if (out[1] >= 0) close(out[1]);
  if (pid < 0) {
    close(error[0]);
    if (out[0] >= 0) close(out[0]);
    close(log_fd);
    throw fail(std::string("fork: ") + std::strerror(fork_errno));
  }
  // Both sides set the group, so it exists before either signals it.
  if (own_group) setpgid(pid, pid);
  int exec_errno = 0;
  ssize_t n;
  while ((n = read(error[0], &exec_errno, sizeof exec_errno)) < 0 && errno == EINTR) {
  }
  close(error[0]);
  if (n == sizeof exec_errno) {
    int st = 0;
    waitpid(pid, &st, 0);
    if (out[0] >= 0) close(out[0]);
    close(log_fd);
    throw fail(std::strerror(exec_errno));
  }
  state_->pid = pid;
  if (options.on_line) {
    state_->reader = std::thread(ReadLines, out[0], log_fd, std::move(options.on_line));
  } else {
    close(log_fd);
  }
}

Subprocess::~Subprocess() {
  if (state_) Kill();
}

Subprocess::Subprocess(Subprocess&& other) noexcept = default;

Subprocess& Subprocess::operator=(Subprocess&& other) noexcept {
  if (this != &other) {
    if (state_) Kill();
    state_ = std::move(other.state_);
  }
  return *this;
}

std::optional<int> Subprocess::Poll() {
  State& s = *state_;
  if (s.status || s.pid <= 0) return s.status;
  int st = 0;
  if (waitpid(s.pid, &st, WNOHANG) == s.pid) s.Reaped(st);
  return s.status;
}

std::optional<int> Subprocess::Wait(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (const auto status = Poll()) return status;
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void Subprocess::Signal(int sig) {
  if (!Poll()) state_->Send(sig);
}

void Subprocess::Kill() {
  State& s = *state_;
  if (s.pid <= 0 || Poll()) return;
  s.Send(SIGKILL);
  int st = 0;
  while (waitpid(s.pid, &st, 0) < 0 && errno == EINTR) {
  }
  s.Reaped(st);
}

void Subprocess::Stop(std::chrono::milliseconds grace) {
  Signal(SIGTERM);
  if (!Wait(grace)) Kill();
}

pid_t Subprocess::pid() const { return state_->pid; }

const std::string& Subprocess::log() const { return state_->log; }

}  // namespace jig::core
