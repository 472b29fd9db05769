#include "jig/core/cli.h"

#include <signal.h>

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

}  // namespace jig::core
