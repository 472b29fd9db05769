#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <jig/dds/link_transport.h>

#include <cstring>
#include <vector>

namespace jig::dds {

namespace {

using eprosima::fastrtps::rtps::octet;

constexpr std::uint32_t kHeaderSize = 20;  // "RTPS", version, vendor, GUID prefix
constexpr std::uint8_t kAckNack = 0x06;
constexpr std::uint8_t kHeartbeat = 0x07;
constexpr std::uint8_t kInfoTs = 0x09;
constexpr std::uint8_t kInfoSrc = 0x0c;
constexpr std::uint8_t kInfoDst = 0x0e;
constexpr std::uint8_t kData = 0x15;
constexpr std::uint8_t kDataFrag = 0x16;
constexpr std::uint8_t kStatistics = 0x80;  // eProsima's vendor-specific submessage
constexpr std::uint8_t kEprosima[2] = {0x01, 0x0f};
constexpr std::uint8_t kPad = 0x01;
// The statistics submessage: its header and the 56 bytes Fast DDS' UDP transport fills in.
constexpr std::uint32_t kStatisticsSize = 4 + 56;
constexpr std::uint32_t kPadSize = 4;
// The writer of DDS Security's handshake messages (ParticipantStatelessMessage).
constexpr std::uint8_t kStatelessWriter[4] = {0x00, 0x02, 0x01, 0xc3};

// Fast DDS' UDP transport takes a datagram whose byte kStatisticsSize from its end is
// kStatistics for one that ends in a statistics submessage, and writes the destination,
// a time stamp and counters over its last 56 bytes. Once the submessage is removed, the
// byte there belongs to the content (a command's float did it: the site read a garbled
// command and never got it again). PAD submessages, which every receiver skips, move the
// end until that byte is something else; one in 256 datagrams carries 4 bytes more.
std::uint32_t PadPastStatisticsCheck(std::uint8_t* out, std::uint32_t length, std::uint32_t room) {
  while (length >= kHeaderSize + kStatisticsSize && out[length - kStatisticsSize] == kStatistics &&
         length + kPadSize <= room) {
    const std::uint8_t pad[kPadSize] = {kPad, 0x01, 0, 0};
    std::memcpy(out + length, pad, kPadSize);
    length += kPadSize;
  }
  return length;
}

std::uint32_t Read32(const std::uint8_t* p, bool little) {
  return little ? (std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
                   std::uint32_t(p[3]) << 24)
                : (std::uint32_t(p[3]) | std::uint32_t(p[2]) << 8 | std::uint32_t(p[1]) << 16 |
                   std::uint32_t(p[0]) << 24);
}

class LinkTransportDescriptor;

class LinkTransport : public eprosima::fastdds::rtps::ChainingTransport {
 public:
  LinkTransport(const LinkTransportDescriptor& descriptor);
  eprosima::fastdds::rtps::TransportDescriptorInterface* get_configuration() override;

  bool send(eprosima::fastrtps::rtps::SenderResource* low, const octet* data, uint32_t size,
            eprosima::fastrtps::rtps::LocatorsIterator* begin,
            eprosima::fastrtps::rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    if (!filtering_) {
      ++counters_->tx_datagrams;
      counters_->tx_bytes += size;
      counters_->Count(data, size, true);
      return low->send(data, size, begin, end, timeout);
    }
    std::vector<std::uint8_t> out(size);
    const std::uint32_t n = filter_.Filter(data, size, out.data(), LinkFilter::Clock::now());
    if (n == 0) {
      ++counters_->dropped_repeats;
      return true;
    }
    counters_->stripped_bytes += size - n;
    ++counters_->tx_datagrams;
    counters_->tx_bytes += n;
    counters_->Count(out.data(), n, true);
    return low->send(out.data(), n, begin, end, timeout);
  }

  void receive(eprosima::fastdds::rtps::TransportReceiverInterface* next, const octet* data,
               uint32_t size, const eprosima::fastrtps::rtps::Locator_t& local,
               const eprosima::fastrtps::rtps::Locator_t& remote) override {
    ++counters_->rx_datagrams;
    counters_->rx_bytes += size;
    counters_->Count(data, size, false);
    next->OnDataReceived(data, size, local, remote);
  }

 private:
  std::unique_ptr<LinkTransportDescriptor> descriptor_;
  LinkFilter filter_;
  bool filtering_;
  std::shared_ptr<LinkCounters> counters_;
};

class LinkTransportDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
 public:
  LinkTransportDescriptor(std::shared_ptr<TransportDescriptorInterface> low, double interval_s,
                          std::shared_ptr<LinkCounters> counters, bool filter)
      : ChainingTransportDescriptor(std::move(low)),
        interval_s(interval_s),
        filter(filter),
        counters(std::move(counters)) {}
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override {
    return new LinkTransport(*this);
  }
  double interval_s;
  bool filter;
  std::shared_ptr<LinkCounters> counters;
};

LinkTransport::LinkTransport(const LinkTransportDescriptor& descriptor)
    : ChainingTransport(descriptor),
      descriptor_(std::make_unique<LinkTransportDescriptor>(descriptor)),
      filter_(descriptor.interval_s),
      filtering_(descriptor.filter),
      counters_(descriptor.counters) {}

eprosima::fastdds::rtps::TransportDescriptorInterface* LinkTransport::get_configuration() {
  return descriptor_.get();
}

}  // namespace

void LinkCounters::AddWriter(const WireGuid& guid, const std::string& topic) {
  std::lock_guard<std::mutex> lock(mutex_);
  writers_[guid] = topic;
}

void LinkCounters::Count(const std::uint8_t* data, std::uint32_t size, bool sent) {
  // Each DATA or DATA_FRAG submessage is its writer's topic's; the header and everything
  // else (heartbeats, ACKNACKs, timestamps, gaps) is control. Sums equal the totals.
  std::vector<std::pair<const std::string*, std::uint32_t>> parts;
  static const std::string discovery = kDiscoveryBytes, unknown = kUnknownBytes,
                           control_name = kControlBytes;
  std::uint32_t attributed = 0;
  // The topic of the writer a HEARTBEAT or ACKNACK names (the datagram's, on the wire).
  const std::string* named = nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  auto topic_of = [&](const WireGuid& guid) -> const std::string* {
    if ((guid[15] & 0xc0) == 0xc0) return &discovery;  // builtin: participants, endpoints
    if (const auto it = writers_.find(guid); it != writers_.end()) return &it->second;
    return &unknown;
  };
  if (size >= kHeaderSize && std::memcmp(data, "RTPS", 4) == 0) {
    WireGuid guid{};
    std::memcpy(guid.data(), data + 8, 12);
    WireGuid dst{};
    bool has_dst = false;
    for (std::uint32_t at = kHeaderSize; at + 4 <= size;) {
      const std::uint8_t id = data[at];
      const bool little = (data[at + 1] & 1) != 0;
      std::uint32_t len =
          little ? (data[at + 2] | data[at + 3] << 8) : (data[at + 3] | data[at + 2] << 8);
      const std::uint32_t body = at + 4;
      if (len == 0) len = size - body;  // the last submessage runs to the end
      if (body + len > size) break;
      if (id == kInfoSrc && len >= 20) {
        std::memcpy(guid.data(), data + body + 8, 12);
      } else if (id == kInfoDst && len >= 12) {
        std::memcpy(dst.data(), data + body, 12);
        has_dst = true;
      } else if ((id == kData || id == kDataFrag) && len >= 12) {
        std::memcpy(guid.data() + 12, data + body + 8, 4);
        const std::string* topic = topic_of(guid);
        parts.emplace_back(topic, len + 4);
        attributed += len + 4;
      } else if (id == kHeartbeat && len >= 8 && named == nullptr) {
        WireGuid writer = guid;
        std::memcpy(writer.data() + 12, data + body + 4, 4);
        named = topic_of(writer);
      } else if (id == kAckNack && len >= 8 && named == nullptr && has_dst) {
        WireGuid writer = dst;
        std::memcpy(writer.data() + 12, data + body + 4, 4);
        named = topic_of(writer);
      }
      at = body + len;
    }
  }
  const std::uint64_t wire = size + kIpUdpBytes;
  std::uint64_t shared = 0;
  for (const auto& [topic, bytes] : parts) {
    TopicBytes& t = topics_[*topic];
    (sent ? t.tx : t.rx) += bytes;
    const std::uint64_t share = wire * bytes / attributed;
    (sent ? t.wire_tx : t.wire_rx) += share;
    shared += share;
  }
  TopicBytes& control = topics_[kControlBytes];
  (sent ? control.tx : control.rx) += size - attributed;
  // What the integer shares left over goes to the first topic; a datagram without data is
  // the named writer's topic, else control.
  const std::string& rest_name =
      !parts.empty() ? *parts.front().first : (named ? *named : control_name);
  TopicBytes& rest = topics_[rest_name];
  (sent ? rest.wire_tx : rest.wire_rx) += wire - shared;
}

std::map<std::string, TopicBytes> LinkCounters::PerTopic() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return topics_;
}

LinkFilter::LinkFilter(double interval_s)
    : interval_(
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(interval_s))) {}

std::uint32_t LinkFilter::Filter(const std::uint8_t* data, std::uint32_t size, std::uint8_t* out,
                                 Clock::time_point now) {
  std::memcpy(out, data, size);
  if (size < kHeaderSize || std::memcmp(data, "RTPS", 4) != 0) return size;
  const bool eprosima = data[6] == kEprosima[0] && data[7] == kEprosima[1];
  std::uint32_t length = size;
  std::string dst(12, '\0');
  // Each acknowledgement or heartbeat: its endpoints, and what it says but its count; each
  // handshake message: its writer, sequence number and content.
  std::vector<std::pair<std::string, std::string>> control;
  bool other = false, stamped = false, handshake = false;
  for (std::uint32_t at = kHeaderSize; at + 4 <= size;) {
    const std::uint8_t id = data[at];
    const bool little = (data[at + 1] & 1) != 0;
    const std::uint32_t len =
        little ? (data[at + 2] | data[at + 3] << 8) : (data[at + 3] | data[at + 2] << 8);
    const std::uint32_t body = at + 4;
    if (body + len > size) return size;  // not ours to judge: passed on as it came
    if (id == kStatistics && eprosima && body + len == size) {
      length = PadPastStatisticsCheck(out, at, size);
      break;
    }
    if (id == kInfoDst && len >= 12) {
      dst.assign(reinterpret_cast<const char*>(data + body), 12);
    } else if (id == kInfoTs) {
      stamped = true;  // a resent handshake's time stamp is new: what it stamps decides
    } else if (id == kData && len >= 20 && std::memcmp(data + body + 8, kStatelessWriter, 4) == 0) {
      // A DDS Security handshake message: Fast DDS 2.9 resends each one every 500 ms
      // until the answer comes, which takes a round trip and more on a slow link. Each
      // copy is a few kB (certificate and signed permissions), so the copies alone
      // filled the link and the queue dropped fragments of every one. The same message
      // (writer, sequence number, content) passes once per interval.
      const auto* p = reinterpret_cast<const char*>(data + body);
      handshake = true;
      control.emplace_back(std::string(1, static_cast<char>(id)) + dst + std::string(p + 4, 16),
                           std::string(p + 20, len - 20));
    } else if ((id == kAckNack || id == kHeartbeat) && len >= 12) {
      const auto* p = reinterpret_cast<const char*>(data + body);
      control.emplace_back(
          std::string(1, static_cast<char>(id)) + dst + std::string(p, 8),
          std::string(1, static_cast<char>(data[at + 1])) + std::string(p + 8, len - 12));
    } else {
      other = true;
    }
    if (len == 0) break;  // the last submessage runs to the end of the datagram
    at = body + len;
  }
  if (stamped && !handshake) other = true;
  if (!other && !control.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    bool repeated = true;
    for (const auto& [key, content] : control) {
      auto it = last_.find(key);
      if (it == last_.end() || it->second.first != content ||
          now - it->second.second >= interval_) {
        repeated = false;
      }
    }
    if (repeated) return 0;
    for (const auto& [key, content] : control) last_[key] = {content, now};
  }
  return length;
}

std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> MakeLinkTransport(
    std::shared_ptr<eprosima::fastdds::rtps::UDPv4TransportDescriptor> low,
    double acknack_interval_s, std::shared_ptr<LinkCounters> counters, bool filter) {
  auto descriptor = std::make_shared<LinkTransportDescriptor>(low, acknack_interval_s,
                                                              std::move(counters), filter);
  descriptor->maxMessageSize = low->maxMessageSize;
  descriptor->maxInitialPeersRange = low->maxInitialPeersRange;
  return descriptor;
}

}  // namespace jig::dds
