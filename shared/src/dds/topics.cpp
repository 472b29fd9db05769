#include <jig/dds/topics.h>

namespace jig::dds {

using namespace eprosima::fastdds::dds;

namespace {

// Keyed types with unbounded members: dynamic memory, no preallocated cap, and
// no instance limit (the default of 10 instances would drop fixtures).
template <typename Qos>
void UnlimitedInstances(Qos& qos) {
  qos.history().kind = KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  qos.resource_limits().max_instances = 0;
  qos.resource_limits().max_samples = 0;
  qos.resource_limits().max_samples_per_instance = 1;
  qos.resource_limits().allocated_samples = 64;
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
}

// A keyed topic's reader or writer QoS (`qos` is the default one) with the given
// reliability and durability, its instances unlimited.
template <typename Qos>
Qos Keyed(Qos qos, ReliabilityQosPolicyKind reliability, DurabilityQosPolicyKind durability) {
  qos.reliability().kind = reliability;
  qos.durability().kind = durability;
  UnlimitedInstances(qos);
  return qos;
}

// Every sample kept, until taken (readers) or for late joiners (writers).
template <typename Qos>
Qos KeepAll(Qos qos) {
  qos.history().kind = KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_samples_per_instance = 0;
  return qos;
}

// A chat line is an unkeyed sample, each one kept for late joiners.
template <typename Qos>
Qos Transcript(Qos qos) {
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = KEEP_ALL_HISTORY_QOS;
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return qos;
}

}  // namespace

DataWriterQos FixturesWriterQos() {
  DataWriterQos qos =
      Keyed(DATAWRITER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS);
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 200000000);
  return qos;
}

DataReaderQos FixturesReaderQos() {
  // Several writers write one instance: a reader history of one sample per
  // instance would replace a winning sample by a later-arriving losing one
  // before it is taken, and the copies would diverge. Keep every sample until
  // the merge rule has seen it.
  return KeepAll(
      Keyed(DATAREADER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS));
}

DataWriterQos ActivityWriterQos() {
  return Keyed(DATAWRITER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS);
}

DataReaderQos ActivityReaderQos() {
  return Keyed(DATAREADER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS);
}

DataWriterQos PlanRequestsWriterQos() {
  // Kept for late joiners: a recorder that matches a client after the planner did still gets
  // the request. The planner's reader is volatile, so it never sees a request twice.
  return Keyed(DATAWRITER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS);
}
DataReaderQos PlanRequestsReaderQos() { return ActivityReaderQos(); }
DataWriterQos PlanResultsWriterQos() { return FixturesWriterQos(); }
DataReaderQos PlanResultsReaderQos() { return FixturesReaderQos(); }

DataWriterQos WorldMapWriterQos() {
  return Keyed(DATAWRITER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS);
}

DataReaderQos WorldMapReaderQos() {
  return Keyed(DATAREADER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS);
}

DataWriterQos RobotStateWriterQos() {
  return Keyed(DATAWRITER_QOS_DEFAULT, BEST_EFFORT_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS);
}
DataReaderQos RobotStateReaderQos() {
  return Keyed(DATAREADER_QOS_DEFAULT, BEST_EFFORT_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS);
}
DataWriterQos RobotDescriptionWriterQos() { return WorldMapWriterQos(); }
DataReaderQos RobotDescriptionReaderQos() { return WorldMapReaderQos(); }
// Commands are kept for an executor that comes back after a crash: one sent while it was
// down reaches it when it returns (it runs none it ran before, nor any older than its run).
DataWriterQos ExecutorCommandsWriterQos() {
  return Keyed(DATAWRITER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS);
}
DataReaderQos ExecutorCommandsReaderQos() {
  return KeepAll(
      Keyed(DATAREADER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS));
}
DataWriterQos ExecutorStatusWriterQos() { return FixturesWriterQos(); }
DataReaderQos ExecutorStatusReaderQos() {
  return Keyed(DATAREADER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS);
}

DataWriterQos LinkStatsWriterQos() { return RobotStateWriterQos(); }
DataReaderQos LinkStatsReaderQos() { return RobotStateReaderQos(); }

DataWriterQos TruthWriterQos() { return WorldMapWriterQos(); }
DataReaderQos TruthReaderQos() { return WorldMapReaderQos(); }

DataWriterQos ChatWriterQos() {
  // Keeping all would fill the writer's history after Fast DDS' default 400 samples of the one
  // instance, and every line after that would be refused.
  DataWriterQos qos = Transcript(DATAWRITER_QOS_DEFAULT);
  qos.history().kind = KEEP_LAST_HISTORY_QOS;
  qos.history().depth = kChatTranscriptLines;
  return qos;
}

DataReaderQos ChatReaderQos() { return Transcript(DATAREADER_QOS_DEFAULT); }

// Several operators set one fact, as several write one fixture: the same QoS and the same
// reason for keeping every sample on the reader's side.
DataWriterQos FactsWriterQos() { return FixturesWriterQos(); }
DataReaderQos FactsReaderQos() { return FixturesReaderQos(); }

}  // namespace jig::dds
