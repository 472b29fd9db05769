#pragma once

#include <jig/link/harness.h>
#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

namespace jig::bench {

/** A process run in one of a shaped link's namespaces, in its own process group, its
 * output appended to `log`. Stopped (the group signalled with `stop_signal`, then
 * SIGKILL after 10 s) by Stop() or when destroyed. */
class LinkProcess {
 public:
  /** @throws std::runtime_error when the process cannot be started. */
  LinkProcess(const link::LinkHarness& link, link::Side side, const std::vector<std::string>& args,
              const std::map<std::string, std::string>& env, const std::string& log,
              int stop_signal);
  ~LinkProcess();
  LinkProcess(const LinkProcess&) = delete;
  LinkProcess& operator=(const LinkProcess&) = delete;

  /** Stops the group and reaps the process; returns at once if it already exited. */
  void Stop();
  /** Whether the process has exited (and it is reaped). */
  bool Exited();
  const std::string& log() const { return log_; }

 private:
  pid_t pid_ = -1;
  int stop_signal_;
  std::string log_;
};

}  // namespace jig::bench
