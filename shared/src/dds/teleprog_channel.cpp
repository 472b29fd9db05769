#include <fmt/format.h>
#include <jig/dds/teleprog_ack_conversion.h>
#include <jig/dds/teleprog_channel.h>
#include <jig/dds/teleprog_command_conversion.h>
#include <jig/dds/teleprog_sample_conversion.h>
#include <jig/idl/teleprogPubSubTypes.h>
#include <jig/teleprog/encoding.h>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace jig::dds {

using namespace eprosima::fastdds::dds;

namespace {

// Control: reliable, each kept until taken (a lost one is repaired at the heartbeat the
// participant's link sizing sets); the station waits for the site before it sends, so
// nothing needs keeping for late joiners.
template <typename Qos>
Qos Reliable(Qos qos, std::int16_t id) {
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = VOLATILE_DURABILITY_QOS;
  qos.history().kind = KEEP_ALL_HISTORY_QOS;
  qos.endpoint().user_defined_id = id;
  // Across the link, never through shared memory on the same host: static discovery
  // describes no data-sharing, and a shaped link must carry every sample.
  qos.data_sharing().off();
  return qos;
}

// Commands, acknowledgements and site reports: best effort, so that no heartbeat or
// ACKNACK crosses the link for them. A lost command is sent again by the station when
// its acknowledgement does not come (the site is idempotent by id); a lost
// acknowledgement is answered again at that duplicate. The depth keeps what the flow
// controller has not sent yet, and what a listener has not taken.
template <typename Qos>
Qos Latest(Qos qos, std::int16_t id) {
  qos.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = VOLATILE_DURABILITY_QOS;
  qos.history().kind = KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 32;
  qos.endpoint().user_defined_id = id;
  qos.data_sharing().off();
  return qos;
}

struct EndpointXml {
  bool writer;
  std::int16_t id;
  const char* topic;
  std::string type;
  bool reliable;
};

std::string ParticipantXml(const std::string& name, const std::vector<EndpointXml>& endpoints) {
  std::string x = fmt::format("  <participant>\n    <name>{}</name>\n", name);
  for (const auto& e : endpoints) {
    const char* tag = e.writer ? "writer" : "reader";
    x += fmt::format(
        "    <{0}>\n      <userId>{1}</userId>\n      <topicName>{2}</topicName>\n"
        "      <topicDataType>{3}</topicDataType>\n      <topicKind>NO_KEY</topicKind>\n"
        "      <reliabilityQos>{4}</reliabilityQos>\n"
        "      <durabilityQos>VOLATILE_DURABILITY_QOS</durabilityQos>\n    </{0}>\n",
        tag, e.id, e.topic, e.type,
        e.reliable ? "RELIABLE_RELIABILITY_QOS" : "BEST_EFFORT_RELIABILITY_QOS");
  }
  return x + "  </participant>\n";
}

std::string Guid(const SampleInfo& info) {
  std::ostringstream out;
  out << info.sample_identity.writer_guid();
  return out.str();
}

}  // namespace

namespace {

bool IsTeleprogTopic(const std::string& topic, bool* reliable) {
  *reliable = topic == kTeleprogControlTopic;
  if (topic == kTeleprogCommandsTopic || topic == kTeleprogControlTopic ||
      topic == kTeleprogAcksTopic || topic == kTeleprogActualTopic) {
    return true;
  }
  throw std::invalid_argument("not a teleprogramming topic (got '" + topic + "')");
}

}  // namespace

DataReaderQos TeleprogReaderQos(const std::string& topic) {
  bool reliable = true;
  IsTeleprogTopic(topic, &reliable);
  return reliable ? Reliable(DATAREADER_QOS_DEFAULT, -1) : Latest(DATAREADER_QOS_DEFAULT, -1);
}

DataWriterQos TeleprogWriterQos(const std::string& topic) {
  bool reliable = true;
  IsTeleprogTopic(topic, &reliable);
  return reliable ? Reliable(DATAWRITER_QOS_DEFAULT, -1) : Latest(DATAWRITER_QOS_DEFAULT, -1);
}

std::string TeleprogStaticXml(const std::vector<std::string>& operators) {
  namespace ids = teleprog_ids;
  const std::string command = idl::TeleCommandMsgPubSubType().getName();
  const std::string control = idl::TeleControlMsgPubSubType().getName();
  const std::string ack = idl::TeleAckMsgPubSubType().getName();
  const std::string sample = idl::TeleSampleMsgPubSubType().getName();
  std::string x = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<staticdiscovery>\n";
  x += ParticipantXml(kTeleprogSiteName,
                      {{false, ids::kSiteCommands, kTeleprogCommandsTopic, command, false},
                       {false, ids::kSiteControl, kTeleprogControlTopic, control, true},
                       {true, ids::kSiteAcks, kTeleprogAcksTopic, ack, false},
                       {true, ids::kSiteActual, kTeleprogActualTopic, sample, false}});
  for (const auto& name : operators) {
    x += ParticipantXml("jig:" + name,
                        {{true, ids::kStationCommands, kTeleprogCommandsTopic, command, false},
                         {true, ids::kStationControl, kTeleprogControlTopic, control, true},
                         {false, ids::kStationAcks, kTeleprogAcksTopic, ack, false},
                         {false, ids::kStationActual, kTeleprogActualTopic, sample, false}});
  }
  return x + "</staticdiscovery>\n";
}

// Takes every sample of one reader and hands it on; nothing escapes to Fast DDS.
class TeleprogStationChannel::Listener : public DataReaderListener {
 public:
  Listener(TeleprogStationChannel* owner, bool acks) : owner_(owner), acks_(acks) {}
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    try {
      if (acks_) {
        idl::TeleAckMsg msg;
        while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
          if (info.valid_data && owner_->on_ack_) owner_->on_ack_(FromMsg(msg));
        }
      } else {
        idl::TeleSampleMsg msg;
        while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
          if (info.valid_data && owner_->on_report_) owner_->on_report_(FromMsg(msg));
        }
      }
    } catch (const std::exception& e) {
      std::cerr << "jig: error while reading the remote site's "
                << (acks_ ? "acknowledgements" : "actual positions") << ": " << e.what() << '\n';
    } catch (...) {
    }
  }

 private:
  TeleprogStationChannel* owner_;
  bool acks_;
};

TeleprogStationChannel::TeleprogStationChannel(
    Participant& participant, std::function<void(const teleprog::Ack&)> on_ack,
    std::function<void(const teleprog::SiteReport&)> on_report)
    : participant_(participant), on_ack_(std::move(on_ack)), on_report_(std::move(on_report)) {
  namespace ids = teleprog_ids;
  ack_listener_ = std::make_unique<Listener>(this, true);
  sample_listener_ = std::make_unique<Listener>(this, false);
  command_writer_.Open(participant_,
                       participant_.GetTopic(kTeleprogCommandsTopic,
                                             TypeSupport(new idl::TeleCommandMsgPubSubType())),
                       Latest(DATAWRITER_QOS_DEFAULT, ids::kStationCommands),
                       "teleprogramming commands");
  control_writer_.Open(participant_,
                       participant_.GetTopic(kTeleprogControlTopic,
                                             TypeSupport(new idl::TeleControlMsgPubSubType())),
                       Reliable(DATAWRITER_QOS_DEFAULT, ids::kStationControl),
                       "teleprogramming control");
  ack_reader_.Open(
      participant_,
      participant_.GetTopic(kTeleprogAcksTopic, TypeSupport(new idl::TeleAckMsgPubSubType())),
      Latest(DATAREADER_QOS_DEFAULT, ids::kStationAcks), ack_listener_.get(),
      StatusMask::data_available(), "teleprogramming acknowledgements");
  sample_reader_.Open(
      participant_,
      participant_.GetTopic(kTeleprogActualTopic, TypeSupport(new idl::TeleSampleMsgPubSubType())),
      Latest(DATAREADER_QOS_DEFAULT, ids::kStationActual), sample_listener_.get(),
      StatusMask::data_available(), "teleprogramming actual positions");
}

TeleprogStationChannel::~TeleprogStationChannel() = default;

std::size_t TeleprogStationChannel::Send(const std::vector<teleprog::Command>& commands) {
  std::size_t bytes = 0;
  for (const auto& batch : teleprog::SplitIntoBatches(commands)) {
    idl::TeleCommandMsg msg = ToMsg(batch);
    command_writer_.Write(&msg, "teleprogramming command " + std::to_string(batch.front().id));
    bytes += SerializedSize(msg);
    ++batches_;
  }
  return bytes;
}

void TeleprogStationChannel::Control(TeleprogControl control) {
  control.id = next_control_;
  idl::TeleControlMsg msg = ToMsg(control);
  control_writer_.Write(&msg, "teleprogramming control");
  ++next_control_;
}

bool TeleprogStationChannel::SiteMatched() const {
  SubscriptionMatchedStatus acks;
  if (ack_reader_->get_subscription_matched_status(acks) != ReturnCode_t::RETCODE_OK) return false;
  return command_writer_.MatchedReaders() > 0 && acks.current_count > 0;
}

bool TeleprogStationChannel::WaitForSite(std::chrono::milliseconds timeout) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!SiteMatched()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

class TeleprogSiteChannel::Listener : public DataReaderListener {
 public:
  Listener(TeleprogSiteChannel* owner, bool commands) : owner_(owner), commands_(commands) {}
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    try {
      if (commands_) {
        idl::TeleCommandMsg msg;
        while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data || !owner_->on_command_) continue;
          for (const auto& c : FromMsg(msg)) owner_->on_command_(c);
        }
      } else {
        idl::TeleControlMsg msg;
        while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          if (!owner_->controls_seen_.insert({Guid(info), msg.id()}).second) continue;
          if (owner_->on_control_) owner_->on_control_(FromMsg(msg));
        }
      }
    } catch (const std::exception& e) {
      std::cerr << "jig: error while reading the station's " << (commands_ ? "commands" : "control")
                << ": " << e.what() << '\n';
    } catch (...) {
    }
  }

 private:
  TeleprogSiteChannel* owner_;
  bool commands_;
};

TeleprogSiteChannel::TeleprogSiteChannel(Participant& participant,
                                         std::function<void(const teleprog::Command&)> on_command,
                                         std::function<void(const TeleprogControl&)> on_control)
    : participant_(participant),
      on_command_(std::move(on_command)),
      on_control_(std::move(on_control)) {
  namespace ids = teleprog_ids;
  command_listener_ = std::make_unique<Listener>(this, true);
  control_listener_ = std::make_unique<Listener>(this, false);
  ack_writer_.Open(
      participant_,
      participant_.GetTopic(kTeleprogAcksTopic, TypeSupport(new idl::TeleAckMsgPubSubType())),
      Latest(DATAWRITER_QOS_DEFAULT, ids::kSiteAcks), "teleprogramming acknowledgements");
  sample_writer_.Open(
      participant_,
      participant_.GetTopic(kTeleprogActualTopic, TypeSupport(new idl::TeleSampleMsgPubSubType())),
      Latest(DATAWRITER_QOS_DEFAULT, ids::kSiteActual), "teleprogramming actual positions");
  command_reader_.Open(participant_,
                       participant_.GetTopic(kTeleprogCommandsTopic,
                                             TypeSupport(new idl::TeleCommandMsgPubSubType())),
                       Latest(DATAREADER_QOS_DEFAULT, ids::kSiteCommands), command_listener_.get(),
                       StatusMask::data_available(), "teleprogramming commands");
  control_reader_.Open(participant_,
                       participant_.GetTopic(kTeleprogControlTopic,
                                             TypeSupport(new idl::TeleControlMsgPubSubType())),
                       Reliable(DATAREADER_QOS_DEFAULT, ids::kSiteControl), control_listener_.get(),
                       StatusMask::data_available(), "teleprogramming control");
}

TeleprogSiteChannel::~TeleprogSiteChannel() = default;

std::size_t TeleprogSiteChannel::Send(const teleprog::Ack& ack) {
  idl::TeleAckMsg msg = ToMsg(ack);
  ack_writer_.Write(&msg, "teleprogramming acknowledgement");
  return SerializedSize(msg);
}

std::size_t TeleprogSiteChannel::Send(const teleprog::SiteReport& report) {
  idl::TeleSampleMsg msg = ToMsg(report);
  sample_writer_.Write(&msg, "teleprogramming actual position");
  return SerializedSize(msg);
}

int TeleprogSiteChannel::Stations() const {
  SubscriptionMatchedStatus status;
  if (command_reader_->get_subscription_matched_status(status) != ReturnCode_t::RETCODE_OK) {
    return 0;
  }
  return status.current_count;
}

}  // namespace jig::dds
