#include "link_process.h"

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <thread>

namespace jig::bench {

LinkProcess::LinkProcess(const link::LinkHarness& link, link::Side side,
                         const std::vector<std::string>& args,
                         const std::map<std::string, std::string>& env, const std::string& log,
                         int stop_signal)
    : stop_signal_(stop_signal), log_(log) {
  std::vector<std::string> command = {"sh", "-c", "exec \"$@\" >>'" + log + "' 2>&1", "sh"};
  command.insert(command.end(), args.begin(), args.end());
  pid_ = link::Spawn(link.Command(side, command), env, true);
}

LinkProcess::~LinkProcess() { Stop(); }

void LinkProcess::Stop() {
  if (pid_ <= 0) return;
  kill(-pid_, stop_signal_);
  bool reaped = false;
  for (int i = 0; i < 100; ++i) {
    reaped = reaped || waitpid(pid_, nullptr, WNOHANG) == pid_;
    // The whole group gone, not only its leader: nothing is left in the namespace.
    if (reaped && kill(-pid_, 0) != 0) {
      pid_ = -1;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(-pid_, SIGKILL);
  if (!reaped) waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

bool LinkProcess::Exited() {
  if (pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == pid_) pid_ = -1;
  return pid_ <= 0;
}

}  // namespace jig::bench
