#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <jig/dds/guarded_type.h>
#include <jig/dds/link_transport.h>
#include <jig/dds/participant.h>
#include <jig/dds/teleprog_channel.h>
#include <jig/dds/topics.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace jig::dds {

using namespace eprosima::fastdds::dds;

Transport ParseTransport(const std::string& text) {
  if (text == "udp") return Transport::kUdp;
  if (text == "shm") return Transport::kShm;
  if (text == "builtin") return Transport::kBuiltin;
  throw std::invalid_argument("transport must be udp, shm or builtin (got '" + text + "')");
}

Discovery ParseDiscovery(const std::string& text) {
  if (text == "simple") return Discovery::kSimple;
  if (text == "lean") return Discovery::kLean;
  if (text == "static") return Discovery::kStatic;
  throw std::invalid_argument("discovery must be simple, lean or static (got '" + text + "')");
}

std::string DiscoveryName(Discovery discovery) {
  switch (discovery) {
    case Discovery::kSimple:
      return "simple";
    case Discovery::kLean:
      return "lean";
    case Discovery::kStatic:
      return "static";
  }
  return "simple";
}

ParticipantOptions ParticipantOptions::FromEnv(int domain, std::string name) {
  ParticipantOptions options;
  options.domain = domain;
  options.name = std::move(name);
  if (const char* t = std::getenv("JIG_DDS_TRANSPORT"); t && *t) {
    options.transport = ParseTransport(t);
  }
  if (const char* p = std::getenv("JIG_DDS_PEERS"); p && *p) {
    std::stringstream in(p);
    std::string peer;
    while (std::getline(in, peer, ',')) {
      if (!peer.empty()) options.initial_peers.push_back(peer);
    }
  }
  if (const char* ifs = std::getenv("JIG_DDS_INTERFACES"); ifs && *ifs) {
    options.interfaces.clear();
    if (std::string(ifs) != "all") {
      std::stringstream in(ifs);
      std::string address;
      while (std::getline(in, address, ',')) {
        if (!address.empty()) options.interfaces.push_back(address);
      }
    }
  }
  if (const char* m = std::getenv("JIG_DDS_MAX_MESSAGE"); m && *m) {
    options.max_message_size = static_cast<std::uint32_t>(std::stoul(m));
  }
  if (const char* l = std::getenv("JIG_LINK_PROFILE"); l && *l) {
    options.link = link::FindLinkProfile(l).name;
  }
  if (const char* side = std::getenv("JIG_LINK_SIDE"); side && *side) {
    options.side = link::ParseSide(side);
  }
  if (const char* g = std::getenv("JIG_LINK_GATEWAY"); g && *g) {
    options.gateway = std::string(g) == "1";
  }
  if (const char* s = std::getenv("JIG_SECURITY"); s && *s) options.security_dir = s;
  if (const char* d = std::getenv("JIG_DDS_DISCOVERY"); d && *d) {
    options.discovery = ParseDiscovery(d);
  }
  if (options.discovery == Discovery::kStatic) {
    std::vector<std::string> operators;
    if (const char* o = std::getenv("JIG_TELEPROG_OPERATORS"); o && *o) {
      std::stringstream in(o);
      std::string name;
      while (std::getline(in, name, ',')) {
        if (!name.empty()) operators.push_back(name);
      }
    }
    options.static_endpoints_xml = TeleprogStaticXml(operators);
  }
  return options;
}

namespace {

constexpr const char* kLinkFlowController = "jig.link";
// Fast DDS' static EDP property naming the format of the endpoint announcements.
constexpr const char* kStaticEdpFormatProperty = "dds.discovery.static_edp.exchange_format";
constexpr const char* kStaticEdpFormat = "v1_Reduced";
// Statuses the executor's writer holds on a shaped link.
constexpr int kLinkDepth = 4;

eprosima::fastrtps::Duration_t Seconds(double s) { return eprosima::fastrtps::Duration_t(s); }

// Every plugin of DDS Security, loaded from `id`'s files.
void AddSecurity(const SecurityIdentity& id, DomainParticipantQos* qos) {
  auto& p = qos->properties().properties();
  const auto file = [](const std::string& path) { return "file://" + path; };
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(id.identity_ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(id.certificate));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(id.key));
  if (!id.crl.empty()) p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_crl", file(id.crl));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                 file(id.permissions_ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file(id.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(id.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// Fast DDS 2.9 delivers a writer's samples to readers of the same process
// inside write(), before any datagram leaves: every jig session's own reader
// would delay every edit's way to the other operators. Over loopback UDP the own
// copy costs one datagram off the critical path instead (measured by
// `scripts/bench propagation`). JIG_DDS_INTRAPROCESS=full restores the default.
void ConfigureLibraryOnce() {
  static const bool configured = [] {
    const char* mode = std::getenv("JIG_DDS_INTRAPROCESS");
    // Profiles load once, and loading would reset the library settings.
    DomainParticipantFactory::get_instance()->load_profiles();
    if (mode == nullptr || std::string(mode) != "full") {
      eprosima::fastrtps::LibrarySettingsAttributes settings;
      settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
      eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
    }
    return true;
  }();
  (void)configured;
}

// Deletes what the participant still contains (topics, the default publisher
// and subscriber), then the participant; a refusal is logged: it runs in destructors.
void DeleteParticipant(DomainParticipant* participant) {
  if (participant->delete_contained_entities() != ReturnCode_t::RETCODE_OK) {
    std::cerr << "jig: Fast DDS refused to delete a participant's entities\n";
  }
  if (DomainParticipantFactory::get_instance()->delete_participant(participant) !=
      ReturnCode_t::RETCODE_OK) {
    std::cerr << "jig: Fast DDS refused to delete a participant\n";
  }
}

}  // namespace

Participant::Participant(const ParticipantOptions& options)
    : domain_(options.domain), side_(options.side) {
  ConfigureLibraryOnce();
  if (options.domain < 0 || options.domain > kMaxDomainId) {
    throw std::invalid_argument("domain id must be an integer in 0.." +
                                std::to_string(kMaxDomainId) + " (got '" +
                                std::to_string(options.domain) + "')");
  }
  if (!options.link.empty()) {
    const link::LinkProfile& profile = link::FindLinkProfile(options.link);
    if (profile.shaped()) link_ = &profile;
  }
  DomainParticipantQos qos = PARTICIPANT_QOS_DEFAULT;
  qos.name(options.name);
  if (!options.security_dir.empty()) {
    security_ = std::make_unique<const SecurityIdentity>(LoadSecurityIdentity(
        options.security_dir,
        options.identity.empty() ? IdentityOf(options.name) : options.identity));
    AddSecurity(*security_, &qos);
    if (options.max_message_size > 0 && options.max_message_size < security_->handshake_bytes) {
      throw std::invalid_argument(
          "a largest datagram of " + std::to_string(options.max_message_size) +
          " bytes is too small for the DDS Security handshake of " + security_->dir + " (needs " +
          std::to_string(security_->handshake_bytes) + ")");
    }
  }
  // Under security the handshake sets the floor: its datagrams are never fragmented by
  // Fast DDS, so they would be IP-fragmented on the link instead.
  sizing_ = link_ ? link::SizeForLink(*link_, options.side, link::RoleOf(options.name),
                                      security_ ? security_->handshake_bytes : 0)
                  : link::DdsSizing{};
  auto& builtin = qos.wire_protocol().builtin;
  double lease_s = options.lease_duration_s;
  double announce_s = options.lease_duration_s > 2 ? 1.5 : 0.5;
  std::uint32_t max_message = options.max_message_size;
  gateway_ = link_ != nullptr && options.gateway;
  if (shaped()) {
    lease_s = std::max(lease_s, sizing_.lease_s);
    announce_s = std::max(announce_s, sizing_.announce_s);
    if (max_message == 0) max_message = sizing_.max_message_size;
    if (sizing_.flow_period_ms > 0) {
      auto controller = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
      controller->name = kLinkFlowController;
      controller->scheduler = eprosima::fastdds::rtps::FlowControllerSchedulerPolicy::HIGH_PRIORITY;
      controller->period_ms = sizing_.flow_period_ms;
      controller->max_bytes_per_period = sizing_.flow_bytes_per_period;
      qos.flow_controllers().push_back(controller);
    }
  }
  discovery_ = options.discovery;
  if (discovery_ != Discovery::kSimple) {
    // Five announcements in the first half second each cross the link to every peer
    // port: over 10 kbit/s that burst alone takes seconds. The lease's period follows.
    builtin.discovery_config.initial_announcements.count = 1;
  }
  if (discovery_ == Discovery::kStatic) {
    if (options.static_endpoints_xml.empty()) {
      throw std::invalid_argument("static discovery needs the endpoints' XML (none given)");
    }
    builtin.discovery_config.use_SIMPLE_EndpointDiscoveryProtocol = false;
    builtin.discovery_config.use_STATIC_EndpointDiscoveryProtocol = true;
    builtin.discovery_config.static_edp_xml_config(
        ("data://" + options.static_endpoints_xml).c_str());
    // Static EDP announces every local endpoint as a property of the participant's
    // DATA(p). In the long format (56 bytes each) a client's twenty endpoints pushed it
    // past one datagram of a shaped link, and Fast DDS 2.9 sends a fragmented DATA(p)
    // only once, never at the periodic announcements: that one copy was lost in the
    // burst of announcements at start, so the remote site never learnt of the station's
    // command writer. The reduced format (about 24 bytes each) keeps it in one datagram.
    qos.properties().properties().emplace_back(kStaticEdpFormatProperty, kStaticEdpFormat);
  }
  builtin.discovery_config.leaseDuration = Seconds(lease_s);
  builtin.discovery_config.leaseDuration_announcementperiod = Seconds(announce_s);
  if (options.transport != Transport::kBuiltin) {
    qos.transport().use_builtin_transports = false;
    if (options.transport == Transport::kUdp) {
      auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
      for (const auto& address : options.interfaces) udp->interfaceWhiteList.push_back(address);
      // Announcements go to this many ports (participant ids) of each peer address.
      if (discovery_ != Discovery::kSimple) udp->maxInitialPeersRange = 1;
      if (max_message > 0) {
        udp->maxMessageSize = max_message;
        udp->sendBufferSize = 0;
      }
      // Every datagram is counted for the link's figures (jig/link_stats); shaped, what
      // each one carries is also trimmed.
      link_counters_ = std::make_shared<LinkCounters>();
      qos.transport().user_transports.push_back(
          MakeLinkTransport(udp, sizing_.initial_acknack_s, link_counters_, /*filter=*/shaped()));
    } else {
      auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
      qos.transport().user_transports.push_back(shm);
    }
  }
  for (const auto& peer : options.initial_peers) {
    eprosima::fastrtps::rtps::Locator_t locator;
    if (!eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, peer)) {
      throw std::invalid_argument("initial peer must be an IPv4 address (got '" + peer + "')");
    }
    locator.kind = LOCATOR_KIND_UDPv4;
    if (options.peer_participant_id >= 0) {
      // RTPS' well-known port of that participant's metatraffic unicast (PB 7400, DG 250,
      // PG 2, d1 10).
      locator.port = static_cast<std::uint32_t>(7400 + 250 * options.domain + 10 +
                                                2 * options.peer_participant_id);
    }
    builtin.initialPeersList.push_back(locator);
  }
  if (options.participant_id >= 0) qos.wire_protocol().participant_id = options.participant_id;
  if (link_counters_) discovery_listener_ = std::make_unique<DiscoveryListener>(link_counters_);
  // The listener only hears of remote writers (discovery is not a masked status), for the
  // bytes per topic.
  participant_ = DomainParticipantFactory::get_instance()->create_participant(
      options.domain, qos, discovery_listener_.get(), StatusMask::none());
  if (participant_ == nullptr) {
    // Fast DDS gives no reason: the files were checked above, so say what it was given.
    throw std::runtime_error(
        "Fast DDS refused to create a participant on domain " + std::to_string(options.domain) +
        (security_ ? " with the identity '" + security_->name + "' of " + security_->dir : ""));
  }
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    DeleteParticipant(participant_);
    throw std::runtime_error("Fast DDS refused to create a publisher or subscriber");
  }
}

Participant::~Participant() {
  if (participant_ != nullptr) DeleteParticipant(participant_);
}

static WireGuid ToWireGuid(const eprosima::fastrtps::rtps::GUID_t& guid) {
  WireGuid wire{};
  std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), wire.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), wire.begin() + 12);
  return wire;
}

void Participant::DiscoveryListener::on_publisher_discovery(
    DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  try {
    if (info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) {
      counters_->AddWriter(ToWireGuid(info.info.guid()), info.info.topicName().to_string());
    }
  } catch (...) {
    // Nothing escapes a listener: the writer's bytes count as unknown.
  }
}

DataWriter* Participant::CountWriter(DataWriter* writer, Topic* topic) {
  if (writer != nullptr && link_counters_) {
    link_counters_->AddWriter(ToWireGuid(writer->guid()), topic->get_name());
  }
  return writer;
}

void PublisherDeleter::operator()(Publisher* publisher) const {
  if (publisher && participant->delete_publisher(publisher) != ReturnCode_t::RETCODE_OK) {
    std::cerr << "jig: Fast DDS refused to delete a publisher\n";
  }
}

void SubscriberDeleter::operator()(Subscriber* subscriber) const {
  if (subscriber && participant->delete_subscriber(subscriber) != ReturnCode_t::RETCODE_OK) {
    std::cerr << "jig: Fast DDS refused to delete a subscriber\n";
  }
}

PublisherPtr Participant::CreatePublisher(const PublisherQos& qos) {
  PublisherPtr publisher(participant_->create_publisher(qos), PublisherDeleter{participant_});
  if (!publisher) throw std::runtime_error("Fast DDS refused to create a publisher");
  return publisher;
}

SubscriberPtr Participant::CreateSubscriber(const SubscriberQos& qos) {
  SubscriberPtr subscriber(participant_->create_subscriber(qos), SubscriberDeleter{participant_});
  if (!subscriber) throw std::runtime_error("Fast DDS refused to create a subscriber");
  return subscriber;
}

DataWriter* Participant::CreateWriter(Topic* topic, const DataWriterQos& qos,
                                      DataWriterListener* listener, const StatusMask& mask,
                                      Publisher* publisher) {
  DataWriterQos sized = qos;
  if (discovery_ == Discovery::kStatic && sized.endpoint().user_defined_id <= 0) {
    sized.endpoint().user_defined_id = next_user_id_++;
  }
  if (!shaped()) {
    return CountWriter(
        (publisher ? publisher : publisher_)->create_datawriter(topic, sized, listener, mask),
        topic);
  }
  if (sizing_.flow_period_ms > 0) {
    sized.publish_mode().kind = ASYNCHRONOUS_PUBLISH_MODE;
    sized.publish_mode().flow_controller_name = kLinkFlowController;
    int priority = 0;
    for (const auto& p : sizing_.priorities) {
      if (p.topic == topic->get_name()) priority = p.priority;
    }
    sized.properties().properties().emplace_back("fastdds.sfc.priority", std::to_string(priority));
  }
  // A status (a few kB) goes out in fragments, paced by the flow controller: with a
  // history of one, the next status replaced it before its last fragment left, and a
  // status published faster than the link carries it never arrived at all.
  if (topic->get_name() == kExecutorStatusTopic && sized.history().kind == KEEP_LAST_HISTORY_QOS &&
      sized.history().depth < kLinkDepth) {
    sized.history().depth = kLinkDepth;
    if (sized.resource_limits().max_samples_per_instance > 0) {
      sized.resource_limits().max_samples_per_instance = kLinkDepth;
    }
  }
  auto& times = sized.reliable_writer_qos().times;
  times.heartbeatPeriod = Seconds(sizing_.heartbeat_s);
  times.nackSupressionDuration = Seconds(sizing_.nack_suppression_s);
  return CountWriter(
      (publisher ? publisher : publisher_)->create_datawriter(topic, sized, listener, mask), topic);
}

// Hands a reader's samples to its owner's listener one drain at a time: the drain
// after set_listener and a middleware thread must not take samples at once, or two
// writes of one writer could be applied out of order. No lock is held while the
// owner takes samples: Fast DDS calls on_data_available holding the reader's own
// mutex, and take() needs that mutex, so a lock held across both would deadlock a
// reader created just as data arrives. A call that finds a drain under way only
// marks more data, and the drain under way takes it before it ends.
class Participant::SerializedListener : public DataReaderListener {
 public:
  explicit SerializedListener(DataReaderListener* inner) : inner_(inner) {}
  void on_data_available(DataReader* r) override {
    {
      std::lock_guard<std::mutex> lock(drain_mutex_);
      if (draining_) {
        more_ = true;
        return;
      }
      draining_ = true;
    }
    for (;;) {
      inner_->on_data_available(r);
      std::lock_guard<std::mutex> lock(drain_mutex_);
      if (!more_) {
        draining_ = false;
        return;
      }
      more_ = false;
    }
  }
  void on_subscription_matched(DataReader* r, const SubscriptionMatchedStatus& s) override {
    Forward(&DataReaderListener::on_subscription_matched, r, s);
  }
  void on_sample_lost(DataReader* r, const SampleLostStatus& s) override {
    Forward(&DataReaderListener::on_sample_lost, r, s);
  }
  void on_sample_rejected(DataReader* r, const SampleRejectedStatus& s) override {
    Forward(&DataReaderListener::on_sample_rejected, r, s);
  }
  void on_liveliness_changed(DataReader* r, const LivelinessChangedStatus& s) override {
    Forward(&DataReaderListener::on_liveliness_changed, r, s);
  }
  void on_requested_deadline_missed(DataReader* r,
                                    const RequestedDeadlineMissedStatus& s) override {
    Forward(&DataReaderListener::on_requested_deadline_missed, r, s);
  }
  void on_requested_incompatible_qos(DataReader* r,
                                     const RequestedIncompatibleQosStatus& s) override {
    Forward(&DataReaderListener::on_requested_incompatible_qos, r, s);
  }

 private:
  // Status callbacks come one at a time, as they did before the data drain lost its lock.
  template <typename Status>
  void Forward(void (DataReaderListener::*callback)(DataReader*, const Status&), DataReader* r,
               const Status& s) {
    std::lock_guard<std::mutex> lock(status_mutex_);
    (inner_->*callback)(r, s);
  }

  DataReaderListener* inner_;
  std::mutex drain_mutex_;
  bool draining_ = false;
  bool more_ = false;
  std::mutex status_mutex_;
};

DataReader* Participant::CreateReader(Topic* topic, const DataReaderQos& qos,
                                      DataReaderListener* listener, const StatusMask& mask,
                                      DataReader** out, Subscriber* subscriber) {
  Subscriber* sub = subscriber ? subscriber : subscriber_;
  DataReaderQos sized = qos;
  if (discovery_ == Discovery::kStatic && sized.endpoint().user_defined_id <= 0) {
    sized.endpoint().user_defined_id = next_user_id_++;
  }
  if (shaped()) {
    auto& times = sized.reliable_reader_qos().times;
    times.initialAcknackDelay = Seconds(sizing_.initial_acknack_s);
    times.heartbeatResponseDelay = Seconds(sizing_.heartbeat_response_s);
  }
  *out = sub->create_datareader(topic, sized, nullptr, StatusMask::none());
  if (!*out) return nullptr;
  if (listener) {
    // Owned here: a reader's owner detaches it (set_listener(nullptr)) before
    // deleting the reader, and the participant outlives its readers.
    serialized_.push_back(std::make_unique<SerializedListener>(listener));
    SerializedListener* wrapper = serialized_.back().get();
    (*out)->set_listener(wrapper, mask);
    wrapper->on_data_available(*out);
  }
  return *out;
}

Topic* Participant::GetTopic(const std::string& name, TypeSupport generated) {
  for (Topic* topic : topics_) {
    if (topic->get_name() == name) return topic;
  }
  // Whatever a writer on the domain sends, reading it must not throw (GuardedType).
  TypeSupport type(new GuardedType(std::move(generated)));
  if (participant_->find_type(type.get_type_name()).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("Fast DDS refused to register type " + type.get_type_name());
  }
  Topic* topic = participant_->create_topic(name, type.get_type_name(), TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error("Fast DDS refused to create topic " + name);
  topics_.push_back(topic);
  return topic;
}

}  // namespace jig::dds
