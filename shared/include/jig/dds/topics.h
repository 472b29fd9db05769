#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace jig::dds {

/** Topic names. */
inline constexpr const char* kFixturesTopic = "jig/fixtures";
inline constexpr const char* kActivityTopic = "jig/activity";

/** Fixtures: reliable, transient-local (late joiners get the state), one sample
 * kept per instance, no limit on the number of fixtures. */
eprosima::fastdds::dds::DataWriterQos FixturesWriterQos();
eprosima::fastdds::dds::DataReaderQos FixturesReaderQos();

/** Activity: reliable, volatile, last value per operator. */
eprosima::fastdds::dds::DataWriterQos ActivityWriterQos();
eprosima::fastdds::dds::DataReaderQos ActivityReaderQos();

}  // namespace jig::dds
