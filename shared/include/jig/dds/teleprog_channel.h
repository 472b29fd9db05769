#pragma once

#include <jig/dds/endpoint.h>
#include <jig/dds/participant.h>
#include <jig/dds/teleprog_control_conversion.h>
#include <jig/teleprog/command.h>
#include <jig/teleprog/report.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace jig::dds {

/** The user ids of the teleprogramming endpoints (Fast DDS static EDP keys an endpoint
 * by its participant's name and this id). */
namespace teleprog_ids {
constexpr std::int16_t kStationCommands = 1;  ///< station's writer of commands
constexpr std::int16_t kStationControl = 2;   ///< station's writer of resumes and edits
constexpr std::int16_t kStationAcks = 3;      ///< station's reader of acknowledgements
constexpr std::int16_t kStationActual = 4;    ///< station's reader of actual samples
constexpr std::int16_t kSiteCommands = 11;
constexpr std::int16_t kSiteControl = 12;
constexpr std::int16_t kSiteAcks = 13;
constexpr std::int16_t kSiteActual = 14;
}  // namespace teleprog_ids

/** The reader and writer QoS of teleprogramming topic `topic` (jig/teleprog_control:
 * reliable, kept until taken; jig/teleprog_commands, _acks, _actual: best effort, the
 * station's resends and the site's idempotence by id making good what is lost),
 * without the user ids static discovery keys the channels' endpoints by (for the
 * recorder and the replayer). @throws std::invalid_argument for another topic. */
eprosima::fastdds::dds::DataReaderQos TeleprogReaderQos(const std::string& topic);
eprosima::fastdds::dds::DataWriterQos TeleprogWriterQos(const std::string& topic);

/** The participant name of the remote site (the executor). */
inline constexpr const char* kTeleprogSiteName = "jig-executor";

/** Fast DDS static EDP XML describing the teleprogramming endpoints of the remote site
 * (participant `jig-executor`) and of each operator's station (participant `jig:NAME`
 * for NAME in `operators`): the only endpoints that match under Discovery::kStatic. */
std::string TeleprogStaticXml(const std::vector<std::string>& operators);

/** The master station's end of teleprogramming: commands (in batches) and control out,
 * the remote site's failure reports and site reports (actual samples with the
 * acknowledgements) in. The callbacks run on a middleware
 * thread, one at a time per topic; what they throw is logged, never passed to Fast DDS. */
class TeleprogStationChannel {
 public:
  /** @throws std::runtime_error if Fast DDS refuses a reader or writer. */
  TeleprogStationChannel(Participant& participant, std::function<void(const teleprog::Ack&)> on_ack,
                         std::function<void(const teleprog::SiteReport&)> on_report);
  ~TeleprogStationChannel();
  TeleprogStationChannel(const TeleprogStationChannel&) = delete;
  TeleprogStationChannel& operator=(const TeleprogStationChannel&) = delete;

  /** Sends `commands` (in id order) in as few samples as teleprog::SplitIntoBatches
   * makes; returns the bytes of their serialized payloads.
   * @pre teleprog::Validate passes for each. @throws std::runtime_error if a write fails. */
  std::size_t Send(const std::vector<teleprog::Command>& commands);
  /** Samples written on the commands topic. */
  std::size_t batches() const { return batches_; }
  /** Sends `control` with the next control id. @throws as ToMsg, or if the write fails. */
  void Control(TeleprogControl control);
  /** Whether a remote site reads the commands and writes acknowledgements. */
  bool SiteMatched() const;
  /** Waits until SiteMatched(), at most `timeout`; returns whether it is. */
  bool WaitForSite(std::chrono::milliseconds timeout) const;

 private:
  class Listener;
  Participant& participant_;
  std::function<void(const teleprog::Ack&)> on_ack_;
  std::function<void(const teleprog::SiteReport&)> on_report_;
  std::uint32_t next_control_ = 1;
  std::size_t batches_ = 0;
  std::unique_ptr<Listener> ack_listener_, sample_listener_;
  Writer command_writer_, control_writer_;
  Reader ack_reader_, sample_reader_;  // last: closed first
};

/** The remote site's end: commands (each of a batch in turn) and control in, failure
 * reports and site reports out. Control messages are passed on once per id. Callbacks as above. */
class TeleprogSiteChannel {
 public:
  /** @throws std::runtime_error if Fast DDS refuses a reader or writer. */
  TeleprogSiteChannel(Participant& participant,
                      std::function<void(const teleprog::Command&)> on_command,
                      std::function<void(const TeleprogControl&)> on_control);
  ~TeleprogSiteChannel();
  TeleprogSiteChannel(const TeleprogSiteChannel&) = delete;
  TeleprogSiteChannel& operator=(const TeleprogSiteChannel&) = delete;

  /** Returns the bytes of the serialized payload. @throws std::runtime_error if the
   * write fails. */
  std::size_t Send(const teleprog::Ack& ack);
  std::size_t Send(const teleprog::SiteReport& report);
  /** Stations whose commands this site reads. */
  int Stations() const;

 private:
  class Listener;
  Participant& participant_;
  std::function<void(const teleprog::Command&)> on_command_;
  std::function<void(const TeleprogControl&)> on_control_;
  std::set<std::pair<std::string, std::uint32_t>> controls_seen_;  // writer, id
  std::unique_ptr<Listener> command_listener_, control_listener_;
  Writer ack_writer_, sample_writer_;
  Reader command_reader_, control_reader_;  // last: closed first
};

}  // namespace jig::dds
