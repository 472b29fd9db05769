#include <jig/execution/pacer.h>
#include <pthread.h>
#include <sched.h>

#include <thread>

namespace jig::execution {

void WaitUntil(std::chrono::steady_clock::time_point deadline, std::chrono::microseconds spin) {
  const auto wake = deadline - spin;
  if (std::chrono::steady_clock::now() < wake) std::this_thread::sleep_until(wake);
  while (std::chrono::steady_clock::now() < deadline) {
  }
}

bool TryRealTimePriority(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
}

}  // namespace jig::execution
