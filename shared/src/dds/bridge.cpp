#include <fmt/format.h>
#include <jig/dds/bridge.h>
#include <jig/dds/endpoint.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/topics.h>
#include <jig/idl/activityPubSubTypes.h>
#include <jig/idl/chatPubSubTypes.h>
#include <jig/idl/executorPubSubTypes.h>
#include <jig/idl/factPubSubTypes.h>
#include <jig/idl/fixturePubSubTypes.h>
#include <jig/idl/linkPubSubTypes.h>
#include <jig/idl/planningPubSubTypes.h>
#include <jig/idl/worldPubSubTypes.h>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <iostream>
#include <optional>
#include <stdexcept>

namespace jig::dds {

using namespace eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

// The link endpoints' user ids (static EDP): topic i writes as kFirstLinkId + 2 i and
// reads as kFirstLinkId + 2 i + 1, the same on both bridges.
constexpr std::int16_t kFirstLinkId = 100;

struct TopicSpec;

template <typename PubSub>
std::unique_ptr<Bridge::Relay> MakeRelay(Participant& local, Participant& link,
                                         const TopicSpec& spec, std::int16_t id, double period);

struct TopicSpec {
  const char* topic;
  std::function<TypeSupport()> type;
  std::function<DataWriterQos()> writer_qos;
  std::function<DataReaderQos()> reader_qos;
  bool keyed;
  // The relay of this topic's type (`period`: the least time between samples towards the
  // link, 0 for every one).
  std::unique_ptr<Bridge::Relay> (*make)(Participant& local, Participant& link,
                                         const TopicSpec& spec, std::int16_t id, double period);
};

template <typename PubSub>
TopicSpec Spec(const char* topic, DataWriterQos (*writer_qos)(), DataReaderQos (*reader_qos)(),
               bool keyed = true) {
  return {topic,      [] { return TypeSupport(new PubSub()); },
          writer_qos, reader_qos,
          keyed,      &MakeRelay<PubSub>};
}

const std::vector<TopicSpec>& Specs() {
  static const std::vector<TopicSpec> kSpecs = {
      Spec<idl::ExecutorCommandMsgPubSubType>(kEStopTopic, ExecutorCommandsWriterQos,
                                              ExecutorCommandsReaderQos),
      Spec<idl::ExecutorCommandMsgPubSubType>(kExecutorCommandsTopic, ExecutorCommandsWriterQos,
                                              ExecutorCommandsReaderQos),
      Spec<idl::LinkStatsMsgPubSubType>(kLinkStatsTopic, LinkStatsWriterQos, LinkStatsReaderQos),
      Spec<idl::FixtureMsgPubSubType>(kFixturesTopic, FixturesWriterQos, FixturesReaderQos),
      Spec<idl::ActivityMsgPubSubType>(kActivityTopic, ActivityWriterQos, ActivityReaderQos),
      Spec<idl::FactMsgPubSubType>(kFactsTopic, FactsWriterQos, FactsReaderQos),
      Spec<idl::PlanRequestMsgPubSubType>(kPlanRequestsTopic, PlanRequestsWriterQos,
                                          PlanRequestsReaderQos),
      Spec<idl::PlanResultMsgPubSubType>(kPlanResultsTopic, PlanResultsWriterQos,
                                         PlanResultsReaderQos),
      Spec<idl::RobotDescriptionMsgPubSubType>(kRobotDescriptionTopic, RobotDescriptionWriterQos,
                                               RobotDescriptionReaderQos),
      Spec<idl::WorldMapMsgPubSubType>(kWorldMapTopic, WorldMapWriterQos, WorldMapReaderQos),
      Spec<idl::ChatMsgPubSubType>(kChatTopic, ChatWriterQos, ChatReaderQos, /*keyed=*/false),
      Spec<idl::ExecutorStatusMsgPubSubType>(kExecutorStatusTopic, ExecutorStatusWriterQos,
                                             ExecutorStatusReaderQos),
      Spec<idl::RobotStateMsgPubSubType>(kRobotStateTopic, RobotStateWriterQos,
                                         RobotStateReaderQos),
  };
  return kSpecs;
}

std::string EndpointXml(bool writer, std::int16_t id, const TopicSpec& spec) {
  const DataWriterQos qos = spec.writer_qos();
  const char* tag = writer ? "writer" : "reader";
  return fmt::format(
      "    <{0}>\n      <userId>{1}</userId>\n      <topicName>{2}</topicName>\n"
      "      <topicDataType>{3}</topicDataType>\n      <topicKind>{4}</topicKind>\n"
      "      <reliabilityQos>{5}</reliabilityQos>\n      <durabilityQos>{6}</durabilityQos>\n"
      "    </{0}>\n",
      tag, id, spec.topic, spec.type()->getName(), spec.keyed ? "WITH_KEY" : "NO_KEY",
      qos.reliability().kind == RELIABLE_RELIABILITY_QOS ? "RELIABLE_RELIABILITY_QOS"
                                                         : "BEST_EFFORT_RELIABILITY_QOS",
      qos.durability().kind == TRANSIENT_LOCAL_DURABILITY_QOS ? "TRANSIENT_LOCAL_DURABILITY_QOS"
                                                              : "VOLATILE_DURABILITY_QOS");
}

// Topics whose samples are a value per instance that a repeat of it does not change:
// the link's reliable writer already delivered the last one.
bool SkipsRepeats(const std::string& topic) {
  return topic == kFixturesTopic || topic == kFactsTopic || topic == kPlanResultsTopic ||
         topic == kRobotDescriptionTopic || topic == kWorldMapTopic;
}

template <typename Qos>
Qos WithoutDataSharing(Qos qos) {
  // The two sides' namespaces share /dev/shm: nothing of a bridge goes through it.
  qos.data_sharing().off();
  return qos;
}

}  // namespace

const std::vector<std::string>& BridgedTopics() {
  static const std::vector<std::string> kTopics = [] {
    std::vector<std::string> topics;
    for (const auto& s : Specs()) topics.push_back(s.topic);
    return topics;
  }();
  return kTopics;
}

std::string BridgeStaticXml() {
  std::string x = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<staticdiscovery>\n";
  x += fmt::format("  <participant>\n    <name>{}</name>\n", kBridgeName);
  for (std::size_t i = 0; i < Specs().size(); ++i) {
    const auto id = static_cast<std::int16_t>(kFirstLinkId + 2 * i);
    x += EndpointXml(true, id, Specs()[i]);
    x += EndpointXml(false, static_cast<std::int16_t>(id + 1), Specs()[i]);
  }
  return x + "  </participant>\n</staticdiscovery>\n";
}

class Bridge::Relay {
 public:
  virtual ~Relay() = default;
  virtual void Flush(Clock::time_point now) = 0;
  virtual BridgeCounts counts() const = 0;
  virtual int LinkMatches() const = 0;
  virtual const std::string& topic() const = 0;
};

namespace {

// One topic, both ways: a writer and a reader on each participant. The reader of one
// participant writes through the writer of the other, and skips what its own
// participant's writer wrote (the other way's relayed samples).
template <typename PubSub>
class TypedRelay : public Bridge::Relay {
  using Msg = typename PubSub::type;

 public:
  TypedRelay(Participant& local, Participant& link, const TopicSpec& spec, std::int16_t link_id,
             double state_period_s)
      : topic_(spec.topic),
        keyed_(spec.keyed),
        skip_repeats_(SkipsRepeats(spec.topic)),
        period_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(state_period_s))) {
    Topic* local_topic = local.GetTopic(spec.topic, spec.type());
    Topic* link_topic = link.GetTopic(spec.topic, spec.type());
    Publisher* local_publisher = nullptr;
    Subscriber* local_subscriber = nullptr;
    if (topic_ == kFixturesTopic) {
      // Sessions read every partition but their own: the bridge writes in one of its own
      // and reads them all (its own writer's samples are skipped below).
      PublisherQos pub = PUBLISHER_QOS_DEFAULT;
      pub.partition().push_back(FixturesWriterPartition(NewSessionId()).c_str());
      SubscriberQos sub = SUBSCRIBER_QOS_DEFAULT;
      sub.partition().push_back("jig.*");
      publisher_ = local.CreatePublisher(pub);
      subscriber_ = local.CreateSubscriber(sub);
      local_publisher = publisher_.get();
      local_subscriber = subscriber_.get();
    }
    DataWriterQos link_writer_qos = WithoutDataSharing(spec.writer_qos());
    link_writer_qos.endpoint().user_defined_id = link_id;
    DataReaderQos link_reader_qos = WithoutDataSharing(spec.reader_qos());
    link_reader_qos.endpoint().user_defined_id = static_cast<std::int16_t>(link_id + 1);
    const std::string what = std::string(kBridgeName) + " " + spec.topic;
    local_writer_.Open(local, local_topic, WithoutDataSharing(spec.writer_qos()), what + " (local)",
                       &matched_, StatusMask::publication_matched(), local_publisher);
    link_writer_.Open(link, link_topic, link_writer_qos, what + " (link)");
    to_link_.owner = this;
    to_link_.to_link = true;
    to_link_.target = link_writer_.get();
    to_link_.own = local_writer_->get_instance_handle();
    to_local_.owner = this;
    to_local_.to_link = false;
    to_local_.target = local_writer_.get();
    to_local_.own = link_writer_->get_instance_handle();
    to_link_.reader.Open(local, local_topic, WithoutDataSharing(spec.reader_qos()), &to_link_,
                         StatusMask::data_available(), what + " (local)", local_subscriber);
    to_local_.reader.Open(link, link_topic, link_reader_qos, &to_local_,
                          StatusMask::data_available(), what + " (link)");
  }

  ~TypedRelay() override {
    // Readers first: no listener may write through a writer that is gone.
    to_link_.reader.Close();
    to_local_.reader.Close();
  }

  void Flush(Clock::time_point now) override {
    if (topic_ == kFixturesTopic && matched_.republish.exchange(false)) RepublishLocal();
    if (period_.count() <= 0) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_ && now >= next_) Send(to_link_, *pending_, now);
  }

  BridgeCounts counts() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return counts_;
  }

  int LinkMatches() const override {
    PublicationMatchedStatus pub;
    SubscriptionMatchedStatus sub;
    int n = 0;
    if (link_writer_->get_publication_matched_status(pub) == ReturnCode_t::RETCODE_OK) {
      n += pub.current_count;
    }
    if (to_local_.reader->get_subscription_matched_status(sub) == ReturnCode_t::RETCODE_OK) {
      n += sub.current_count;
    }
    return n;
  }

  const std::string& topic() const override { return topic_; }

 private:
  struct Matched : public DataWriterListener {
    std::atomic<bool> republish{false};
    void on_publication_matched(DataWriter*, const PublicationMatchedStatus& s) override {
      if (s.current_count_change > 0) republish = true;
    }
  };

  struct Direction : public DataReaderListener {
    TypedRelay* owner = nullptr;
    bool to_link = false;
    Reader reader;
    DataWriter* target = nullptr;
    InstanceHandle_t own;
    // The last sample written per instance (keyed topics): a disposal of the instance
    // needs its key, and a repeat of it is not sent again.
    std::map<InstanceHandle_t, Msg> last;
    void on_data_available(DataReader* r) override {
      try {
        owner->OnData(*this, r);
      } catch (const std::exception& e) {
        std::cerr << "jig-bridge: error while relaying " << owner->topic_ << ": " << e.what()
                  << '\n';
      } catch (...) {
      }
    }
  };

  void OnData(Direction& d, DataReader* reader) {
    Msg msg;
    SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.publication_handle == d.own) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      if (!info.valid_data) {
        if (!keyed_ || info.instance_state != NOT_ALIVE_DISPOSED_INSTANCE_STATE) continue;
        auto it = d.last.find(info.instance_handle);
        if (it == d.last.end()) continue;
        // A writer on this side disposed the instance: so does the other side's copy.
        d.target->dispose(&it->second, HANDLE_NIL);
        d.last.erase(it);
        if (d.to_link && pending_) pending_.reset();
        ++counts_.disposed;
        continue;
      }
      const auto now = Clock::now();
      if (d.to_link && period_.count() > 0) {
        // Decimated: the latest goes when its turn comes (a newer one replaces it).
        if (now >= next_) {
          Send(d, msg, now);
        } else {
          if (pending_) ++counts_.decimated;
          pending_ = msg;
        }
        continue;
      }
      if (d.to_link && keyed_ && skip_repeats_) {
        // Neither what went across last, nor what came from across (a session here
        // re-published the far side's version): the far side holds it already.
        auto sent = d.last.find(info.instance_handle);
        auto came = to_local_.last.find(info.instance_handle);
        if ((sent != d.last.end() && sent->second == msg) ||
            (came != to_local_.last.end() && came->second == msg)) {
          ++counts_.unchanged;
          continue;
        }
      }
      if (keyed_) d.last[info.instance_handle] = msg;
      Write(d, msg);
    }
  }

  // A fixture session re-publishes what it holds when a reader is matched (a late joiner
  // may have missed it). What this side's sessions wrote is held by the bridge (the last
  // it sent across): written here too for a new local reader, so that a late joiner on
  // this side gets it also when the session that wrote it is gone. The merge is
  // payload-based, so a copy changes nothing where the version is known.
  void RepublishLocal() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [handle, msg] : to_link_.last) {
      if (local_writer_->write(&msg, HANDLE_NIL) != ReturnCode_t::RETCODE_OK) {
        std::cerr << "jig-bridge: Fast DDS refused to re-publish a " << topic_ << " sample\n";
      }
    }
  }

  // Caller holds mutex_.
  void Send(Direction& d, Msg msg, Clock::time_point now) {
    next_ = now + period_;
    pending_.reset();
    Write(d, msg);
  }

  // Caller holds mutex_.
  void Write(Direction& d, Msg& msg) {
    if (d.target->write(&msg, HANDLE_NIL) != ReturnCode_t::RETCODE_OK) {
      std::cerr << "jig-bridge: Fast DDS refused to relay a " << topic_ << " sample\n";
      return;
    }
    ++(d.to_link ? counts_.to_link : counts_.to_local);
  }

  std::string topic_;
  bool keyed_;
  bool skip_repeats_;
  Clock::duration period_;
  PublisherPtr publisher_;
  SubscriberPtr subscriber_;
  Matched matched_;
  // Writers before the directions: their readers go first.
  Writer local_writer_;
  Writer link_writer_;
  Direction to_link_;
  Direction to_local_;
  mutable std::mutex mutex_;
  BridgeCounts counts_;
  std::optional<Msg> pending_;
  Clock::time_point next_{};
};

template <typename PubSub>
std::unique_ptr<Bridge::Relay> MakeRelay(Participant& local, Participant& link,
                                         const TopicSpec& spec, std::int16_t id, double period) {
  return std::make_unique<TypedRelay<PubSub>>(local, link, spec, id, period);
}

}  // namespace

Bridge::Bridge(const BridgeOptions& options) {
  const link::LinkProfile& profile = link::FindLinkProfile(options.profile);
  if (options.link_address.empty() || options.peer_address.empty()) {
    throw std::invalid_argument("a bridge needs its link address and its peer's (got '" +
                                options.link_address + "' and '" + options.peer_address + "')");
  }
  if (options.local_domain == options.link_domain) {
    throw std::invalid_argument("the link's domain must differ from the local one (both " +
                                std::to_string(options.local_domain) + ")");
  }
  // The link's participant first: the first of a process is participant 0 of its domain,
  // the port the other bridge announces itself to.
  ParticipantOptions remote;
  remote.domain = options.link_domain;
  remote.name = kBridgeName;
  remote.transport = Transport::kUdp;
  remote.interfaces = {options.link_address};
  remote.initial_peers = {options.peer_address};
  remote.participant_id = options.link_participant_id;
  remote.peer_participant_id = options.peer_participant_id;
  remote.link = profile.name;
  remote.side = options.side;
  remote.discovery = options.discovery;
  if (options.discovery == Discovery::kStatic) remote.static_endpoints_xml = BridgeStaticXml();
  link_ = std::make_unique<Participant>(remote);

  ParticipantOptions local;
  local.domain = options.local_domain;
  local.name = kBridgeName;
  local.transport = Transport::kUdp;
  local.interfaces = {options.local_address};
  local.initial_peers = {options.local_address};
  local_ = std::make_unique<Participant>(local);

  // Unshaped, every state crosses unless a rate was asked for.
  double state_period = 0;
  if (options.state_hz > 0) {
    state_period = 1.0 / options.state_hz;
  } else if (profile.shaped() && profile.robot_state_hz > 0) {
    state_period = 1.0 / profile.robot_state_hz;
  }
  const auto& specs = Specs();
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const TopicSpec& s = specs[i];
    const auto id = static_cast<std::int16_t>(kFirstLinkId + 2 * i);
    // Only the robot state is decimated towards the link.
    const double period = std::string(s.topic) == kRobotStateTopic ? state_period : 0;
    relays_.push_back(s.make(*local_, *link_, s, id, period));
  }
  ticker_ = std::thread([this] { Tick(); });
}

Bridge::~Bridge() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  ticker_.join();
  relays_.clear();
}

void Bridge::Tick() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, std::chrono::milliseconds(20));
    if (stop_) break;
    lock.unlock();
    const auto now = Clock::now();
    for (auto& r : relays_) r->Flush(now);
    lock.lock();
  }
}

std::map<std::string, BridgeCounts> Bridge::Counts() const {
  std::map<std::string, BridgeCounts> out;
  for (const auto& r : relays_) out[r->topic()] = r->counts();
  return out;
}

int Bridge::LinkMatches() const {
  int n = 0;
  for (const auto& r : relays_) n += r->LinkMatches();
  return n;
}

}  // namespace jig::dds
