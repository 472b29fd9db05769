#include "jig/core/cli.h"

#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <stdexcept>

namespace jig::core {
namespace {

std::atomic<bool>* g_stop_flag = nullptr;

void OnStopSignal(int) {
  if (g_stop_flag) *g_stop_flag = true;
}

}  // namespace

bool ArgReader::Next() {
  if (++index_ >= argc_) return false;
  option_ = argv_[index_];
  return true;
}

std::string ArgReader::Value() {
  if (index_ + 1 >= argc_) throw std::invalid_argument("option " + option_ + " needs a value");
  return argv_[++index_];
}

void ArgReader::Unknown() const { throw std::invalid_argument("unknown option '" + option_ + "'"); }

void StopOnSignals(std::atomic<bool>* flag) {
  g_stop_flag = flag;
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::pair<std::string, Pose> ParseNamedPose(const std::string& option, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument(option + " needs OBJECT=\"x y z roll pitch yaw\" (got '" + text + "')");
  }
  return {text.substr(0, eq), Pose::Parse(text.substr(eq + 1))};
}

std::string ExecutableDir() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  const std::string path(buf, static_cast<std::size_t>(n));
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

}  // namespace jig::core
