// Every IDL type jig receives from the network: the first byte picks the type, the rest
// is the sample's serialised payload (encapsulation, then CDR) as a reader gets it off the
// wire. Each is read as jig's readers read it (the generated type behind GuardedType),
// then converted to jig's own form and validated as its receiver does.
//
// JIG_FUZZ_CDR_SEEDS=DIR writes one seed per type (a sample of each, serialised) and exits.
#include <jig/core/fixture_kind.h>
#include <jig/core/fixture_store.h>
#include <jig/dds/activity_conversion.h>
#include <jig/dds/executor_command_conversion.h>
#include <jig/dds/executor_status_conversion.h>
#include <jig/dds/fact_conversion.h>
#include <jig/dds/fixture_conversion.h>
#include <jig/dds/guarded_type.h>
#include <jig/dds/link_stats_conversion.h>
#include <jig/dds/plan_request_conversion.h>
#include <jig/dds/plan_result_conversion.h>
#include <jig/dds/robot_description_conversion.h>
#include <jig/dds/robot_state_conversion.h>
#include <jig/dds/teleprog_ack_conversion.h>
#include <jig/dds/teleprog_command_conversion.h>
#include <jig/dds/teleprog_control_conversion.h>
#include <jig/dds/teleprog_sample_conversion.h>
#include <jig/dds/truth_conversion.h>
#include <jig/dds/world_map_conversion.h>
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
#include <jig/teleprog/command.h>
#include <jig/world/scene.h>
#include <octomap/OcTree.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using eprosima::fastdds::dds::TypeSupport;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using namespace jig;

struct Entry {
  const char* name;
  std::function<void(SerializedPayload_t&)> read;
  std::function<std::vector<std::uint8_t>()> seed;
};

template <class PubSub, class Msg>
std::vector<std::uint8_t> Serialise(Msg msg) {
  PubSub type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  if (!type.serialize(&msg, &payload)) std::abort();
  return {payload.data, payload.data + payload.length};
}

// Reads a payload as a jig reader does; `convert` then does the receiver's conversion
// and checks. A refusal (std::invalid_argument, with its reason) is what a receiver
// logs and drops; anything else escaping is a defect.
template <class PubSub, class Msg>
Entry Make(const char* name, std::function<void(const Msg&)> convert, Msg example) {
  return {name,
          [convert](SerializedPayload_t& payload) {
            dds::GuardedType type(TypeSupport(new PubSub()));
            Msg msg;
            if (!type.deserialize(&payload, &msg)) return;
            try {
              convert(msg);
            } catch (const std::invalid_argument&) {
            }
          },
          [example] { return Serialise<PubSub>(example); }};
}

idl::FixtureMsg ExampleFixture() {
  core::FixtureStore store;
  return dds::ToMsg(store.PrepareCreate(core::Author{"ana", 42}, "Axis", "Axis1",
                                        core::FrameRef::World(),
                                        core::Pose::FromXyzRpy(1, 2, 3, 0.1, 0.2, 0.3),
                                        {{"center", "0 0 0"},
                                         {"points", "1 0 0; 0 1 0; -1 0 0; 0 -1 0"},
                                         {"labels", "min:0 max:3.14 goal:1.57"},
                                         {"target", "GraspCylinder1"}}));
}

idl::WorldMapMsg ExampleMap() {
  octomap::OcTree tree(0.1);
  tree.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  tree.updateNode(octomap::point3d(0.45f, 0.05f, 0.25f), true);
  world::WorldMap map;
  map.scene = "valves";
  map.revision = 1;
  map.resolution = 0.1;
  map.octree = world::EncodeOctree(tree);
  return dds::ToMsg(map);
}

idl::PlanRequestMsg ExampleRequest() {
  plan::PlanRequest request;
  request.id = "ben-1";
  request.operator_name = "ben";
  request.start = Eigen::VectorXd::Zero(3);
  request.steps = plan::ParsePlanSteps(
      "Plan(to=GraspCylinder1.pregrasp)\nPlan(along=GraspCylinder1.approach, "
      "to=GraspCylinder1.grasp)");
  return dds::ToMsg(request);
}

const std::vector<Entry>& Entries() {
  static const std::vector<Entry> entries = {
      Make<idl::FixtureMsgPubSubType, idl::FixtureMsg>(
          "fixture",
          [](const idl::FixtureMsg& m) {
            // As FixtureSession's receiver: the shape, then the kind registry.
            core::KindRegistry::Builtin().Validate(dds::FromMsg(m));
          },
          ExampleFixture()),
      Make<idl::ActivityMsgPubSubType, idl::ActivityMsg>(
          "activity", [](const idl::ActivityMsg& m) { dds::FromMsg(m); }, {}),
      Make<idl::ChatMsgPubSubType, idl::ChatMsg>("chat", [](const idl::ChatMsg&) {}, {}),
      Make<idl::FactMsgPubSubType, idl::FactMsg>(
          "fact", [](const idl::FactMsg& m) { dds::FromMsg(m); }, {}),
      Make<idl::RobotDescriptionMsgPubSubType, idl::RobotDescriptionMsg>(
          "robot_description", [](const idl::RobotDescriptionMsg& m) { dds::FromMsg(m); }, {}),
      Make<idl::RobotStateMsgPubSubType, idl::RobotStateMsg>(
          "robot_state", [](const idl::RobotStateMsg& m) { dds::FromMsg(m); }, {}),
      Make<idl::ExecutorCommandMsgPubSubType, idl::ExecutorCommandMsg>(
          "executor_command", [](const idl::ExecutorCommandMsg& m) { dds::FromMsg(m); }, {}),
      Make<idl::ExecutorStatusMsgPubSubType, idl::ExecutorStatusMsg>(
          "executor_status", [](const idl::ExecutorStatusMsg& m) { dds::FromMsg(m); }, {}),
      Make<idl::LinkStatsMsgPubSubType, idl::LinkStatsMsg>(
          "link_stats", [](const idl::LinkStatsMsg& m) { dds::FromMsg(m); }, {}),
      Make<idl::PlanRequestMsgPubSubType, idl::PlanRequestMsg>(
          "plan_request", [](const idl::PlanRequestMsg& m) { dds::FromMsg(m); }, ExampleRequest()),
      Make<idl::PlanResultMsgPubSubType, idl::PlanResultMsg>(
          "plan_result", [](const idl::PlanResultMsg& m) { dds::FromMsg(m); }, {}),
      Make<idl::TeleCommandMsgPubSubType, idl::TeleCommandMsg>(
          "teleprog_command",
          [](const idl::TeleCommandMsg& m) {
            for (const auto& command : dds::FromMsg(m)) teleprog::Validate(command);
          },
          {}),
      Make<idl::TeleAckMsgPubSubType, idl::TeleAckMsg>(
          "teleprog_ack", [](const idl::TeleAckMsg& m) { dds::FromMsg(m); }, {}),
      Make<idl::TeleSampleMsgPubSubType, idl::TeleSampleMsg>(
          "teleprog_sample", [](const idl::TeleSampleMsg& m) { dds::FromMsg(m); }, {}),
      Make<idl::TeleControlMsgPubSubType, idl::TeleControlMsg>(
          "teleprog_control", [](const idl::TeleControlMsg& m) { dds::FromMsg(m); }, {}),
      Make<idl::TaskTruthMsgPubSubType, idl::TaskTruthMsg>(
          "truth", [](const idl::TaskTruthMsg& m) { dds::FromMsg(m); }, {}),
      Make<idl::WorldMapMsgPubSubType, idl::WorldMapMsg>(
          "world_map",
          [](const idl::WorldMapMsg& m) {
            // As the planner, the executor and the client read a map.
            world::DecodeOctree(dds::FromMsg(m).octree);
          },
          ExampleMap()),
  };
  return entries;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("JIG_FUZZ_CDR_SEEDS");
  if (!dir) return 0;
  const auto& entries = Entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    std::vector<std::uint8_t> bytes = entries[i].seed();
    bytes.insert(bytes.begin(), static_cast<std::uint8_t>(i));
    std::ofstream(std::string(dir) + "/" + entries[i].name, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }
  std::exit(0);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto& entries = Entries();
  const Entry& entry = entries[data[0] % entries.size()];
  SerializedPayload_t payload(static_cast<std::uint32_t>(size - 1));
  if (size > 1) std::memcpy(payload.data, data + 1, size - 1);
  payload.length = static_cast<std::uint32_t>(size - 1);
  entry.read(payload);
  return 0;
}
