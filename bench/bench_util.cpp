#include "bench_util.h"

#include <fmt/format.h>
#include <jig/core/cli.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace jig::bench {

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

long RssKb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  }
  return 0;
}

double RoundTo(double value, int digits) {
  const double scale = std::pow(10.0, digits);
  // Dividing by a power of ten gives the double nearest the decimal; multiplying
  // by 0.1 would not.
  return std::round(value * scale) / scale;
}

std::uint64_t RandomSession() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ static_cast<std::uint64_t>(getpid());
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (values[hi] - values[lo]) * (pos - static_cast<double>(lo));
}

std::string HashHex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteFileAtomic(const std::string& path, const std::string& text) {
  WriteFile(path + ".tmp", text);
  std::filesystem::rename(path + ".tmp", path);
}

bool FileExists(const std::string& path) { return std::filesystem::exists(path); }

std::string Tail(const std::string& path, std::size_t max_chars) {
  const std::string text = ReadFile(path);
  return text.size() <= max_chars ? text : text.substr(text.size() - max_chars);
}

TempDir::TempDir(const std::string& prefix) {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/" + prefix + "-XXXXXX";
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (mkdtemp(buf.data()) == nullptr) {
    throw std::runtime_error("cannot create a temporary folder " + pattern);
  }
  path_ = buf.data();
}

TempDir::~TempDir() {
  if (keep_) return;
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

namespace {

std::string SelfPath() {
  // Resolved once in the parent: the children must run this very binary even if
  // the build replaces the file meanwhile.
  static const std::string path = std::filesystem::read_symlink("/proc/self/exe").string();
  return path;
}

}  // namespace

Child::Child(const std::string& name, const std::vector<std::string>& args, const std::string& log)
    : name_(name),
      process_(
          [&args] {
            std::vector<std::string> argv{SelfPath()};
            argv.insert(argv.end(), args.begin(), args.end());
            return argv;
          }(),
          log) {}

std::string WaitAll(std::vector<Child*> children, std::chrono::steady_clock::time_point deadline) {
  std::string failure;
  for (;;) {
    bool running = false;
    for (Child* c : children) {
      std::optional<int> rc = c->Wait(std::chrono::milliseconds(0));
      if (!rc) {
        running = true;
      } else if (*rc != 0 && failure.empty()) {
        failure = c->name() + " exited with status " + std::to_string(*rc) + "; its log ends:\n" +
                  Tail(c->log());
      }
    }
    // One failed child dooms the phase: stop the others rather than wait for their timeouts.
    const bool give_up =
        !failure.empty() || Interrupted() || std::chrono::steady_clock::now() >= deadline;
    if (!running) return failure;
    if (give_up) {
      if (failure.empty()) {
        for (Child* c : children) {
          if (!c->Wait(std::chrono::milliseconds(0))) {
            failure =
                (Interrupted() ? "interrupted while waiting for " : "timed out waiting for ") +
                c->name() + "; its log ends:\n" + Tail(c->log());
            break;
          }
        }
      }
      for (Child* c : children) c->Kill();
      return failure;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void DieWithParent() {
  const pid_t parent = getppid();
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  // The parent may have died before prctl took effect.
  if (getppid() != parent) _exit(3);
}

namespace {
std::atomic<bool> g_interrupted{false};
void OnSignal(int) { g_interrupted = true; }
}  // namespace

void CatchInterrupts() {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

bool Interrupted() { return g_interrupted; }

int RunBenchmark(CLI::App& app, int argc, char** argv, const std::function<std::string()>& role,
                 const std::function<int()>& parent, const std::function<int()>& child) {
  if (const auto status = core::ParseCommandLine(app, argc, argv)) return *status;
  const std::string who = role();
  try {
    if (who.empty()) {
      CatchInterrupts();
      return parent();
    }
    DieWithParent();
    return child();
  } catch (const std::exception& e) {
    std::cerr << app.get_name() << (who.empty() ? "" : " " + who) << ": " << e.what() << "\n";
    return 1;
  }
}

int RunMain(const char* name, int (*main)(int, char**), int argc, char** argv) {
  try {
    return main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  }
}

nlohmann::ordered_json LastJsonObjectOf(const std::string& command) {
  FILE* p = popen(command.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run " + command);
  nlohmann::ordered_json summary;
  char buf[8192];
  while (fgets(buf, sizeof buf, p)) {
    nlohmann::ordered_json j =
        nlohmann::ordered_json::parse(buf, nullptr, /*allow_exceptions=*/false);
    if (j.is_object()) {
      summary = std::move(j);
    } else {
      std::cerr << buf;
    }
  }
  pclose(p);
  return summary;
}

}  // namespace jig::bench
