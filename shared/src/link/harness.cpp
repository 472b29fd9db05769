#include <fcntl.h>
#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <jig/link/harness.h>
#include <sched.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace jig::link {

namespace {

// fmt writes 100 as "100" (printf's %g would write 1e+02).
std::string Num(double value) { return fmt::format("{}", value); }

constexpr const char* kRobotAddress = "10.77.0.1";
constexpr const char* kOperatorAddress = "10.77.0.2";

int Index(Side side) { return side == Side::kRobot ? 0 : 1; }

std::string Ms(double seconds) { return Num(std::round(seconds * 1e6) / 1e3); }

// tbf parameters: a burst of two full-size packets at least, and a queue of 2 s
// of traffic (a router's buffer; beyond it packets are dropped as on a real link).
std::vector<std::string> TbfArgs(double rate_bps) {
  const double bytes_per_s = rate_bps / 8;
  const auto burst = static_cast<long long>(std::max(3200.0, bytes_per_s / 100));
  const auto limit = static_cast<long long>(std::max(2.0 * burst, bytes_per_s * 2));
  return {"tbf",
          "rate",
          fmt::format("{}bit", static_cast<long long>(rate_bps)),
          "burst",
          std::to_string(burst),
          "limit",
          std::to_string(limit)};
}

void Check(const std::vector<std::string>& args) {
  std::string output;
  if (RunTool(args, &output) != 0) {
    throw std::runtime_error(
        fmt::format("'{}' failed: {}", core::Join(args, " "), core::Trim(output)));
  }
}

std::vector<std::string> In(const std::string& ns, std::vector<std::string> args) {
  args.insert(args.begin(), {"ip", "netns", "exec", ns});
  return args;
}

}  // namespace

Shaper ParseShaper(const std::string& text) {
  if (text == "auto") return Shaper::kAuto;
  if (text == "netem") return Shaper::kNetem;
  if (text == "delay-line") return Shaper::kDelayLine;
  throw std::invalid_argument("--shaper must be auto, netem or delay-line (got '" + text + "')");
}

bool ParseGateway(const std::string& text) {
  if (text == "on") return true;
  if (text == "off") return false;
  throw std::invalid_argument("--gateway must be on or off (got '" + text + "')");
}

std::string ShaperName(Shaper shaper) {
  switch (shaper) {
    case Shaper::kAuto:
      return "auto";
    case Shaper::kNetem:
      return "netem";
    case Shaper::kDelayLine:
      return "delay-line";
  }
  return "?";
}

int RunTool(const std::vector<std::string>& args, std::string* output) {
  int pipe_fds[2];
  if (pipe2(pipe_fds, O_CLOEXEC) != 0) return -1;
  const pid_t pid = fork();
  if (pid < 0) {
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    return -1;
  }
  if (pid == 0) {
    dup2(pipe_fds[1], 1);
    dup2(pipe_fds[1], 2);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "cannot run %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  close(pipe_fds[1]);
  std::string text;
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(pipe_fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  close(pipe_fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (output) *output = text;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string NamespacesUnavailable() {
  if (geteuid() != 0) {
    return "network namespaces need root (CAP_SYS_ADMIN and CAP_NET_ADMIN); run as root";
  }
  std::string output;
  if (RunTool({"ip", "-V"}, &output) != 0) return "the 'ip' tool (iproute2) is missing";
  if (RunTool({"tc", "-V"}, &output) != 0) return "the 'tc' tool (iproute2) is missing";
  return "";
}

std::vector<std::string> RemoveStaleNamespaces() {
  std::vector<std::string> removed;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/run/netns", ec)) {
    const std::string name = entry.path().filename().string();
    for (const std::string suffix : {"-robot", "-operator"}) {
      if (name.rfind("jig-", 0) != 0 || name.size() <= 4 + suffix.size() ||
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
        continue;
      }
      const std::string tag = name.substr(4, name.size() - 4 - suffix.size());
      if (tag.empty() || !std::all_of(tag.begin(), tag.end(), ::isdigit)) continue;
      const pid_t pid = static_cast<pid_t>(std::stol(tag));
      if (kill(pid, 0) == 0 || errno != ESRCH) continue;
      if (RunTool({"ip", "netns", "del", name}) == 0) removed.push_back(name);
    }
  }
  return removed;
}

LinkHarness::LinkHarness(const HarnessOptions& options)
    : profile_(options.profile), tag_(options.tag), on_change_(options.on_change) {
  if (tag_.empty()) tag_ = std::to_string(getpid());
  if (tag_.size() > 8 || !std::all_of(tag_.begin(), tag_.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
      })) {
    throw std::invalid_argument(
        fmt::format("link tag must be 1-8 lowercase letters and digits (got '{}')", tag_));
  }
  if (profile_.states.empty()) {
    throw std::invalid_argument("link profile '" + profile_.name + "' has no state");
  }
  for (const auto& s : profile_.states) {
    if (!(s.rate_bps >= 0) || !(s.delay_s >= 0) || !(s.loss >= 0 && s.loss <= 1)) {
      throw std::invalid_argument(
          fmt::format("link profile '{}' has a negative rate or delay or a loss outside 0..1 "
                      "(got {} bit/s, {} s, {})",
                      profile_.name, s.rate_bps, s.delay_s, s.loss));
    }
  }
  if (profile_.alternating() && !(profile_.period_s > 0)) {
    throw std::invalid_argument(
        fmt::format("link profile '{}' alternates but its period is not positive (got {} s)",
                    profile_.name, profile_.period_s));
  }
  if (const std::string why = NamespacesUnavailable(); !why.empty()) {
    throw std::runtime_error(why);
  }
  ns_[0] = "jig-" + tag_ + "-robot";
  ns_[1] = "jig-" + tag_ + "-operator";
  address_[0] = kRobotAddress;
  address_[1] = kOperatorAddress;
  veth_[0] = "jr" + tag_;
  veth_[1] = "jo" + tag_;
  tun_[0] = "jtr" + tag_;
  tun_[1] = "jto" + tag_;
  try {
    for (const auto& ns : ns_) {
      std::string output;
      if (RunTool({"ip", "netns", "add", ns}, &output) != 0) {
        throw std::runtime_error(
            fmt::format("cannot create network namespace {}: {}", ns, core::Trim(output)));
      }
      created_.push_back(ns);
    }
    Check({"ip", "link", "add", veth_[0], "netns", ns_[0], "type", "veth", "peer", "name", veth_[1],
           "netns", ns_[1]});
    for (int i = 0; i < 2; ++i) {
      Check({"ip", "-n", ns_[i], "addr", "add", address_[i] + "/24", "dev", veth_[i]});
      Check({"ip", "-n", ns_[i], "link", "set", "lo", "up"});
      Check({"ip", "-n", ns_[i], "link", "set", veth_[i], "up"});
      // IPv6's own chatter (router solicitations, MLD) would cross the link and count.
      Check(In(ns_[i], {"sysctl", "-qw", "net.ipv6.conf.all.disable_ipv6=1"}));
    }
    // Processes started before both ends have a carrier would find no usable address
    // (Fast DDS leaves out interfaces that are not running).
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (int i = 0; i < 2; ++i) {
      std::string state;
      while (RunTool({"ip", "-n", ns_[i], "-o", "link", "show", "dev", veth_[i]}, &state) == 0 &&
             state.find("state UP") == std::string::npos) {
        if (std::chrono::steady_clock::now() > until) {
          throw std::runtime_error("the veth pair did not come up: " + core::Trim(state));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    const bool shaped = profile_.shaped();
    std::string probe;
    const bool has_netem =
        shaped &&
        RunTool(In(ns_[0], {"tc", "qdisc", "add", "dev", "lo", "root", "netem", "delay", "1ms"}),
                &probe) == 0;
    if (has_netem) RunTool(In(ns_[0], {"tc", "qdisc", "del", "dev", "lo", "root"}));
    if (!shaped) {
      shaper_ = Shaper::kAuto;
      shaper_reason_ = "unshaped";
    } else if (options.shaper == Shaper::kNetem && !has_netem) {
      throw std::runtime_error(fmt::format(
          "--shaper netem: this kernel has no netem ({}); use --shaper delay-line or auto",
          core::Trim(probe)));
    } else if (options.shaper == Shaper::kDelayLine || !has_netem) {
      shaper_ = Shaper::kDelayLine;
      shaper_reason_ =
          options.shaper == Shaper::kDelayLine ? "asked for" : "this kernel has no netem";
    } else {
      shaper_ = Shaper::kNetem;
      shaper_reason_ = options.shaper == Shaper::kNetem ? "asked for" : "the kernel has netem";
    }
    if (shaper_ == Shaper::kDelayLine) {
      std::vector<int> fds;
      try {
        for (int i = 0; i < 2; ++i) fds.push_back(DelayLine::OpenTun(ns_[i], tun_[i]));
      } catch (...) {
        for (int fd : fds) close(fd);
        throw;
      }
      for (int i = 0; i < 2; ++i) {
        Check({"ip", "-n", ns_[i], "link", "set", tun_[i], "up"});
        // Packets re-enter through the TUN device while their source lies behind the veth.
        Check(In(ns_[i], {"sysctl", "-qw", "net.ipv4.conf.all.rp_filter=0",
                          "net.ipv4.conf." + tun_[i] + ".rp_filter=0"}));
        Check(In(ns_[i], {"tc", "qdisc", "add", "dev", veth_[i], "clsact"}));
        Check(In(ns_[i], {"tc", "filter", "add", "dev", veth_[i], "ingress", "protocol", "ip",
                          "u32", "match", "u32", "0", "0", "action", "mirred", "egress", "redirect",
                          "dev", tun_[i]}));
      }
      delay_line_ = std::make_unique<DelayLine>(std::move(fds), profile_.states[0]);
    }
    Apply(profile_.states[0], true);
    changed_at_ = std::chrono::steady_clock::now();
    if (profile_.alternating()) alternator_ = std::thread([this] { Alternate(); });
    if (!options.bridge.empty()) StartBridges(options);
  } catch (...) {
    Remove();
    throw;
  }
}

LinkHarness::~LinkHarness() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (alternator_.joinable()) alternator_.join();
  Remove();
}

int LinkDomainFor(int domain) {
  return domain == core::kMaxDomainId ? domain - 1 : core::kMaxDomainId;
}

void LinkHarness::StartBridges(const HarnessOptions& options) {
  bridge_ = options.bridge;
  link_domain_ = LinkDomainFor(options.domain);
  for (int i = 0; i < 2; ++i) {
    const Side side = i == 0 ? Side::kRobot : Side::kOperator;
    std::vector<std::string> args = {bridge_,
                                     "--side",
                                     i == 0 ? "robot" : "operator",
                                     "--domain",
                                     std::to_string(options.domain),
                                     "--link-domain",
                                     std::to_string(link_domain_),
                                     "--profile",
                                     profile_.name,
                                     "--address",
                                     address_[i],
                                     "--peer",
                                     address_[1 - i]};
    if (!options.bridge_log_dir.empty()) {
      // The shell only redirects: exec leaves the bridge with the shell's process id.
      std::string line = "exec";
      for (const auto& a : args) line += " '" + a + "'";
      line += " >> '" + options.bridge_log_dir + "/bridge-" + (i == 0 ? "robot" : "operator") +
              ".log' 2>&1";
      args = {"sh", "-c", line};
    }
    bridges_.push_back(Spawn(Command(side, args), {}, true));
  }
}

void LinkHarness::StopBridges() {
  for (pid_t pid : bridges_) kill(-pid, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (pid_t pid : bridges_) {
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > until) {
        kill(-pid, SIGKILL);
        waitpid(pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  bridges_.clear();
}

void LinkHarness::Remove() {
  StopBridges();
  delay_line_.reset();
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) {
    // Deleting a namespace deletes its veth end, qdiscs and filters with it.
    RunTool({"ip", "netns", "del", *it});
  }
  created_.clear();
}

void LinkHarness::Apply(const LinkState& state, bool first) {
  const std::string verb = first ? "add" : "replace";
  for (int i = 0; i < 2; ++i) {
    const std::string& dev = veth_[i];
    if (shaper_ == Shaper::kNetem) {
      std::vector<std::string> netem = {"tc",
                                        "qdisc",
                                        verb,
                                        "dev",
                                        dev,
                                        "root",
                                        "handle",
                                        "1:",
                                        "netem",
                                        "delay",
                                        Ms(state.delay_s) + "ms"};
      if (state.loss > 0) {
        netem.insert(netem.end(), {"loss", Num(state.loss * 100) + "%"});
      }
      Check(In(ns_[i], netem));
      if (state.rate_bps > 0) {
        auto tbf = std::vector<std::string>{"tc",     "qdisc", verb,     "dev", dev,
                                            "parent", "1:",    "handle", "2:"};
        for (auto& a : TbfArgs(state.rate_bps)) tbf.push_back(a);
        Check(In(ns_[i], tbf));
      }
    } else if (shaper_ == Shaper::kDelayLine) {
      if (state.rate_bps > 0) {
        auto tbf = std::vector<std::string>{"tc", "qdisc", "replace", "dev", dev, "root"};
        for (auto& a : TbfArgs(state.rate_bps)) tbf.push_back(a);
        Check(In(ns_[i], tbf));
      } else if (!first) {
        RunTool(In(ns_[i], {"tc", "qdisc", "del", "dev", dev, "root"}));
      }
    }
  }
  if (delay_line_) delay_line_->Set(state);
}

void LinkHarness::Alternate() {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(profile_.period_s));
  while (!stop_) {
    if (wake_.wait_until(lock, changed_at_ + period, [this] { return stop_; })) break;
    state_index_ = (state_index_ + 1) % profile_.states.size();
    const LinkState next = profile_.states[state_index_];
    lock.unlock();
    try {
      Apply(next, false);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "jig-link: cannot change the link's state: %s\n", e.what());
    }
    lock.lock();
    changed_at_ = std::chrono::steady_clock::now();
    if (on_change_) {
      lock.unlock();
      on_change_(next);
      lock.lock();
    }
  }
}

const std::string& LinkHarness::ns(Side side) const { return ns_[Index(side)]; }
const std::string& LinkHarness::address(Side side) const { return address_[Index(side)]; }

LinkState LinkHarness::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return profile_.states[state_index_];
}

std::chrono::steady_clock::time_point LinkHarness::changed_at() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return changed_at_;
}

std::map<std::string, std::string> LinkHarness::Environment(Side side) const {
  const int i = Index(side);
  if (gateway()) {
    // The side's bridge crosses the link: its processes stay on their loopback (UDP only,
    // never shared memory, which both namespaces share).
    return {
        {"JIG_DDS_INTERFACES", "127.0.0.1"},
        {"JIG_DDS_PEERS", "127.0.0.1"},
        {"JIG_DDS_TRANSPORT", "udp"},
        {"JIG_LINK_PROFILE", profile_.name},
        {"JIG_LINK_SIDE", side == Side::kRobot ? "robot" : "operator"},
        {"JIG_LINK_GATEWAY", "1"},
        {"JIG_LINK_ROBOT_NS", ns_[0]},
        {"JIG_LINK_OPERATOR_NS", ns_[1]},
        {"JIG_LINK_ROBOT_ADDRESS", address_[0]},
        {"JIG_LINK_OPERATOR_ADDRESS", address_[1]},
        {"JIG_LINK_SHAPER", profile_.shaped() ? ShaperName(shaper_) : "none"},
    };
  }
  return {
      {"JIG_DDS_INTERFACES", address_[i]},
      // A side's own address too: its services find each other through it.
      {"JIG_DDS_PEERS", address_[i] + "," + address_[1 - i]},
      {"JIG_DDS_TRANSPORT", "udp"},
      {"JIG_LINK_PROFILE", profile_.name},
      {"JIG_LINK_SIDE", side == Side::kRobot ? "robot" : "operator"},
      {"JIG_LINK_ROBOT_NS", ns_[0]},
      {"JIG_LINK_OPERATOR_NS", ns_[1]},
      {"JIG_LINK_ROBOT_ADDRESS", address_[0]},
      {"JIG_LINK_OPERATOR_ADDRESS", address_[1]},
      {"JIG_LINK_SHAPER", profile_.shaped() ? ShaperName(shaper_) : "none"},
  };
}

std::vector<std::string> LinkHarness::Command(Side side,
                                              const std::vector<std::string>& args) const {
  // A full path: callers may start it with execv, which does not search PATH.
  std::string ip = "ip";
  const char* path = std::getenv("PATH");
  for (const auto& dir : core::Split(std::string(path ? path : "") + ":/usr/sbin:/sbin", ':')) {
    if (!dir.empty() && access((dir + "/ip").c_str(), X_OK) == 0) {
      ip = dir + "/ip";
      break;
    }
  }
  std::vector<std::string> command = {ip, "netns", "exec", ns(side)};
  command.insert(command.end(), args.begin(), args.end());
  return command;
}

pid_t Spawn(const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
            bool own_group) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(fmt::format("cannot fork: {}", std::strerror(errno)));
  if (pid == 0) {
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    if (own_group) setpgid(0, 0);
    for (const auto& [key, value] : env) setenv(key.c_str(), value.c_str(), 1);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "jig-link: cannot run %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  if (own_group) setpgid(pid, pid);
  return pid;
}

DelayLineCounters LinkHarness::Delivered(Side side) const {
  return delay_line_ ? delay_line_->counters(Index(side)) : DelayLineCounters{};
}

int SocketInNamespace(const std::string& ns, int type) {
  int fd = -1;
  // setns changes only the calling thread's namespace: a short-lived thread keeps
  // the caller where it is, and the socket keeps the namespace it was made in.
  std::thread([&] {
    const int nsfd = open(("/run/netns/" + ns).c_str(), O_RDONLY | O_CLOEXEC);
    if (nsfd >= 0 && setns(nsfd, CLONE_NEWNET) == 0) fd = socket(AF_INET, type, 0);
    if (nsfd >= 0) close(nsfd);
  }).join();
  return fd;
}

}  // namespace jig::link
