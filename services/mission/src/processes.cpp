#include "processes.h"

#include <signal.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <utility>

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
                 std::function<void(const std::string&)> on_line,
                 std::map<std::string, std::string> env)
    : name_(std::move(name)),
      process_(argv, log,
               {std::move(env), /*own_group=*/true, /*parent_death_signal=*/SIGTERM, on_line}) {}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace jig::mission
