// jig-test-inject: publishes one hand-made fixture sample, bypassing every local
// check, the way a faulty or foreign implementation might. Test helper only.
#include <jig/core/cli.h>
#include <jig/core/fixture_store.h>
#include <jig/core/text.h>
#include <jig/dds/endpoint.h>
#include <jig/dds/fixture_conversion.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/participant.h>
#include <jig/dds/topics.h>
#include <jig/idl/fixturePubSubTypes.h>

#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

using namespace eprosima::fastdds::dds;

namespace {

// The fixture type with one byte of every serialised sample replaced: what a faulty
// or hostile writer puts on the wire, which no reader can deserialise.
class HostileFixtureType : public jig::idl::FixtureMsgPubSubType {
 public:
  HostileFixtureType(std::size_t offset, unsigned char value) : offset_(offset), value_(value) {}
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    if (!FixtureMsgPubSubType::serialize(data, payload)) return false;
    if (offset_ < payload->length) payload->data[offset_] = value_;
    return true;
  }

 private:
  std::size_t offset_;
  unsigned char value_;
};

std::vector<unsigned char> Bytes(jig::idl::FixtureMsg msg) {
  jig::idl::FixtureMsgPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  type.serialize(&msg, &payload);
  return {payload.data, payload.data + payload.length};
}

}  // namespace

int main(int argc, char** argv) {
  std::string name, kind = "GraspCylinder", author = "mallory", parent = "world", identity;
  std::map<std::string, std::string> params;
  std::map<std::string, double> overrides;
  int domain = 0, readers = 1;
  unsigned long generation = 1, revision = 1, base = 0;
  bool deleted = false;
  std::string hostile;
  CLI::App app(
      "Publishes one hand-made fixture sample, bypassing every local check, the way a "
      "faulty or foreign implementation might. Test helper only.",
      "jig-test-inject");
  jig::core::AddDomainOption(app, &domain);
  app.add_option("--name", name, "the fixture")->required();
  app.add_option("--kind", kind, "its kind (default GraspCylinder)");
  app.add_option("--author", author, "the author it claims (default mallory)");
  app.add_option("--parent", parent, "its parent as sent (default world)");
  app.add_option("--generation", generation, "its generation (default 1)");
  app.add_option("--revision", revision, "its revision (default 1)");
  app.add_option("--base", base, "the revision it claims to be made from (default 0)");
  app.add_option("--readers", readers, "fixture readers to wait for before writing (default 1)");
  app.add_flag("--deleted", deleted, "send it as a tombstone");
  app.add_option("--hostile", hostile,
                 "send it unreadable: 'encapsulation' (an unknown one) or 'boolean' (its "
                 "deleted flag the byte 2)")
      ->check(CLI::IsMember({"encapsulation", "boolean"}));
  app.add_option("--identity", identity,
                 "with --security: the identity to load (default jig-test-inject)");
  const auto key_value = [](const std::string& option, const std::string& kv) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument(option + " needs k=v (got '" + kv + "')");
    return std::make_pair(kv.substr(0, eq), kv.substr(eq + 1));
  };
  app.add_option_function<std::vector<std::string>>(
         "--param",
         [&](const std::vector<std::string>& values) {
           for (const auto& v : values) params.insert(key_value("--param", v));
         },
         "a parameter as text, before the store's checks; repeatable")
      ->type_name("K=V")
      ->allow_extra_args(false);
  app.add_option_function<std::vector<std::string>>(
         "--override",
         [&](const std::vector<std::string>& values) {
           for (const auto& v : values) {
             const auto [key, number] = key_value("--override", v);
             overrides[key] = jig::core::ParseNumber(number, "--override " + key);
           }
         },
         "a numeric parameter replaced on the wire, after the checks; repeatable")
      ->type_name("K=NUMBER")
      ->allow_extra_args(false);
  if (const auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;
  try {
    jig::core::FixtureStore store;
    jig::core::Author who{author, 99};
    jig::core::Fixture f = store.PrepareCreate(who, kind, name, jig::core::FrameRef::World(),
                                               jig::core::Pose{}, params);
    f.stamp.generation = static_cast<std::uint32_t>(generation);
    f.stamp.revision = revision;
    f.stamp.base_revision = base;
    f.deleted = deleted;
    jig::idl::FixtureMsg msg = jig::dds::ToMsg(f);
    msg.parent(parent);
    for (auto& p : msg.params()) {
      if (overrides.count(p.name())) p.numbers() = {overrides[p.name()]};
    }
    jig::dds::ParticipantOptions options =
        jig::dds::ParticipantOptions::FromEnv(domain, "jig-test-inject");
    options.identity = identity;
    jig::dds::Participant participant(options);
    TypeSupport type(new jig::idl::FixtureMsgPubSubType());
    if (hostile == "encapsulation") {
      // The representation identifier's low byte: 0x07 is no CDR kind.
      type = TypeSupport(new HostileFixtureType(1, 0x07));
    } else if (hostile == "boolean") {
      // The one byte that differs between the sample and its tombstone is the flag.
      jig::idl::FixtureMsg other = msg;
      other.deleted(!msg.deleted());
      const auto a = Bytes(msg), b = Bytes(other);
      std::size_t at = 0;
      while (at < a.size() && at < b.size() && a[at] == b[at]) ++at;
      type = TypeSupport(new HostileFixtureType(at, 0x02));
    }
    Topic* topic = participant.GetTopic(jig::dds::kFixturesTopic, type);
    PublisherQos pub_qos = PUBLISHER_QOS_DEFAULT;
    pub_qos.partition().push_back(jig::dds::FixturesWriterPartition(99).c_str());
    const jig::dds::PublisherPtr publisher = participant.CreatePublisher(pub_qos);
    jig::dds::Writer writer;
    writer.Open(participant, topic, jig::dds::FixturesWriterQos(), "fixture " + name, nullptr,
                StatusMask::none(), publisher.get());
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (writer.MatchedReaders() < readers && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (writer.MatchedReaders() < readers) throw std::runtime_error("no readers matched");
    writer.Write(&msg, "fixture " + name);
    writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
    std::cout << "injected " << name << " r" << revision << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "jig-test-inject: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
