#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace jig::dds {

/** Topic names. */
inline constexpr const char* kFixturesTopic = "jig/fixtures";
inline constexpr const char* kActivityTopic = "jig/activity";
inline constexpr const char* kWorldMapTopic = "jig/world_map";
inline constexpr const char* kPlanRequestsTopic = "jig/plan_requests";
inline constexpr const char* kPlanResultsTopic = "jig/plan_results";
inline constexpr const char* kRobotStateTopic = "jig/robot_state";
/** The robot's joint names, once (RobotDescriptionMsg): not repeated in every state. */
inline constexpr const char* kRobotDescriptionTopic = "jig/robot_description";
inline constexpr const char* kExecutorCommandsTopic = "jig/executor_commands";
/** Emergency stops (ExecutorCommandMsg, QoS of the executor commands): every role may
 * write it, and the executor takes nothing but a stop from it; the release is an
 * executor command. */
inline constexpr const char* kEStopTopic = "jig/estop";
inline constexpr const char* kExecutorStatusTopic = "jig/executor_status";
inline constexpr const char* kChatTopic = "jig/chat";
/** World-model facts operators set (FactMsg, one instance per fact name). */
inline constexpr const char* kFactsTopic = "jig/facts";
/** The simulator's truth about its task objects (TaskTruthMsg), for the judge only: not
 * for operators, who have what the robot senses (robot state) and their fixtures. */
inline constexpr const char* kTruthTopic = "jig/truth";
/** The link as each end measures it (LinkStatsMsg, one instance per participant): round
 * trip, bytes per second each way and per topic, when it last changed state. */
inline constexpr const char* kLinkStatsTopic = "jig/link_stats";
/** The truth's own partition: a reader in the default partition (an operator's) never
 * matches it; access control (scripts/pki) lets only the judge read it. */
inline constexpr const char* kTruthPartition = "jig.truth";

/** Fixtures: reliable, transient-local (late joiners get the state), one sample
 * kept per instance, no limit on the number of fixtures. */
eprosima::fastdds::dds::DataWriterQos FixturesWriterQos();
eprosima::fastdds::dds::DataReaderQos FixturesReaderQos();

/** Activity: reliable, volatile, last value per operator. */
eprosima::fastdds::dds::DataWriterQos ActivityWriterQos();
eprosima::fastdds::dds::DataReaderQos ActivityReaderQos();

/** Plan requests: reliable, volatile (the planner answers what it receives; a
 * client is told when no planner is matched). */
eprosima::fastdds::dds::DataWriterQos PlanRequestsWriterQos();
eprosima::fastdds::dds::DataReaderQos PlanRequestsReaderQos();

/** Plan results: reliable, transient-local, last result per request id, so every
 * operator, also a late one, sees every plan. */
eprosima::fastdds::dds::DataWriterQos PlanResultsWriterQos();
eprosima::fastdds::dds::DataReaderQos PlanResultsReaderQos();

/** World map: reliable, transient-local (a planner that starts later still gets
 * the map), the last map kept per scene. Samples are large (OctoMap bytes). */
eprosima::fastdds::dds::DataWriterQos WorldMapWriterQos();
eprosima::fastdds::dds::DataReaderQos WorldMapReaderQos();

/** Robot state: best effort, last sample (a newer one supersedes a lost one). */
eprosima::fastdds::dds::DataWriterQos RobotStateWriterQos();
eprosima::fastdds::dds::DataReaderQos RobotStateReaderQos();

/** Robot description: reliable, transient local (a late joiner gets it), the latest per
 * robot. */
eprosima::fastdds::dds::DataWriterQos RobotDescriptionWriterQos();
eprosima::fastdds::dds::DataReaderQos RobotDescriptionReaderQos();

/** Executor commands: reliable, volatile, every command kept until taken. */
eprosima::fastdds::dds::DataWriterQos ExecutorCommandsWriterQos();
eprosima::fastdds::dds::DataReaderQos ExecutorCommandsReaderQos();

/** Executor status: reliable, transient-local, the latest per robot. */
eprosima::fastdds::dds::DataWriterQos ExecutorStatusWriterQos();
eprosima::fastdds::dds::DataReaderQos ExecutorStatusReaderQos();

/** Truth: reliable, transient local, the latest sample per robot (a few Hz). */
eprosima::fastdds::dds::DataWriterQos TruthWriterQos();
eprosima::fastdds::dds::DataReaderQos TruthReaderQos();

/** Voice loop: reliable, transient-local, every line kept (a late joiner hears
 * what was said). */
/** How many of the latest chat lines a session keeps for operators who join later. */
inline constexpr int kChatTranscriptLines = 256;
/** Reliable, transient local, the latest kChatTranscriptLines lines (a session may say any
 * number of lines; a late joiner hears the latest ones). */
eprosima::fastdds::dds::DataWriterQos ChatWriterQos();
eprosima::fastdds::dds::DataReaderQos ChatReaderQos();

/** Facts: reliable, transient-local (a late joiner gets every fact), the latest setting
 * per fact kept by each writer; readers keep every sample until the latest-wins rule has
 * seen it (several operators set one fact). */
eprosima::fastdds::dds::DataWriterQos FactsWriterQos();
eprosima::fastdds::dds::DataReaderQos FactsReaderQos();

/** Link statistics: best effort, volatile, the latest sample per participant (the next
 * one supersedes a lost one; a late joiner waits one period). */
eprosima::fastdds::dds::DataWriterQos LinkStatsWriterQos();
eprosima::fastdds::dds::DataReaderQos LinkStatsReaderQos();

}  // namespace jig::dds
