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

}  // namespace

DataWriterQos FixturesWriterQos() {
  DataWriterQos qos = DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  UnlimitedInstances(qos);
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 200000000);
  return qos;
}

DataReaderQos FixturesReaderQos() {
  DataReaderQos qos = DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  UnlimitedInstances(qos);
  // Several writers write one instance: a reader history of one sample per
  // instance would replace a winning sample by a later-arriving losing one
  // before it is taken, and the copies would diverge. Keep every sample until
  // the merge rule has seen it.
  qos.history().kind = KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_samples_per_instance = 0;
  return qos;
}

DataWriterQos ActivityWriterQos() {
  DataWriterQos qos = DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = VOLATILE_DURABILITY_QOS;
  UnlimitedInstances(qos);
  return qos;
}

DataReaderQos ActivityReaderQos() {
  DataReaderQos qos = DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = VOLATILE_DURABILITY_QOS;
  UnlimitedInstances(qos);
  return qos;
}

DataWriterQos PlanRequestsWriterQos() { return ActivityWriterQos(); }
DataReaderQos PlanRequestsReaderQos() { return ActivityReaderQos(); }
DataWriterQos PlanResultsWriterQos() { return FixturesWriterQos(); }
DataReaderQos PlanResultsReaderQos() { return FixturesReaderQos(); }

DataWriterQos WorldMapWriterQos() {
  DataWriterQos qos = DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  UnlimitedInstances(qos);
  return qos;
}

DataReaderQos WorldMapReaderQos() {
  DataReaderQos qos = DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  UnlimitedInstances(qos);
  return qos;
}

DataWriterQos RobotStateWriterQos() {
  DataWriterQos qos = ActivityWriterQos();
  qos.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
  return qos;
}
DataReaderQos RobotStateReaderQos() {
  DataReaderQos qos = ActivityReaderQos();
  qos.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
  return qos;
}
DataWriterQos ExecutorCommandsWriterQos() { return ActivityWriterQos(); }
DataReaderQos ExecutorCommandsReaderQos() {
  DataReaderQos qos = ActivityReaderQos();
  qos.history().kind = KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_samples_per_instance = 0;
  return qos;
}
DataWriterQos ExecutorStatusWriterQos() { return FixturesWriterQos(); }
DataReaderQos ExecutorStatusReaderQos() {
  DataReaderQos qos = FixturesReaderQos();
  qos.history().kind = KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  qos.resource_limits().max_samples_per_instance = 1;
  return qos;
}

DataWriterQos ChatWriterQos() {
  DataWriterQos qos = DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = KEEP_ALL_HISTORY_QOS;
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return qos;
}

DataReaderQos ChatReaderQos() {
  DataReaderQos qos = DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = KEEP_ALL_HISTORY_QOS;
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return qos;
}

}  // namespace jig::dds
