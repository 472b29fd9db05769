#pragma once

#include <fastdds/rtps/transport/TransportDescriptorInterface.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace jig::dds {

/** Bytes and datagrams one participant sent and received on a shaped link (UDP
 * payloads, RTPS headers included), and what its filter saved. */
struct LinkCounters {
  std::atomic<std::uint64_t> tx_bytes{0};
  std::atomic<std::uint64_t> tx_datagrams{0};
  std::atomic<std::uint64_t> rx_bytes{0};
  std::atomic<std::uint64_t> rx_datagrams{0};
  std::atomic<std::uint64_t> dropped_repeats{0};  ///< repeated ACKNACKs and heartbeats not sent
  std::atomic<std::uint64_t> stripped_bytes{0};   ///< statistics submessages not sent
};

/** What goes out of a participant on a shaped link, datagram by datagram:
 *  - Debian's Fast DDS adds a 60-byte statistics submessage to every datagram, which only
 *    Fast DDS' statistics module reads: it is removed. Fast DDS' UDP transport then still
 *    looks 60 bytes before the end for that submessage's id (0x80) and, finding it in what is
 *    left, would write its statistics over the last 56 bytes: such a datagram gets 4-byte
 *    PAD submessages appended until that byte is another.
 *  - A reliable reader repeats a preemptive ACKNACK every 70 ms until the writer's first
 *    heartbeat arrives, and the writer answers each one with a heartbeat; discovery's
 *    endpoints repeat heartbeats every second and answer every ACKNACK, and neither can be
 *    configured in Fast DDS 2.9. Over a round trip of seconds that is dozens of each per
 *    pair of endpoints, all saying the same: a datagram of only ACKNACKs and heartbeats that
 *    repeats what went to the same endpoints within `interval_s` (their counts aside) is
 *    dropped; one that says something new is sent.
 * Everything else passes unchanged. */
class LinkFilter {
 public:
  using Clock = std::chrono::steady_clock;
  explicit LinkFilter(double interval_s);

  /** Writes the datagram to send into `out` (room for `size` bytes) and returns its size;
   * 0: drop it. Thread-safe. */
  std::uint32_t Filter(const std::uint8_t* data, std::uint32_t size, std::uint8_t* out,
                       Clock::time_point now);

 private:
  Clock::duration interval_;
  std::mutex mutex_;
  // Per kind, destination and endpoints: what was last sent, and when.
  std::map<std::string, std::pair<std::string, Clock::time_point>> last_;
};

/** A UDPv4 transport for a shaped link: `low` with every outgoing datagram passed through
 * a LinkFilter, and bytes counted into `counters` (which must outlive the participant). */
std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> MakeLinkTransport(
    std::shared_ptr<eprosima::fastdds::rtps::UDPv4TransportDescriptor> low,
    double acknack_interval_s, std::shared_ptr<LinkCounters> counters);

}  // namespace jig::dds
