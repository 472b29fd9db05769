// jig-bench-propagation: one-way time from an edit committed in client A until
// it is applied in clients B, C and D (separate processes), compared in the same
// run with a bare Fast DDS writer/reader pair sending a sample of the same size.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <unistd.h>
#include <utility>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <jig/idl/benchPubSubTypes.h>
#include <jig/idl/fixturePubSubTypes.h>

#include "bench_util.h"
#include "jig/core/fixture_store.h"
#include "jig/core/json_writer.h"
#include "jig/dds/fixture_conversion.h"
#include "jig/dds/fixture_session.h"
#include "jig/dds/participant.h"
#include "jig/dds/topics.h"

namespace jig::bench {
namespace {

using namespace eprosima::fastdds::dds;

const char* kUsage =
    "usage: jig-bench-propagation [--edits N] [--rate HZ] [--rounds R] [--domain N] [--keep]\n"
    "\n"
    "Measures the one-way time from an edit committed by client A until clients B, C\n"
    "and D (separate processes) have applied it, and the same for a bare Fast DDS\n"
    "writer/reader pair sending a sample of the same serialized size, on the same\n"
    "transport. Prints one JSON line per phase and receiver, then a summary line.\n"
    "\n"
    "  --edits N    edits (and bare samples) per phase and round (default 1000)\n"
    "  --rate HZ    edits per second (default 100)\n"
    "  --rounds R   rounds of (bare, jig), edits split evenly (default 1)\n"
    "  --domain N   DDS domain 0..232 (default: $JIG_DOMAIN, else 210)\n"
    "  --keep       keep the temporary folder with the children's logs\n"
    "  --help       this text\n"
    "\n"
    "The first 5% of each phase is dropped as warm-up. Transport as for jig:\n"
    "JIG_DDS_TRANSPORT, JIG_DDS_PEERS, JIG_DDS_INTERFACES (UDP on loopback by default).\n";

constexpr const char* kBareTopic = "jig/bench";
constexpr const char* kTarget = "Target";
constexpr const char* kDone = "Done";
const std::vector<std::string> kReceivers = {"B", "C", "D"};
constexpr double kWarmupFraction = 0.05;
constexpr int kSettleMs = 1000;  // after discovery, before the first measured write

struct Options {
  std::string role;  // empty: the parent
  long edits = 1000;
  double rate = 100;
  long rounds = 1;
  int domain = -1;
  bool keep = false;
  // Child roles only.
  std::string name;
  std::string out;
  long payload = 0;
  long timeout_s = 60;
};

Options ParseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--edits") {
      o.edits = ParseInt(a, value(), 1, 10000000);
    } else if (a == "--rate") {
      o.rate = ParseNumber(a, value(), 0.1, 100000);
    } else if (a == "--rounds") {
      o.rounds = ParseInt(a, value(), 1, 100);
    } else if (a == "--domain") {
      o.domain = dds::ParseDomain(value());
    } else if (a == "--keep") {
      o.keep = true;
    } else if (a == "--role") {
      o.role = value();
      if (o.role != "bare-writer" && o.role != "bare-reader" && o.role != "jig-writer" &&
          o.role != "jig-reader") {
        throw std::invalid_argument("unknown role '" + o.role + "'");
      }
    } else if (a == "--name") {
      o.name = value();
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--payload") {
      o.payload = ParseInt(a, value(), 0, 100000000);
    } else if (a == "--timeout-s") {
      o.timeout_s = ParseInt(a, value(), 1, 1000000);
    } else {
      throw std::invalid_argument("unknown option '" + a + "'");
    }
  }
  if (o.domain < 0) o.domain = dds::DomainFromEnv(210);
  if (o.rounds > o.edits) throw std::invalid_argument("--rounds must not exceed --edits");
  return o;
}

// ---- Latency records, written by the receivers and read by the parent: one
// "seq latency_ns" line per received edit (seq 1..edits).
using Records = std::vector<std::pair<long, std::int64_t>>;

void WriteRecords(const std::string& path, const Records& records) {
  std::ostringstream s;
  for (const auto& [seq, ns] : records) s << seq << ' ' << ns << '\n';
  WriteFileAtomic(path, s.str());
}

Records ReadRecords(const std::string& path) {
  Records out;
  std::istringstream in(ReadFile(path));
  long seq = 0;
  std::int64_t ns = 0;
  while (in >> seq >> ns) out.emplace_back(seq, ns);
  return out;
}

// Records latencies from a middleware thread; the main thread waits for the end marker.
class Recorder {
 public:
  void Add(long seq, std::int64_t ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    records_.emplace_back(seq, ns);
  }
  void MarkDone() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
  }
  bool WaitDone(std::chrono::seconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [this] { return done_; });
  }
  Records Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    return records_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  Records records_;
  bool done_ = false;
};

std::uint64_t RandomSession() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ static_cast<std::uint64_t>(getpid());
}

template <typename Ready>
void WaitFor(const Ready& ready, std::chrono::seconds timeout, const std::string& what) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!ready()) {
    if (std::chrono::steady_clock::now() >= until) {
      throw std::runtime_error("timed out waiting for " + what);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// Writes `count` edits at `rate` Hz on an absolute schedule, so a slow write does
// not shift the later ones (the rate stays the one asked for, never saturating).
template <typename Write>
void Paced(long count, double rate, const Write& write) {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / rate));
  const auto start = std::chrono::steady_clock::now();
  for (long i = 1; i <= count; ++i) {
    std::this_thread::sleep_until(start + period * i);
    write(i);
  }
}

std::map<std::string, std::string> EditParams(long i) {
  // A different radius each time, so every edit changes the fixture.
  char radius[32];
  std::snprintf(radius, sizeof radius, "%.3f", 0.05 + 0.001 * static_cast<double>(i % 10 + 1));
  return {{"radius", radius}};
}

// ---- Bare phase.

int RunBareWriter(const Options& o) {
  dds::Participant participant(dds::ParticipantOptions::FromEnv(o.domain, "jig-bench:bare-A"));
  Topic* topic =
      participant.GetTopic(kBareTopic, TypeSupport(new idl::BenchSamplePubSubType()));
  DataWriter* writer = participant.publisher()->create_datawriter(topic, dds::FixturesWriterQos());
  if (writer == nullptr) throw std::runtime_error("Fast DDS refused to create the bench writer");
  WaitFor(
      [&] {
        PublicationMatchedStatus status;
        writer->get_publication_matched_status(status);
        return status.current_count >= static_cast<int>(kReceivers.size());
      },
      std::chrono::seconds(o.timeout_s), "the bare readers to match");
  std::this_thread::sleep_for(std::chrono::milliseconds(kSettleMs));

  idl::BenchSample sample;
  sample.name(kTarget);
  sample.payload(std::vector<std::uint8_t>(static_cast<std::size_t>(o.payload), 0x5a));
  Paced(o.edits, o.rate, [&](long i) {
    sample.seq(static_cast<std::uint64_t>(i));
    sample.stamp_ns(NowNs());
    if (!writer->write(&sample)) throw std::runtime_error("Fast DDS refused a bench write");
  });
  idl::BenchSample done;
  done.name(kDone);
  done.stamp_ns(NowNs());
  if (!writer->write(&done)) throw std::runtime_error("Fast DDS refused the end marker");
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<int>(o.timeout_s), 0));
  return 0;
}

class BareListener : public DataReaderListener {
 public:
  explicit BareListener(Recorder& recorder) : recorder_(recorder) {}
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      const std::int64_t now = NowNs();
      if (!info.valid_data) continue;
      if (sample_.name() == kDone) {
        recorder_.MarkDone();
      } else {
        recorder_.Add(static_cast<long>(sample_.seq()), now - sample_.stamp_ns());
      }
    }
  }

 private:
  Recorder& recorder_;
  idl::BenchSample sample_;
};

int RunBareReader(const Options& o) {
  Recorder recorder;
  BareListener listener(recorder);
  dds::Participant participant(
      dds::ParticipantOptions::FromEnv(o.domain, "jig-bench:bare-" + o.name));
  Topic* topic =
      participant.GetTopic(kBareTopic, TypeSupport(new idl::BenchSamplePubSubType()));
  DataReader* reader = participant.subscriber()->create_datareader(
      topic, dds::FixturesReaderQos(), &listener, StatusMask::data_available());
  if (reader == nullptr) throw std::runtime_error("Fast DDS refused to create the bench reader");
  const bool done = recorder.WaitDone(std::chrono::seconds(o.timeout_s));
  reader->set_listener(nullptr);
  if (!done) throw std::runtime_error("no end marker within " + std::to_string(o.timeout_s) + " s");
  WriteRecords(o.out, recorder.Take());
  return 0;
}

// ---- jig phase.

bool HasLive(const dds::FixtureSession& session, const std::string& name) {
  return session.Get(name).has_value();
}

int RunJigWriter(const Options& o) {
  dds::Participant participant(dds::ParticipantOptions::FromEnv(o.domain, "jig-bench:A"));
  dds::FixtureSession session(participant, core::Author{"A", RandomSession()}, nullptr);
  // Its own reader plus one per receiver, and every receiver's session up (it
  // announces itself with a Ready_ fixture), so no edit goes to a reader still matching.
  const auto timeout = std::chrono::seconds(o.timeout_s);
  WaitFor([&] { return session.MatchedReaders() >= 1 + static_cast<int>(kReceivers.size()); },
          timeout, "the receivers' readers to match");
  for (const auto& r : kReceivers) {
    WaitFor([&] { return HasLive(session, "Ready_" + r); }, timeout, "receiver " + r);
  }
  session.Create("GraspCylinder", kTarget, core::FrameRef::World(), core::Pose::Identity(),
                 {{"radius", "0.05"}, {"length", "0.3"}});
  std::this_thread::sleep_for(std::chrono::milliseconds(kSettleMs));
  Paced(o.edits, o.rate, [&](long i) { session.Set(kTarget, EditParams(i), std::nullopt); });
  session.Create("GraspCylinder", kDone, core::FrameRef::World(), core::Pose::Identity(), {});
  session.Flush(timeout);
  return 0;
}

int RunJigReader(const Options& o) {
  Recorder recorder;
  dds::Participant participant(dds::ParticipantOptions::FromEnv(o.domain, "jig-bench:" + o.name));
  // The create is revision 1, edit i is revision i + 1.
  dds::FixtureSession session(
      participant, core::Author{o.name, RandomSession()}, [&](const dds::SessionEvent& e) {
        if (e.type == dds::SessionEvent::Type::kUpdated && e.fixture == kTarget) {
          recorder.Add(static_cast<long>(e.revision) - 1, e.applied_ns - e.written_ns);
        } else if (e.type == dds::SessionEvent::Type::kCreated && e.fixture == kDone) {
          recorder.MarkDone();
        }
      });
  session.Create("GraspCylinder", "Ready_" + o.name, core::FrameRef::World(),
                 core::Pose::Identity(), {});
  if (!recorder.WaitDone(std::chrono::seconds(o.timeout_s))) {
    throw std::runtime_error("no end marker within " + std::to_string(o.timeout_s) + " s");
  }
  WriteRecords(o.out, recorder.Take());
  return 0;
}

// ---- The parent.

std::uint32_t FixtureSampleBytes() {
  core::FixtureStore store;
  const core::Author author{"A", 1};
  store.Apply(store.PrepareCreate(author, "GraspCylinder", kTarget, core::FrameRef::World(),
                                  core::Pose::Identity(), {{"radius", "0.05"}, {"length", "0.3"}}),
              author);
  idl::FixtureMsg msg = dds::ToMsg(store.PrepareSet(author, kTarget, EditParams(1), std::nullopt));
  idl::FixtureMsgPubSubType type;
  return type.getSerializedSizeProvider(&msg)();
}

std::uint32_t BareSampleBytes(long payload) {
  idl::BenchSample sample;
  sample.name(kTarget);
  sample.payload(std::vector<std::uint8_t>(static_cast<std::size_t>(payload)));
  idl::BenchSamplePubSubType type;
  return type.getSerializedSizeProvider(&sample)();
}

// The payload making a bench sample exactly `target` bytes (or the closest above).
long PayloadFor(std::uint32_t target) {
  const std::uint32_t empty = BareSampleBytes(0);
  long payload = target > empty ? static_cast<long>(target - empty) : 0;
  while (payload > 0 && BareSampleBytes(payload) > target) --payload;
  while (BareSampleBytes(payload) < target) ++payload;
  return payload;
}

double Round(double value, double unit) { return std::round(value / unit) * unit; }

struct PhaseStats {
  std::vector<double> all_us;                 // every receiver's samples, pooled
  std::map<long, double> last_us;             // per edit: when the last receiver had it
  std::map<std::string, std::vector<double>> by_receiver;
};

class Parent {
 public:
  explicit Parent(const Options& o) : o_(o), dir_("jig-bench-propagation") {
    if (o.keep) dir_.Keep();
  }

  int Run() {
    const std::uint32_t sample_bytes = FixtureSampleBytes();
    const long payload = PayloadFor(sample_bytes);
    const std::uint32_t bare_bytes = BareSampleBytes(payload);
    std::cerr << "propagation: jig sample " << sample_bytes << " bytes, bare sample "
              << bare_bytes << " bytes (payload " << payload << "), domain " << o_.domain
              << ", folder " << dir_.path() << "\n";

    const long per_round = o_.edits / o_.rounds;
    const long warmup = static_cast<long>(std::ceil(kWarmupFraction * per_round));
    std::map<std::string, PhaseStats> stats;
    for (long round = 1; round <= o_.rounds; ++round) {
      for (const std::string phase : {"bare", "jig"}) {
        std::cerr << "propagation: round " << round << "/" << o_.rounds << ", " << phase << " ("
                  << per_round << " edits at " << o_.rate << " Hz)\n";
        const auto records = RunPhase(phase, round, per_round, payload);
        PhaseStats& s = stats[phase];
        std::map<long, std::pair<int, double>> per_edit;  // seq -> (receivers, latest)
        for (const auto& [receiver, recs] : records) {
          for (const auto& [seq, ns] : recs) {
            if (seq <= warmup || seq > per_round) continue;
            const double us = static_cast<double>(ns) / 1000.0;
            s.all_us.push_back(us);
            s.by_receiver[receiver].push_back(us);
            auto& e = per_edit[seq];
            e.first += 1;
            e.second = std::max(e.second, us);
          }
        }
        for (const auto& [seq, e] : per_edit) {
          if (e.first == static_cast<int>(kReceivers.size())) {
            s.last_us[round * 10000000L + seq] = e.second;
          }
        }
      }
    }

    const long expected = o_.rounds * (per_round - warmup);
    for (const std::string phase : {"jig", "bare"}) {
      for (const auto& r : kReceivers) {
        const auto& v = stats[phase].by_receiver[r];
        core::JsonObject line;
        line.Add("phase", phase)
            .Add("receiver", r)
            .Add("samples", static_cast<std::int64_t>(v.size()))
            .Add("missed", static_cast<std::int64_t>(expected - static_cast<long>(v.size())))
            .Add("median_us", Round(Quantile(v, 0.5), 0.1))
            .Add("p99_us", Round(Quantile(v, 0.99), 0.1))
            .Add("max_us", Round(v.empty() ? 0 : *std::max_element(v.begin(), v.end()), 0.1));
        std::cout << line.str() << std::endl;
      }
    }

    auto last = [](const PhaseStats& s) {
      std::vector<double> v;
      for (const auto& [seq, us] : s.last_us) v.push_back(us);
      return v;
    };
    const double median = Quantile(stats["jig"].all_us, 0.5);
    const double p99 = Quantile(stats["jig"].all_us, 0.99);
    const double bare_median = Quantile(stats["bare"].all_us, 0.5);
    const double bare_p99 = Quantile(stats["bare"].all_us, 0.99);
    const auto jig_last = last(stats["jig"]);
    const auto bare_last = last(stats["bare"]);
    const double median_ratio = bare_median > 0 ? median / bare_median : 0;
    const double p99_ratio = bare_p99 > 0 ? p99 / bare_p99 : 0;
    core::JsonObject summary;
    summary.Add("summary", "propagation")
        .Add("edits", static_cast<std::int64_t>(per_round * o_.rounds))
        .Add("rate_hz", o_.rate)
        .Add("rounds", static_cast<std::int64_t>(o_.rounds))
        .Add("warmup_per_round", static_cast<std::int64_t>(warmup))
        .Add("receivers", static_cast<std::int64_t>(kReceivers.size()))
        .Add("sample_bytes", static_cast<std::int64_t>(sample_bytes))
        .Add("bare_sample_bytes", static_cast<std::int64_t>(bare_bytes))
        .Add("samples", static_cast<std::int64_t>(stats["jig"].all_us.size()))
        .Add("bare_samples", static_cast<std::int64_t>(stats["bare"].all_us.size()))
        .Add("median_us", Round(median, 0.1))
        .Add("p99_us", Round(p99, 0.1))
        .Add("bare_median_us", Round(bare_median, 0.1))
        .Add("bare_p99_us", Round(bare_p99, 0.1))
        .Add("median_ratio", Round(median_ratio, 0.001))
        .Add("p99_ratio", Round(p99_ratio, 0.001))
        // The time until the last of B, C and D had an edit.
        .Add("all3_median_us", Round(Quantile(jig_last, 0.5), 0.1))
        .Add("all3_p99_us", Round(Quantile(jig_last, 0.99), 0.1))
        .Add("bare_all3_median_us", Round(Quantile(bare_last, 0.5), 0.1))
        .Add("bare_all3_p99_us", Round(Quantile(bare_last, 0.99), 0.1))
        .Add("goal_met", median_ratio > 0 && median_ratio <= 1.3 && p99_ratio <= 2.0);
    std::cout << summary.str() << std::endl;
    return 0;
  }

 private:
  std::map<std::string, Records> RunPhase(const std::string& phase, long round, long edits,
                                          long payload) {
    // Discovery, settling and the end marker take a few seconds; the rest is the edits.
    const long timeout_s = 60 + static_cast<long>(std::ceil(edits / o_.rate));
    const std::vector<std::string> common = {"--domain", std::to_string(o_.domain),
                                             "--timeout-s", std::to_string(timeout_s)};
    const std::string tag = phase + "-" + std::to_string(round);
    std::vector<std::unique_ptr<Child>> children;
    std::map<std::string, std::string> outs;
    for (const auto& r : kReceivers) {
      const std::string out = dir_.path() + "/" + tag + "-" + r + ".txt";
      outs[r] = out;
      std::vector<std::string> args = {"--role", phase + "-reader", "--name", r, "--out", out};
      args.insert(args.end(), common.begin(), common.end());
      children.push_back(
          std::make_unique<Child>(phase + " receiver " + r, args, dir_.path() + "/" + tag + "-" + r + ".log"));
    }
    std::vector<std::string> args = {"--role",  phase + "-writer", "--edits",
                                     std::to_string(edits), "--rate", std::to_string(o_.rate),
                                     "--payload", std::to_string(payload)};
    args.insert(args.end(), common.begin(), common.end());
    children.push_back(
        std::make_unique<Child>(phase + " writer A", args, dir_.path() + "/" + tag + "-A.log"));

    std::vector<Child*> raw;
    for (auto& c : children) raw.push_back(c.get());
    const std::string failure =
        WaitAll(raw, std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s + 10));
    if (!failure.empty()) {
      dir_.Keep();
      throw std::runtime_error(phase + " phase failed: " + failure + "\n(logs in " +
                               dir_.path() + ")");
    }
    std::map<std::string, Records> records;
    for (const auto& [r, out] : outs) records[r] = ReadRecords(out);
    return records;
  }

  Options o_;
  TempDir dir_;
};

}  // namespace
}  // namespace jig::bench

int main(int argc, char** argv) {
  using namespace jig::bench;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
  }
  Options options;
  try {
    options = ParseOptions(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "jig-bench-propagation: " << e.what() << "\n\n" << kUsage;
    return 2;
  }
  try {
    if (options.role.empty()) {
      CatchInterrupts();
      Parent parent(options);
      return parent.Run();
    }
    DieWithParent();
    if (options.role == "bare-writer") return RunBareWriter(options);
    if (options.role == "bare-reader") return RunBareReader(options);
    if (options.role == "jig-writer") return RunJigWriter(options);
    return RunJigReader(options);
  } catch (const std::exception& e) {
    std::cerr << "jig-bench-propagation" << (options.role.empty() ? "" : " " + options.role)
              << ": " << e.what() << "\n";
    return 1;
  }
}
