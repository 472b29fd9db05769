// jig-test-inject: publishes one hand-made fixture sample, bypassing every local
// check, the way a faulty or foreign implementation might. Test helper only.
#include <chrono>
#include <iostream>
#include <string>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <jig/idl/fixturePubSubTypes.h>

#include "jig/core/fixture_store.h"
#include "jig/dds/fixture_conversion.h"
#include "jig/dds/fixture_session.h"
#include "jig/dds/participant.h"
#include "jig/dds/topics.h"

using namespace eprosima::fastdds::dds;

int main(int argc, char** argv) {
  std::string name, kind = "GraspCylinder", author = "mallory", parent = "world";
  std::map<std::string, std::string> params;
  std::map<std::string, double> overrides;
  int domain = 0, readers = 1;
  unsigned long generation = 1, revision = 1, base = 0;
  bool deleted = false;
  try {
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      auto v = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--help") {
        std::cout << "usage: jig-test-inject --domain N --name X [--kind K] [--author A] "
                     "[--generation G] [--revision R] [--base R] [--deleted] [--param k=v]... "
                     "[--override k=number]... [--readers N]\n";
        return 0;
      } else if (a == "--domain") domain = jig::dds::ParseDomain(v());
      else if (a == "--name") name = v();
      else if (a == "--kind") kind = v();
      else if (a == "--author") author = v();
      else if (a == "--parent") parent = v();
      else if (a == "--generation") generation = std::stoul(v());
      else if (a == "--revision") revision = std::stoul(v());
      else if (a == "--base") base = std::stoul(v());
      else if (a == "--readers") readers = std::stoi(v());
      else if (a == "--deleted") deleted = true;
      else if (a == "--param" || a == "--override") {
        std::string kv = v();
        auto eq = kv.find('=');
        if (eq == std::string::npos) throw std::invalid_argument(a + " needs k=v");
        if (a == "--param") params[kv.substr(0, eq)] = kv.substr(eq + 1);
        else overrides[kv.substr(0, eq)] = std::stod(kv.substr(eq + 1));
      } else throw std::invalid_argument("unknown option " + a);
    }
    if (name.empty()) throw std::invalid_argument("--name is required");
  } catch (const std::exception& e) {
    std::cerr << "jig-test-inject: " << e.what() << "\n";
    return 2;
  }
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
    jig::dds::Participant participant(jig::dds::ParticipantOptions::FromEnv(domain, "jig-test-inject"));
    Topic* topic = participant.GetTopic(jig::dds::kFixturesTopic,
                                        TypeSupport(new jig::idl::FixtureMsgPubSubType()));
    PublisherQos pub_qos = PUBLISHER_QOS_DEFAULT;
    pub_qos.partition().push_back(jig::dds::FixturesWriterPartition(99).c_str());
    Publisher* publisher = participant.get()->create_publisher(pub_qos);
    DataWriter* writer = publisher ? publisher->create_datawriter(topic, jig::dds::FixturesWriterQos()) : nullptr;
    if (!writer) throw std::runtime_error("cannot create writer");
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    PublicationMatchedStatus status;
    do {
      writer->get_publication_matched_status(status);
      if (status.current_count >= readers) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (std::chrono::steady_clock::now() < until);
    if (status.current_count < readers) throw std::runtime_error("no readers matched");
    if (!writer->write(&msg)) throw std::runtime_error("write refused");
    writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
    std::cout << "injected " << name << " r" << revision << std::endl;
    publisher->delete_datawriter(writer);
    participant.get()->delete_publisher(publisher);
  } catch (const std::exception& e) {
    std::cerr << "jig-test-inject: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
