#pragma once

#include <jig/core/cli.h>
#include <jig/dds/security.h>
#include <jig/link/profile.h>
#include <jig/link/sizing.h>

#include <atomic>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <memory>
#include <string>
#include <vector>

namespace jig::dds {

struct LinkCounters;

// Domain ids are parsed in core (every executable's --domain goes through CLI11 there).
using core::DomainFromEnv;
using core::kMaxDomainId;
using core::ParseDomain;

/** How a participant talks to its peers. */
enum class Transport {
  kUdp,      ///< UDPv4 only (the default: shared memory would bypass a shaped link)
  kShm,      ///< shared memory only (same host)
  kBuiltin,  ///< Fast DDS default: shared memory and UDPv4
};

/** `udp`, `shm`, `builtin`. @throws std::invalid_argument for anything else. */
Transport ParseTransport(const std::string& text);

/** How participants find each other and each other's endpoints. */
enum class Discovery {
  kSimple,  ///< Fast DDS' SIMPLE discovery (participants and endpoints announced)
  /** SIMPLE, announced once at start instead of five times and to one port per peer
   * address (the first participant there) instead of four: one participant per side. */
  kLean,
  /** kLean for participants; endpoints are not announced at all but read from
   * `static_endpoints_xml` (Fast DDS' static EDP): only the endpoints it lists match
   * across participants. */
  kStatic,
};

/** `simple`, `lean`, `static`. @throws std::invalid_argument for anything else. */
Discovery ParseDiscovery(const std::string& text);
std::string DiscoveryName(Discovery discovery);

struct ParticipantOptions {
  int domain = 0;
  std::string name = "jig";
  /** Defaults to `JIG_DDS_TRANSPORT` when set, else kUdp. */
  Transport transport = Transport::kUdp;
  /** Unicast initial peers ("127.0.0.1", "10.0.0.2"); empty: multicast discovery. */
  std::vector<std::string> initial_peers;
  /** This participant's id on its domain (which sets its ports); -1: Fast DDS picks. */
  int participant_id = -1;
  /** The initial peers' participant id: announcements go to its port only; -1: to the
   * first few ids' ports. */
  int peer_participant_id = -1;
  /** Largest datagram (bytes); 0 keeps Fast DDS' default. */
  std::uint32_t max_message_size = 0;
  /** Network interfaces (IPv4 addresses) used for UDP; empty means every interface.
   * Defaults to loopback only, so nothing leaves the host unless asked for. */
  std::vector<std::string> interfaces = {"127.0.0.1"};
  /** Seconds without announcements after which a peer is considered gone. */
  int lease_duration_s = 4;
  /** The link to the other side (`JIG_LINK_PROFILE`, set by jig-link); "local" or empty:
   * none. A shaped link sizes the participant to it (link::SizeForLink): datagrams under
   * the path MTU, a flow controller at its share of its side's budget with executor
   * commands first, fixtures and plans next and robot state and executor status last,
   * leases longer than the link's round trip, heartbeats, NACK suppression and
   * acknowledgements that suit it. */
  std::string link;
  /** The participant's side of the link (`JIG_LINK_SIDE`: robot or operator). */
  link::Side side = link::Side::kOperator;
  /** The side's jig-bridge crosses the link for it (`JIG_LINK_GATEWAY=1`, set by the
   * harness): the participant is on its side's own domain, loopback only, and not shaped
   * (no flow controller, no link filter, Fast DDS' timings); `link` and `side` still say
   * what lies beyond, for the periods that suit it (sizing(), link()). */
  bool gateway = false;
  /** `JIG_DDS_DISCOVERY`; default kSimple. */
  Discovery discovery = Discovery::kSimple;
  /** kStatic: Fast DDS' static EDP XML describing the remote participants' endpoints
   * (FromEnv: the teleprogramming endpoints, TeleprogStaticXml, of the site and of the
   * operators in `JIG_TELEPROG_OPERATORS`). */
  std::string static_endpoints_xml;

  /** A directory made by `scripts/pki` (`JIG_SECURITY`, set by `--security`); empty:
   * no DDS Security. With it the participant authenticates as `identity`, encrypts
   * what the governance says and may write only what its permissions allow. */
  std::string security_dir;
  /** The identity loaded from `security_dir`; empty: IdentityOf(name). */
  std::string identity;

  /** Options with transport, initial peers and message size read from
   * `JIG_DDS_TRANSPORT`, `JIG_DDS_PEERS` (comma separated), `JIG_DDS_INTERFACES` (comma-separated
   * addresses, or `all`), `JIG_DDS_MAX_MESSAGE`, `JIG_LINK_PROFILE`, `JIG_LINK_SIDE` and
   * `JIG_SECURITY`, `JIG_DDS_DISCOVERY`, `JIG_TELEPROG_OPERATORS` (comma separated) and
   * `JIG_LINK_GATEWAY`.
   * @throws std::invalid_argument for an unknown link profile, side or discovery. */
  static ParticipantOptions FromEnv(int domain, std::string name);
};

/** Deletes a publisher or subscriber of its participant (logging a refusal). */
struct PublisherDeleter {
  eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
  void operator()(eprosima::fastdds::dds::Publisher* publisher) const;
};
struct SubscriberDeleter {
  eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
  void operator()(eprosima::fastdds::dds::Subscriber* subscriber) const;
};
using PublisherPtr = std::unique_ptr<eprosima::fastdds::dds::Publisher, PublisherDeleter>;
using SubscriberPtr = std::unique_ptr<eprosima::fastdds::dds::Subscriber, SubscriberDeleter>;

/** Owns one DomainParticipant with one publisher and one subscriber, and deletes
 * every entity it contains on destruction. */
class Participant {
 public:
  /** Under static discovery every endpoint needs a user id: those a channel does not
   * fix (TeleprogStaticXml's) are numbered from here and match nothing remote. */
  static constexpr std::int16_t kFirstAutomaticUserId = 1000;

  /** @throws std::runtime_error when Fast DDS refuses to create the participant, or
   * when the security identity is missing or refused (LoadSecurityIdentity's reason). */
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  int domain() const { return domain_; }
  /** The shaped link this participant is sized for; nullptr when there is none. */
  const link::LinkProfile* link() const { return link_; }
  /** True when the participant itself is shaped for link() (not behind a gateway). */
  bool shaped() const { return link_ != nullptr && !gateway_; }
  /** True behind a side's jig-bridge (ParticipantOptions::gateway). */
  bool gateway() const { return gateway_; }
  /** What the participant was sized to (not shaped without a link). */
  const link::DdsSizing& sizing() const { return sizing_; }
  /** Bytes this participant sent and received (per topic too); nullptr when it is not on
   * UDP. */
  const LinkCounters* link_counters() const { return link_counters_.get(); }
  /** The DDS Security identity this participant authenticated with; nullptr without. */
  const SecurityIdentity* security() const { return security_.get(); }
  Discovery discovery() const { return discovery_; }
  /** Its side of the link (ParticipantOptions::side). */
  link::Side side() const { return side_; }

  /** Registers `type` (once) and returns the topic `name` of it (created once).
   * @throws std::runtime_error if Fast DDS refuses. */
  eprosima::fastdds::dds::Topic* GetTopic(const std::string& name,
                                          eprosima::fastdds::dds::TypeSupport type);

  /** Creates a reader in `subscriber` (default: this participant's) and stores it
   * in `*out` BEFORE its listener can run: Fast DDS may deliver durable samples
   * from inside create_datareader, when a listener reading through `*out` would
   * still see nullptr. Samples that arrived meanwhile are handed to the listener
   * once it is set. Returns `*out` (nullptr if Fast DDS refused). */
  eprosima::fastdds::dds::DataReader* CreateReader(
      eprosima::fastdds::dds::Topic* topic, const eprosima::fastdds::dds::DataReaderQos& qos,
      eprosima::fastdds::dds::DataReaderListener* listener,
      const eprosima::fastdds::dds::StatusMask& mask, eprosima::fastdds::dds::DataReader** out,
      eprosima::fastdds::dds::Subscriber* subscriber = nullptr);

  /** Creates a writer in `publisher` (default: this participant's); nullptr if
   * Fast DDS refused. Readers and writers are owned by dds::Reader and dds::Writer,
   * which call these two. */
  eprosima::fastdds::dds::DataWriter* CreateWriter(
      eprosima::fastdds::dds::Topic* topic, const eprosima::fastdds::dds::DataWriterQos& qos,
      eprosima::fastdds::dds::DataWriterListener* listener,
      const eprosima::fastdds::dds::StatusMask& mask,
      eprosima::fastdds::dds::Publisher* publisher = nullptr);

  /** A publisher or subscriber of its own (partitions), deleted when released.
   * @throws std::runtime_error if Fast DDS refuses. */
  PublisherPtr CreatePublisher(const eprosima::fastdds::dds::PublisherQos& qos);
  SubscriberPtr CreateSubscriber(const eprosima::fastdds::dds::SubscriberQos& qos);

 private:
  class SerializedListener;
  /** Names the topic of every remote writer in the link counters. */
  class DiscoveryListener : public eprosima::fastdds::dds::DomainParticipantListener {
   public:
    explicit DiscoveryListener(std::shared_ptr<LinkCounters> counters)
        : counters_(std::move(counters)) {}
    void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

   private:
    std::shared_ptr<LinkCounters> counters_;
  };
  eprosima::fastdds::dds::DataWriter* CountWriter(eprosima::fastdds::dds::DataWriter* writer,
                                                  eprosima::fastdds::dds::Topic* topic);
  int domain_;
  link::Side side_;
  bool gateway_ = false;
  Discovery discovery_ = Discovery::kSimple;
  std::atomic<std::int16_t> next_user_id_{kFirstAutomaticUserId};
  const link::LinkProfile* link_ = nullptr;
  link::DdsSizing sizing_;
  std::shared_ptr<LinkCounters> link_counters_;
  // Outlives the DomainParticipant, which calls it (declared before participant_).
  std::unique_ptr<DiscoveryListener> discovery_listener_;
  std::unique_ptr<const SecurityIdentity> security_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::vector<eprosima::fastdds::dds::Topic*> topics_;
  std::vector<std::unique_ptr<SerializedListener>> serialized_;
};

}  // namespace jig::dds
