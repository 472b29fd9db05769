#pragma once

#include <fastdds/rtps/transport/TransportDescriptorInterface.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace jig::dds {

/** A writer's GUID as it travels: the 12-byte prefix, then the 4-byte entity id. */
using WireGuid = std::array<std::uint8_t, 16>;

/** Per topic, bytes sent and received: `tx`, `rx` its DATA and DATA_FRAG submessages;
 * `wire_tx`, `wire_rx` whole datagrams as they cross the wire (IP and UDP headers, 28
 * bytes, included), a datagram's bytes shared among its topics by their submessages'
 * sizes; a datagram of HEARTBEATs or ACKNACKs is the topic of the writer they name. */
struct TopicBytes {
  std::uint64_t tx = 0;
  std::uint64_t rx = 0;
  std::uint64_t wire_tx = 0;
  std::uint64_t wire_rx = 0;
};

/** IPv4 and UDP headers of a datagram. */
inline constexpr std::uint32_t kIpUdpBytes = 28;

/** What the per-topic figures call bytes that belong to no user topic. */
inline constexpr const char* kDiscoveryBytes = "(discovery)";  ///< Fast DDS' builtin writers
inline constexpr const char* kControlBytes = "(control)";      ///< headers, heartbeats, ACKNACKs
inline constexpr const char* kUnknownBytes = "(unknown)";      ///< a writer not (yet) discovered

/** Bytes and datagrams one participant sent and received (UDP payloads, RTPS headers
 * included), what its link filter saved, and the bytes per topic: the DATA and DATA_FRAG
 * submessages of each writer that AddWriter named, the rest as kControlBytes. */
struct LinkCounters {
  std::atomic<std::uint64_t> tx_bytes{0};
  std::atomic<std::uint64_t> tx_datagrams{0};
  std::atomic<std::uint64_t> rx_bytes{0};
  std::atomic<std::uint64_t> rx_datagrams{0};
  std::atomic<std::uint64_t> dropped_repeats{0};  ///< repeated ACKNACKs and heartbeats not sent
  std::atomic<std::uint64_t> stripped_bytes{0};   ///< statistics submessages not sent

  /** `guid` writes `topic` (a local writer, or a remote one discovery reported). */
  void AddWriter(const WireGuid& guid, const std::string& topic);
  /** Counts one datagram that was sent (`sent`) or received. Thread-safe. */
  void Count(const std::uint8_t* data, std::uint32_t size, bool sent);
  /** The bytes per topic so far. */
  std::map<std::string, TopicBytes> PerTopic() const;

 private:
  mutable std::mutex mutex_;
  std::map<WireGuid, std::string> writers_;
  std::map<std::string, TopicBytes> topics_;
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

/** A UDPv4 transport that counts every datagram into `counters` (which must outlive the
 * participant): `low`, and on a shaped link (`filter`) every outgoing datagram passed
 * through a LinkFilter; unshaped, datagrams pass unchanged. */
std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> MakeLinkTransport(
    std::shared_ptr<eprosima::fastdds::rtps::UDPv4TransportDescriptor> low,
    double acknack_interval_s, std::shared_ptr<LinkCounters> counters, bool filter = true);

}  // namespace jig::dds
