#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <string>
#include <vector>

namespace jig::recorder {

/** One jig topic as the recorder reads it and the replayer writes it. */
struct RecordedTopic {
  std::string name;
  /** A new type support of the topic's IDL type. */
  std::function<eprosima::fastdds::dds::TypeSupport()> type;
  /** The topic's own reader QoS with every sample kept until taken. */
  eprosima::fastdds::dds::DataReaderQos reader_qos;
  eprosima::fastdds::dds::DataWriterQos writer_qos;
  /** Its writers publish in per-session partitions (the fixtures): read in every partition,
   * written in a partition of the replayer's own. */
  bool partitioned = false;
  /** Non-empty: its writer publishes in this one partition (the truth's), which the
   * recorder reads among every jig.* one and the replayer writes in again. */
  std::string partition;
};

/** Every jig topic (shared/include/jig/dds/topics.h), in a fixed order. */
const std::vector<RecordedTopic>& RecordedTopics();

}  // namespace jig::recorder
