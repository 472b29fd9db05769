#pragma once

#include <jig/link/profile.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace jig::link {

/** Packets and bytes that one direction of a delay line saw. */
struct DelayLineCounters {
  std::uint64_t packets = 0;  ///< passed on
  std::uint64_t bytes = 0;    ///< passed on (IP packets, headers included)
  std::uint64_t dropped = 0;  ///< lost on purpose, or beyond the queue's size
};

/** A packet-level delay line for kernels without netem: each of its TUN devices
 * receives the IP packets that arrived for its network namespace (redirected to it
 * by a tc filter); the line holds every packet for the direction's delay, drops
 * the direction's fraction at random, and writes the rest back into the same TUN
 * device, from where the kernel delivers them. Order within a direction is kept. */
class DelayLine {
 public:
  /** Creates (and sets up) TUN device `name` in network namespace `netns` (a name in
   * /run/netns) and returns its file descriptor.
   * @throws std::runtime_error with the system's reason. */
  static int OpenTun(const std::string& netns, const std::string& name);

  /** Takes ownership of `fds`: one TUN descriptor a direction. Starts its thread. */
  explicit DelayLine(std::vector<int> fds, const LinkState& state, unsigned seed = 0);
  ~DelayLine();
  DelayLine(const DelayLine&) = delete;
  DelayLine& operator=(const DelayLine&) = delete;

  /** Delay and loss of packets that arrive from now on (every direction). */
  void Set(const LinkState& state);
  DelayLineCounters counters(std::size_t direction) const;

 private:
  struct Packet {
    std::chrono::steady_clock::time_point release;
    std::vector<std::uint8_t> data;
  };
  void Run();

  std::vector<int> fds_;
  int wake_[2] = {-1, -1};
  mutable std::mutex mutex_;
  LinkState state_;
  std::vector<std::deque<Packet>> queues_;
  std::vector<std::size_t> queued_bytes_;
  std::vector<DelayLineCounters> counters_;
  unsigned seed_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace jig::link
