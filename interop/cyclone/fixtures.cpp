// jig-cyclone-fixtures: a Cyclone DDS participant on jig's fixtures topic, built from the same
// idl/fixture.idl with Cyclone's idlc. It reads fixtures that jig writes and prints each decoded
// as it arrived, or writes one that jig's clients receive. Nothing of Fast DDS or jig's DDS edge
// is linked: what it sets (topic, type name, partitions, QoS, XCDR1) is what any foreign DDS
// participant must set (docs/topics.md).
#include <dds/dds.h>
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "fixture.h"

namespace {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

constexpr const char* kTopic = "jig/fixtures";
// jig's sessions write in jig.<16 hex digits> and read every jig.* partition but their own.
constexpr const char* kReaderPartition = "jig.*";

const char* const kKindNames[] = {"PARAM_NUMBER", "PARAM_TEXT",   "PARAM_VECTOR",
                                  "PARAM_POINTS", "PARAM_LABELS", "PARAM_NUMBERS"};

// jig's participants listen on 127.0.0.1 only (JIG_DDS_INTERFACES): so does this one, with
// multicast on the loopback (as Fast DDS uses it for discovery) and the loopback as a peer.
std::string LoopbackConfig() {
  return "<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
         "<NetworkInterface address=\"127.0.0.1\" multicast=\"true\"/>"
         "</Interfaces></General><Discovery><Peers><Peer address=\"127.0.0.1\"/></Peers>"
         "<ParticipantIndex>auto</ParticipantIndex></Discovery></Domain></CycloneDDS>";
}

void Check(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error(what + ": " + dds_strretcode(rc));
}

// One participant with the fixtures topic; deleted with everything in it.
class Participant {
 public:
  explicit Participant(int domain) {
    // CYCLONEDDS_URI, when set, configures the domain instead.
    if (std::getenv("CYCLONEDDS_URI") == nullptr) {
      domain_ = dds_create_domain(static_cast<dds_domainid_t>(domain), LoopbackConfig().c_str());
      Check(domain_, "cannot create Cyclone DDS domain " + std::to_string(domain));
    }
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    Check(participant_, "cannot create a participant on domain " + std::to_string(domain));
    dds_qos_t* qos = dds_create_qos();
    Qos(qos);
    topic_ = dds_create_topic(participant_, &jig_idl_FixtureMsg_desc, kTopic, qos, nullptr);
    dds_delete_qos(qos);
    Check(topic_, std::string("cannot create topic ") + kTopic);
  }
  ~Participant() {
    if (participant_ > 0) dds_delete(participant_);
    if (domain_ > 0) dds_delete(domain_);
  }
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // What jig's fixtures topic uses on both sides: reliable, transient local, XCDR1.
  static void Qos(dds_qos_t* qos) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
    dds_qset_data_representation(qos, 1, xcdr1);
  }

  dds_entity_t participant() const { return participant_; }
  dds_entity_t topic() const { return topic_; }

 private:
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
  dds_entity_t topic_ = 0;
};

Json Decoded(const jig_idl_FixtureMsg& m, const std::string& partition) {
  Json params = Json::array();
  for (uint32_t i = 0; i < m.params._length; ++i) {
    const jig_idl_ParamMsg& p = m.params._buffer[i];
    Json numbers = Json::array(), labels = Json::array();
    for (uint32_t k = 0; k < p.numbers._length; ++k) numbers.push_back(p.numbers._buffer[k]);
    for (uint32_t k = 0; k < p.labels._length; ++k) labels.push_back(p.labels._buffer[k]);
    const auto type = static_cast<unsigned>(p.type);
    params.push_back({{"name", p.name},
                      {"type", type < 6 ? kKindNames[type] : std::to_string(type)},
                      {"numbers", numbers},
                      {"text", p.text},
                      {"labels", labels}});
  }
  const jig_idl_WriteStampMsg& s = m.stamp;
  return {
      {"type", "fixture"},
      {"name", m.name},
      {"kind", m.kind},
      {"parent", m.parent},
      {"position", {m.pose.position.x, m.pose.position.y, m.pose.position.z}},
      {"orientation",
       {m.pose.orientation.w, m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z}},
      {"params", params},
      {"deleted", m.deleted},
      {"auto_named", m.auto_named},
      {"stamp",
       {{"generation", s.generation},
        {"revision", s.revision},
        {"base_revision", s.base_revision},
        {"base_author", s.base_author},
        {"base_session", s.base_session},
        {"author", s.author},
        {"session", s.session},
        {"stamp_ns", s.stamp_ns}}},
      {"reader_partition", partition}};
}

int Read(int domain, int count, double timeout_s, const std::atomic<bool>& stop) {
  Participant p(domain);
  dds_qos_t* qos = dds_create_qos();
  const char* partitions[] = {kReaderPartition};
  dds_qset_partition(qos, 1, partitions);
  dds_entity_t subscriber = dds_create_subscriber(p.participant(), qos, nullptr);
  Check(subscriber, "cannot create a subscriber in partition jig.*");
  dds_reset_qos(qos);
  Participant::Qos(qos);
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_entity_t reader = dds_create_reader(subscriber, p.topic(), qos, nullptr);
  dds_delete_qos(qos);
  Check(reader, "cannot create the fixtures reader");
  std::cerr << "jig-cyclone-fixtures: reading " << kTopic << " in partition " << kReaderPartition
            << " on domain " << domain << "\n";
  bool matched = false;
  int received = 0;
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (!stop && (count == 0 || received < count) && Clock::now() < deadline) {
    dds_subscription_matched_status_t status;
    if (dds_get_subscription_matched_status(reader, &status) == DDS_RETCODE_OK &&
        status.current_count > 0 && !matched) {
      matched = true;
      std::cout << Json{{"type", "matched"}, {"writers", status.current_count}}.dump() << std::endl;
    }
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
    Check(n, "cannot take fixtures");
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      std::cout
          << Decoded(*static_cast<const jig_idl_FixtureMsg*>(samples[i]), kReaderPartition).dump()
          << std::endl;
      ++received;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (count > 0 && received < count) {
    std::cerr << "jig-cyclone-fixtures: received " << received << " of " << count << " fixtures in "
              << jig::core::FormatFixed(timeout_s, 1) << " s\n";
    return 1;
  }
  return 0;
}

struct WriteOptions {
  std::string name, kind = "Point", parent = "world", author = "cyclone";
  std::vector<std::string> numbers, texts, vectors;
  std::string pose = "0 0 0 1 0 0 0";
  int readers = 1;
  double timeout_s = 20, linger_s = 1;
};

// NAME=VALUE.
std::pair<std::string, std::string> Split(const std::string& option, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument(option + " needs NAME=VALUE (got '" + text + "')");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::vector<double> Numbers(const std::string& what, const std::string& text) {
  std::vector<double> out;
  for (const std::string& word : jig::core::SplitWhitespace(text)) {
    out.push_back(jig::core::ParseNumber(word, what));
  }
  return out;
}

int Write(int domain, const WriteOptions& o, const std::atomic<bool>& stop) {
  // jig's readers exclude their own partition with bracket patterns that Cyclone does not
  // match (it knows `*` and `?` only): they also read jig.foreign.*, where this one writes.
  std::random_device rd;
  const std::uint64_t session = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  char partition[40];
  std::snprintf(partition, sizeof partition, "jig.foreign.%016llx",
                static_cast<unsigned long long>(session));

  // The message, as jig's conversion writes one: every parameter typed, the stamp of a
  // first create.
  std::vector<jig_idl_ParamMsg> params;
  std::vector<std::vector<double>> storage;
  std::vector<std::pair<std::string, std::string>> texts;
  const auto add = [&](const std::string& name, jig_idl_ParamKind type, std::vector<double> v,
                       const std::string& text) {
    storage.push_back(std::move(v));
    texts.emplace_back(name, text);
    params.push_back({});
    params.back().type = type;
  };
  for (const auto& t : o.numbers) {
    const auto [name, value] = Split("--number", t);
    add(name, jig_idl_PARAM_NUMBER, {jig::core::ParseNumber(value, "--number " + name)}, "");
  }
  for (const auto& t : o.vectors) {
    const auto [name, value] = Split("--vector", t);
    auto v = Numbers("--vector " + name, value);
    if (v.size() != 3) {
      throw std::invalid_argument("--vector " + name + " needs 3 numbers (got '" + value + "')");
    }
    add(name, jig_idl_PARAM_VECTOR, v, "");
  }
  for (const auto& t : o.texts) {
    const auto [name, value] = Split("--text", t);
    add(name, jig_idl_PARAM_TEXT, {}, value);
  }
  for (std::size_t i = 0; i < params.size(); ++i) {
    params[i].name = const_cast<char*>(texts[i].first.c_str());
    params[i].text = const_cast<char*>(texts[i].second.c_str());
    params[i].numbers._buffer = storage[i].data();
    params[i].numbers._length = params[i].numbers._maximum =
        static_cast<uint32_t>(storage[i].size());
    params[i].numbers._release = false;
    params[i].labels = {};
  }
  const std::vector<double> pose = Numbers("--pose", o.pose);
  if (pose.size() != 7) {
    throw std::invalid_argument("--pose needs x y z qw qx qy qz (got '" + o.pose + "')");
  }
  jig_idl_FixtureMsg m{};
  m.name = const_cast<char*>(o.name.c_str());
  m.kind = const_cast<char*>(o.kind.c_str());
  m.parent = const_cast<char*>(o.parent.c_str());
  m.pose.position = {pose[0], pose[1], pose[2]};
  m.pose.orientation = {pose[3], pose[4], pose[5], pose[6]};
  m.params._buffer = params.data();
  m.params._length = m.params._maximum = static_cast<uint32_t>(params.size());
  m.params._release = false;
  m.deleted = false;
  m.auto_named = false;
  const std::string empty;
  m.stamp.generation = 1;
  m.stamp.revision = 1;
  m.stamp.base_revision = 0;
  m.stamp.base_author = const_cast<char*>(empty.c_str());
  m.stamp.base_session = 0;
  m.stamp.author = const_cast<char*>(o.author.c_str());
  m.stamp.session = session;
  m.stamp.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::system_clock::now().time_since_epoch())
                         .count();

  Participant p(domain);
  dds_qos_t* qos = dds_create_qos();
  const char* partitions[] = {partition};
  dds_qset_partition(qos, 1, partitions);
  dds_entity_t publisher = dds_create_publisher(p.participant(), qos, nullptr);
  Check(publisher, std::string("cannot create a publisher in partition ") + partition);
  dds_reset_qos(qos);
  Participant::Qos(qos);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_entity_t writer = dds_create_writer(publisher, p.topic(), qos, nullptr);
  dds_delete_qos(qos);
  Check(writer, "cannot create the fixtures writer");
  std::cerr << "jig-cyclone-fixtures: writing " << o.name << " to " << kTopic << " in partition "
            << partition << " on domain " << domain << "\n";
  const auto deadline = Clock::now() + std::chrono::duration<double>(o.timeout_s);
  dds_publication_matched_status_t status{};
  while (!stop && Clock::now() < deadline) {
    Check(dds_get_publication_matched_status(writer, &status), "cannot read the match status");
    if (static_cast<int>(status.current_count) >= o.readers) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (static_cast<int>(status.current_count) < o.readers) {
    std::cerr << "jig-cyclone-fixtures: " << status.current_count << " of " << o.readers
              << " jig readers matched in " << jig::core::FormatFixed(o.timeout_s, 1) << " s\n";
    return 1;
  }
  Check(dds_write(writer, &m), "cannot write " + o.name);
  const dds_return_t acked = dds_wait_for_acks(writer, DDS_SECS(10));
  Check(acked, "the readers did not acknowledge " + o.name);
  std::cout << Json{{"type", "written"},
                    {"name", o.name},
                    {"partition", partition},
                    {"readers", status.current_count}}
                   .dump()
            << std::endl;
  // Late joiners get the fixture from this writer while it lives (transient local).
  const auto linger_end = Clock::now() + std::chrono::duration<double>(o.linger_s);
  while (!stop && Clock::now() < linger_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = 0;
  CLI::App app{
      "A Cyclone DDS participant on jig's fixtures topic (jig/fixtures, jig::idl::FixtureMsg),\n"
      "built from jig's own idl/fixture.idl: `read` prints every fixture jig writes, decoded, one\n"
      "JSON object a line; `write` writes one fixture that jig's clients receive.",
      "jig-cyclone-fixtures"};
  app.footer(
      "Cyclone listens on 127.0.0.1 with multicast, as jig does by default; CYCLONEDDS_URI\n"
      "replaces that configuration.");
  app.require_subcommand(1);
  jig::core::AddDomainOption(app, &domain, false)
      ->description("DDS domain id 0..232 (default: $JIG_DOMAIN, else 0)");
  int count = 0;
  double read_timeout = 30;
  CLI::App* read = app.add_subcommand("read", "print the fixtures jig writes");
  read->add_option("--count", count, "exit after N fixtures (default 0: until the timeout)")
      ->check(CLI::NonNegativeNumber);
  read->add_option("--timeout", read_timeout, "seconds (default 30); exit 1 if --count was not met")
      ->check(CLI::PositiveNumber);
  WriteOptions w;
  CLI::App* write = app.add_subcommand("write", "write one fixture (a first create)");
  write->add_option("name", w.name, "the fixture's name")->required();
  write->add_option("--kind", w.kind, "its kind (default Point)");
  write->add_option("--parent", w.parent, "world, link:LINK or fixture:NAME (default world)");
  write->add_option("--pose", w.pose, "\"x y z qw qx qy qz\" in the parent (default identity)");
  write->add_option("--number", w.numbers, "NAME=VALUE: a number parameter (repeatable)");
  write->add_option("--vector", w.vectors, "NAME=\"x y z\": a vector parameter (repeatable)");
  write->add_option("--text", w.texts, "NAME=VALUE: a text parameter (repeatable)");
  write->add_option("--author", w.author, "the stamp's author (default cyclone)");
  write->add_option("--readers", w.readers, "jig readers to wait for before writing (default 1)")
      ->check(CLI::NonNegativeNumber);
  write->add_option("--timeout", w.timeout_s, "seconds to wait for them (default 20)")
      ->check(CLI::PositiveNumber);
  write->add_option("--linger", w.linger_s, "seconds to stay for late joiners (default 1)")
      ->check(CLI::NonNegativeNumber);
  if (const auto exit = jig::core::ParseCommandLine(app, argc, argv)) return *exit;
  static std::atomic<bool> stop{false};
  jig::core::StopOnSignals(&stop);
  try {
    if (*read) return Read(domain, count, read_timeout, stop);
    return Write(domain, w, stop);
  } catch (const std::invalid_argument& e) {
    std::cerr << "jig-cyclone-fixtures: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "jig-cyclone-fixtures: " << e.what() << "\n";
    return 3;
  }
}
