#include <jig/dds/teleprog_ack_conversion.h>
#include <jig/dds/teleprog_channel.h>
#include <jig/dds/teleprog_command_conversion.h>
#include <jig/dds/teleprog_sample_conversion.h>
#include <jig/dds/topics.h>
#include <jig/idl/activityPubSubTypes.h>
#include <jig/idl/chatPubSubTypes.h>
#include <jig/idl/executorPubSubTypes.h>
#include <jig/idl/factPubSubTypes.h>
#include <jig/idl/fixturePubSubTypes.h>
#include <jig/idl/linkPubSubTypes.h>
#include <jig/idl/planningPubSubTypes.h>
#include <jig/idl/teleprogPubSubTypes.h>
#include <jig/idl/truthPubSubTypes.h>
#include <jig/idl/worldPubSubTypes.h>
#include <jig/recorder/recorded_topics.h>

namespace jig::recorder {

using namespace eprosima::fastdds::dds;

namespace {

// A recorder takes every sample as it arrives; a history of one per instance
// could replace a sample before the listener took it.
DataReaderQos KeepEverySample(DataReaderQos qos) {
  qos.history().kind = KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_samples_per_instance = 0;
  qos.resource_limits().max_samples = 0;
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return qos;
}

// Also the samples a writer sent before the recorder matched it.
DataReaderQos FromHistory(DataReaderQos qos) {
  qos.durability().kind = eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  return qos;
}

template <typename PubSubType>
RecordedTopic Topic(const char* name, DataReaderQos reader, DataWriterQos writer,
                    bool partitioned = false, std::string partition = "") {
  return {name,
          [] { return TypeSupport(new PubSubType()); },
          KeepEverySample(std::move(reader)),
          std::move(writer),
          partitioned,
          std::move(partition)};
}

}  // namespace

const std::vector<RecordedTopic>& RecordedTopics() {
  static const std::vector<RecordedTopic> topics = {
      Topic<idl::FixtureMsgPubSubType>(dds::kFixturesTopic, dds::FixturesReaderQos(),
                                       dds::FixturesWriterQos(), true),
      Topic<idl::ActivityMsgPubSubType>(dds::kActivityTopic, dds::ActivityReaderQos(),
                                        dds::ActivityWriterQos()),
      Topic<idl::WorldMapMsgPubSubType>(dds::kWorldMapTopic, dds::WorldMapReaderQos(),
                                        dds::WorldMapWriterQos()),
      Topic<idl::PlanRequestMsgPubSubType>(dds::kPlanRequestsTopic,
                                           FromHistory(dds::PlanRequestsReaderQos()),
                                           dds::PlanRequestsWriterQos()),
      Topic<idl::PlanResultMsgPubSubType>(dds::kPlanResultsTopic, dds::PlanResultsReaderQos(),
                                          dds::PlanResultsWriterQos()),
      Topic<idl::RobotStateMsgPubSubType>(dds::kRobotStateTopic, dds::RobotStateReaderQos(),
                                          dds::RobotStateWriterQos()),
      Topic<idl::RobotDescriptionMsgPubSubType>(dds::kRobotDescriptionTopic,
                                                dds::RobotDescriptionReaderQos(),
                                                dds::RobotDescriptionWriterQos()),
      Topic<idl::ExecutorCommandMsgPubSubType>(dds::kExecutorCommandsTopic,
                                               dds::ExecutorCommandsReaderQos(),
                                               dds::ExecutorCommandsWriterQos()),
      Topic<idl::ExecutorCommandMsgPubSubType>(dds::kEStopTopic, dds::ExecutorCommandsReaderQos(),
                                               dds::ExecutorCommandsWriterQos()),
      Topic<idl::ExecutorStatusMsgPubSubType>(dds::kExecutorStatusTopic,
                                              dds::ExecutorStatusReaderQos(),
                                              dds::ExecutorStatusWriterQos()),
      Topic<idl::ChatMsgPubSubType>(dds::kChatTopic, dds::ChatReaderQos(), dds::ChatWriterQos()),
      Topic<idl::FactMsgPubSubType>(dds::kFactsTopic, dds::FactsReaderQos(), dds::FactsWriterQos()),
      Topic<idl::LinkStatsMsgPubSubType>(dds::kLinkStatsTopic, dds::LinkStatsReaderQos(),
                                         dds::LinkStatsWriterQos()),
      Topic<idl::TaskTruthMsgPubSubType>(dds::kTruthTopic, dds::TruthReaderQos(),
                                         dds::TruthWriterQos(), false, dds::kTruthPartition),
      Topic<idl::TeleCommandMsgPubSubType>(dds::kTeleprogCommandsTopic,
                                           dds::TeleprogReaderQos(dds::kTeleprogCommandsTopic),
                                           dds::TeleprogWriterQos(dds::kTeleprogCommandsTopic)),
      Topic<idl::TeleControlMsgPubSubType>(dds::kTeleprogControlTopic,
                                           dds::TeleprogReaderQos(dds::kTeleprogControlTopic),
                                           dds::TeleprogWriterQos(dds::kTeleprogControlTopic)),
      Topic<idl::TeleAckMsgPubSubType>(dds::kTeleprogAcksTopic,
                                       dds::TeleprogReaderQos(dds::kTeleprogAcksTopic),
                                       dds::TeleprogWriterQos(dds::kTeleprogAcksTopic)),
      Topic<idl::TeleSampleMsgPubSubType>(dds::kTeleprogActualTopic,
                                          dds::TeleprogReaderQos(dds::kTeleprogActualTopic),
                                          dds::TeleprogWriterQos(dds::kTeleprogActualTopic)),
  };
  return topics;
}

}  // namespace jig::recorder
