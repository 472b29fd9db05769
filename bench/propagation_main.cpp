// jig-bench-propagation: one-way time from an edit committed in client A until
// it is applied in clients B, C and D (separate processes), compared in the same
// run with a bare Fast DDS writer/reader pair sending a sample of the same size.

#include <jig/core/cli.h>
#include <jig/core/fixture_store.h>
#include <jig/core/text.h>
#include <jig/dds/endpoint.h>
#include <jig/dds/fixture_conversion.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/participant.h>
#include <jig/dds/topics.h>
#include <jig/idl/benchPubSubTypes.h>
#include <jig/idl/fixturePubSubTypes.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bench_util.h"

namespace jig::bench {
namespace {

using namespace eprosima::fastdds::dds;

constexpr const char* kDescription =
    "Measures the one-way time from an edit committed by client A until clients B, C\n"
    "and D (separate processes) have applied it, and the same for a bare Fast DDS\n"
    "writer/reader pair sending a sample of the same serialized size, on the same\n"
    "transport. Prints one JSON line per phase and receiver, then a summary line.";

constexpr const char* kFooter =
    "The first 5% of each phase is dropped as warm-up. Transport as for jig:\n"
    "JIG_DDS_TRANSPORT, JIG_DDS_PEERS, JIG_DDS_INTERFACES (UDP on loopback by default).";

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
  bool sequential = false;
  std::vector<std::string> phases = {"bare", "jig"};  // child roles: the phases to run
  int domain = -1;
  bool keep = false;
  // Child roles only.
  std::string name;
  std::string out;
  long payload = 0;
  long timeout_s = 60;
};

void AddOptions(CLI::App& app, Options& o) {
  app.footer(kFooter);
  app.add_option("--edits", o.edits, "edits (and bare samples) per phase and round (default 1000)")
      ->check(CLI::Range(1L, 10000000L))
      ->type_name("N");
  app.add_option("--rate", o.rate, "edits per second (default 100)")
      ->check(CLI::Range(0.1, 100000.0))
      ->type_name("HZ");
  auto* sequential = app.add_flag(
      "--sequential", o.sequential,
      "run the bare phase, then the jig phase, in fresh processes each; by default both run at "
      "once in the same processes, their writes interleaved half a period apart (so both see "
      "the same machine load)");
  app.add_option("--rounds", o.rounds,
                 "with --sequential: rounds of (bare, jig), edits split (default 1)")
      ->check(CLI::Range(1L, 100L))
      ->needs(sequential)
      ->type_name("R");
  core::AddDomainOption(app, &o.domain, /*required=*/false)
      ->description("DDS domain 0..232 (default: $JIG_DOMAIN, else 210)");
  app.add_flag("--keep", o.keep, "keep the temporary folder with the children's logs");
  // The child roles' options, set by the parent.
  app.add_option("--role", o.role)->check(CLI::IsMember({"writer", "reader"}))->group("");
  app.add_option_function<std::string>(
         "--phases",
         [&o](const std::string& v) {
           o.phases = v == "bare,jig" ? std::vector<std::string>{"bare", "jig"}
                                      : std::vector<std::string>{v};
         },
         "the phases to run: bare, jig or bare,jig (default); with one, its ratios are 0")
      ->check(CLI::IsMember({"bare", "jig", "bare,jig"}))
      ->type_name("PHASES");
  app.add_option("--name", o.name)->group("");
  app.add_option("--out", o.out)->group("");
  app.add_option("--payload", o.payload)->check(CLI::Range(0L, 100000000L))->group("");
  app.add_option("--timeout-s", o.timeout_s)->check(CLI::Range(1L, 1000000L))->group("");
  app.final_callback([&o] {
    if (o.domain < 0) o.domain = 210;
    if (o.rounds > o.edits) throw std::invalid_argument("--rounds must not exceed --edits");
    if (!o.role.empty() && o.out.empty()) throw std::invalid_argument("--role needs --out");
  });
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

std::map<std::string, std::string> EditParams(long i) {
  // A different radius each time, so every edit changes the fixture.
  return {{"radius", core::FormatFixed(0.05 + 0.001 * static_cast<double>(i % 10 + 1), 3)}};
}

// ---- The writer A: one side per phase it runs, each with its own participant
// (a bare application would have its own too).

class WriterSide {
 public:
  virtual ~WriterSide() = default;
  virtual void WaitReady(std::chrono::seconds timeout) = 0;
  virtual void Write(long i) = 0;
  virtual void Finish(std::chrono::seconds timeout) = 0;
  /** Per write: the time from the stamp until the write call returned. */
  const Records& write_ns() const { return write_ns_; }

 protected:
  Records write_ns_;
};

class BareWriter final : public WriterSide {
 public:
  BareWriter(int domain, long payload)
      : participant_(dds::ParticipantOptions::FromEnv(domain, "jig-bench:bare-A")) {
    Topic* topic = participant_.GetTopic(kBareTopic, TypeSupport(new idl::BenchSamplePubSubType()));
    writer_.Open(participant_, topic, dds::FixturesWriterQos(), "the bench sample");
    sample_.name(kTarget);
    sample_.payload(std::vector<std::uint8_t>(static_cast<std::size_t>(payload), 0x5a));
  }
  void WaitReady(std::chrono::seconds timeout) override {
    WaitFor([&] { return writer_.MatchedReaders() >= static_cast<int>(kReceivers.size()); },
            timeout, "the bare readers to match");
  }
  void Write(long i) override {
    sample_.seq(static_cast<std::uint64_t>(i));
    sample_.stamp_ns(NowNs());
    writer_.Write(&sample_, "a bench sample");
    write_ns_.emplace_back(i, NowNs() - sample_.stamp_ns());
  }
  void Finish(std::chrono::seconds timeout) override {
    idl::BenchSample done;
    done.name(kDone);
    done.stamp_ns(NowNs());
    writer_.Write(&done, "the end marker");
    writer_->wait_for_acknowledgments(
        eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(timeout.count()), 0));
  }

 private:
  dds::Participant participant_;
  dds::Writer writer_;  // after the participant: closed first
  idl::BenchSample sample_;
};

class JigWriter final : public WriterSide {
 public:
  explicit JigWriter(int domain)
      : participant_(dds::ParticipantOptions::FromEnv(domain, "jig-bench:A")),
        session_(participant_, core::Author{"A", RandomSession()}, nullptr) {}
  void WaitReady(std::chrono::seconds timeout) override {
    // One reader per receiver (a session's writer does not match its own reader),
    // and every receiver's session up (it announces itself with a Ready_ fixture),
    // so no edit goes to a reader still matching.
    WaitFor([&] { return session_.MatchedReaders() >= static_cast<int>(kReceivers.size()); },
            timeout, "the receivers' fixture readers to match");
    for (const auto& r : kReceivers) {
      WaitFor([&] { return session_.Get("Ready_" + r).has_value(); }, timeout, "receiver " + r);
    }
    session_.Create("GraspCylinder", kTarget, core::FrameRef::World(), core::Pose::Identity(),
                    {{"radius", "0.05"}, {"length", "0.3"}});
  }
  void Write(long i) override {
    const core::Fixture v = session_.Set(kTarget, EditParams(i), std::nullopt);
    write_ns_.emplace_back(i, NowNs() - v.stamp.stamp_ns);
  }
  void Finish(std::chrono::seconds timeout) override {
    session_.Create("GraspCylinder", kDone, core::FrameRef::World(), core::Pose::Identity(), {});
    session_.Flush(timeout);
  }

 private:
  dds::Participant participant_;
  dds::FixtureSession session_;
};

int RunWriter(const Options& o) {
  const auto timeout = std::chrono::seconds(o.timeout_s);
  std::vector<std::pair<std::string, std::unique_ptr<WriterSide>>> sides;
  for (const auto& phase : o.phases) {
    if (phase == "bare")
      sides.emplace_back(phase, std::make_unique<BareWriter>(o.domain, o.payload));
    if (phase == "jig") sides.emplace_back(phase, std::make_unique<JigWriter>(o.domain));
  }
  for (auto& [phase, side] : sides) side->WaitReady(timeout);
  std::this_thread::sleep_for(std::chrono::milliseconds(kSettleMs));

  // An absolute schedule, so a slow write does not shift the later ones (the
  // rate stays the one asked for, never saturating). With both phases, the
  // second write of a tick goes half a period after the first, and which goes
  // first alternates, so both see the same conditions.
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / o.rate));
  const auto slot = period / static_cast<long>(sides.size());
  const auto start = std::chrono::steady_clock::now();
  for (long i = 1; i <= o.edits; ++i) {
    for (std::size_t k = 0; k < sides.size(); ++k) {
      std::this_thread::sleep_until(start + period * i + slot * static_cast<long>(k));
      sides[(k + static_cast<std::size_t>(i)) % sides.size()].second->Write(i);
    }
  }
  for (auto& [phase, side] : sides) side->Finish(timeout);
  for (auto& [phase, side] : sides) WriteRecords(o.out + "-" + phase + ".txt", side->write_ns());
  return 0;
}

// ---- The receivers B, C, D.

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

class BareReader {
 public:
  BareReader(int domain, const std::string& name)
      : listener_(recorder_),
        participant_(dds::ParticipantOptions::FromEnv(domain, "jig-bench:bare-" + name)) {
    Topic* topic = participant_.GetTopic(kBareTopic, TypeSupport(new idl::BenchSamplePubSubType()));
    reader_.Open(participant_, topic, dds::FixturesReaderQos(), &listener_,
                 StatusMask::data_available(), "the bench sample");
  }
  Recorder& recorder() { return recorder_; }

 private:
  Recorder recorder_;
  BareListener listener_;
  dds::Participant participant_;
  dds::Reader reader_;  // last: closed before the listener goes
};

class JigReader {
 public:
  JigReader(int domain, const std::string& name)
      : participant_(dds::ParticipantOptions::FromEnv(domain, "jig-bench:" + name)),
        // The create is revision 1, edit i is revision i + 1.
        session_(participant_, core::Author{name, RandomSession()},
                 [this](const dds::SessionEvent& e) {
                   if (e.type == dds::SessionEvent::Type::kUpdated && e.fixture == kTarget) {
                     recorder_.Add(static_cast<long>(e.revision) - 1, e.applied_ns - e.written_ns);
                   } else if (e.type == dds::SessionEvent::Type::kCreated && e.fixture == kDone) {
                     recorder_.MarkDone();
                   }
                 }) {
    session_.Create("GraspCylinder", "Ready_" + name, core::FrameRef::World(),
                    core::Pose::Identity(), {});
  }
  Recorder& recorder() { return recorder_; }

 private:
  Recorder recorder_;
  dds::Participant participant_;
  dds::FixtureSession session_;
};

int RunReader(const Options& o) {
  if (o.name.empty()) throw std::invalid_argument("--role reader needs --name");
  std::unique_ptr<BareReader> bare;
  std::unique_ptr<JigReader> jig;
  std::vector<std::pair<std::string, Recorder*>> recorders;
  for (const auto& phase : o.phases) {
    if (phase == "bare") {
      bare = std::make_unique<BareReader>(o.domain, o.name);
      recorders.emplace_back(phase, &bare->recorder());
    } else {
      jig = std::make_unique<JigReader>(o.domain, o.name);
      recorders.emplace_back(phase, &jig->recorder());
    }
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(o.timeout_s);
  for (auto& [phase, recorder] : recorders) {
    const auto left =
        std::chrono::duration_cast<std::chrono::seconds>(until - std::chrono::steady_clock::now());
    if (!recorder->WaitDone(std::max(left, std::chrono::seconds(1)))) {
      throw std::runtime_error("no " + phase + " end marker within " + std::to_string(o.timeout_s) +
                               " s");
    }
  }
  for (auto& [phase, recorder] : recorders) {
    WriteRecords(o.out + "-" + phase + ".txt", recorder->Take());
  }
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

struct PhaseStats {
  std::vector<double> all_us;      // every receiver's samples, pooled
  std::map<long, double> last_us;  // per edit: when the last receiver had it
  std::map<std::string, std::vector<double>> by_receiver;
  std::vector<double> writer_us;  // stamp until write()/Set() returned, in A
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
    std::cerr << "propagation: jig sample " << sample_bytes << " bytes, bare sample " << bare_bytes
              << " bytes (payload " << payload << "), domain " << o_.domain << ", folder "
              << dir_.path() << "\n";

    const long per_round = o_.edits / o_.rounds;
    const long warmup = static_cast<long>(std::ceil(kWarmupFraction * per_round));
    std::map<std::string, PhaseStats> stats;
    // Sequential: (bare), (jig) per round, each in fresh processes; else both at once.
    std::vector<std::vector<std::string>> runs;
    for (long round = 1; round <= o_.rounds; ++round) {
      if (o_.phases.size() == 1) {
        runs.push_back(o_.phases);
      } else if (o_.sequential) {
        runs.push_back({"bare"});
        runs.push_back({"jig"});
      } else {
        runs.push_back({"bare", "jig"});
      }
    }
    for (std::size_t run = 0; run < runs.size(); ++run) {
      const auto& phases = runs[run];
      std::cerr << "propagation: run " << run + 1 << "/" << runs.size() << ": "
                << (phases.size() == 2 ? "bare and jig interleaved" : phases[0]) << ", "
                << per_round << " edits at " << o_.rate << " Hz\n";
      auto records = RunPhases(phases, static_cast<long>(run) + 1, per_round, payload);
      for (auto& [phase, by_role] : records) {
        PhaseStats& s = stats[phase];
        std::map<long, std::pair<int, double>> per_edit;  // seq -> (receivers, latest)
        for (const auto& [seq, ns] : by_role["A"]) {
          if (seq > warmup) s.writer_us.push_back(static_cast<double>(ns) / 1000.0);
        }
        by_role.erase("A");
        for (const auto& [receiver, recs] : by_role) {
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
            s.last_us[static_cast<long>(run) * 100000000L + seq] = e.second;
          }
        }
      }
    }

    const long expected = o_.rounds * (per_round - warmup);
    for (const std::string phase : {"jig", "bare"}) {
      for (const auto& r : kReceivers) {
        const auto& v = stats[phase].by_receiver[r];
        const nlohmann::ordered_json line = {
            {"phase", phase},
            {"receiver", r},
            {"samples", v.size()},
            {"missed", expected - static_cast<long>(v.size())},
            {"median_us", RoundTo(Quantile(v, 0.5), 1)},
            {"p99_us", RoundTo(Quantile(v, 0.99), 1)},
            {"max_us", RoundTo(v.empty() ? 0 : *std::max_element(v.begin(), v.end()), 1)}};
        std::cout << line.dump() << std::endl;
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
    const nlohmann::ordered_json summary = {
        {"summary", "propagation"},
        {"edits", per_round * o_.rounds},
        {"rate_hz", o_.rate},
        {"mode", o_.sequential ? "sequential" : "interleaved"},
        {"rounds", o_.rounds},
        {"warmup_per_round", warmup},
        {"receivers", kReceivers.size()},
        {"sample_bytes", sample_bytes},
        {"bare_sample_bytes", bare_bytes},
        {"samples", stats["jig"].all_us.size()},
        {"bare_samples", stats["bare"].all_us.size()},
        {"median_us", RoundTo(median, 1)},
        {"p99_us", RoundTo(p99, 1)},
        {"bare_median_us", RoundTo(bare_median, 1)},
        {"bare_p99_us", RoundTo(bare_p99, 1)},
        {"median_ratio", RoundTo(median_ratio, 3)},
        {"p99_ratio", RoundTo(p99_ratio, 3)},
        // The time until the last of B, C and D had an edit.
        {"all3_median_us", RoundTo(Quantile(jig_last, 0.5), 1)},
        {"all3_p99_us", RoundTo(Quantile(jig_last, 0.99), 1)},
        {"bare_all3_median_us", RoundTo(Quantile(bare_last, 0.5), 1)},
        {"bare_all3_p99_us", RoundTo(Quantile(bare_last, 0.99), 1)},
        // Of that, the time spent in A from the stamp until Set() / write() returned.
        {"writer_median_us", RoundTo(Quantile(stats["jig"].writer_us, 0.5), 1)},
        {"bare_writer_median_us", RoundTo(Quantile(stats["bare"].writer_us, 0.5), 1)},
        {"goal_met", median_ratio > 0 && median_ratio <= 1.3 && p99_ratio <= 2.0}};
    std::cout << summary.dump() << std::endl;
    return 0;
  }

 private:
  // phase -> role (A, B, C, D) -> records.
  std::map<std::string, std::map<std::string, Records>> RunPhases(
      const std::vector<std::string>& phases, long run, long edits, long payload) {
    // Discovery, settling and the end markers take a few seconds; the rest is the edits.
    const long timeout_s = 60 + static_cast<long>(std::ceil(edits / o_.rate));
    std::string phase_list;
    for (const auto& p : phases) phase_list += (phase_list.empty() ? "" : ",") + p;
    const std::string tag = dir_.path() + "/run" + std::to_string(run);
    const std::vector<std::string> common = {"--domain",    std::to_string(o_.domain),
                                             "--timeout-s", std::to_string(timeout_s),
                                             "--phases",    phase_list};
    std::vector<std::unique_ptr<Child>> children;
    for (const auto& r : kReceivers) {
      std::vector<std::string> args = {"--role", "reader", "--name", r, "--out", tag + "-" + r};
      args.insert(args.end(), common.begin(), common.end());
      children.push_back(std::make_unique<Child>("receiver " + r, args, tag + "-" + r + ".log"));
    }
    std::vector<std::string> args = {"--role",    "writer",
                                     "--edits",   std::to_string(edits),
                                     "--rate",    std::to_string(o_.rate),
                                     "--payload", std::to_string(payload),
                                     "--out",     tag + "-A"};
    args.insert(args.end(), common.begin(), common.end());
    children.push_back(std::make_unique<Child>("writer A", args, tag + "-A.log"));

    std::vector<Child*> raw;
    for (auto& c : children) raw.push_back(c.get());
    const std::string failure =
        WaitAll(raw, std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s + 10));
    if (!failure.empty()) {
      if (!Interrupted()) dir_.Keep();  // the logs tell why
      throw std::runtime_error(phase_list + " run failed: " + failure +
                               (Interrupted() ? "" : "\n(logs in " + dir_.path() + ")"));
    }
    std::map<std::string, std::map<std::string, Records>> records;
    for (const auto& phase : phases) {
      records[phase]["A"] = ReadRecords(tag + "-A-" + phase + ".txt");
      for (const auto& r : kReceivers) {
        records[phase][r] = ReadRecords(tag + "-" + r + "-" + phase + ".txt");
      }
    }
    return records;
  }

  Options o_;
  TempDir dir_;
};

}  // namespace
}  // namespace jig::bench

int main(int argc, char** argv) {
  using namespace jig::bench;
  return RunBenchmark<Options>(
      argc, argv, "jig-bench-propagation", kDescription, AddOptions,
      [](const Options& o) { return o.role; }, [](const Options& o) { return Parent(o).Run(); },
      [](const Options& o) { return o.role == "writer" ? RunWriter(o) : RunReader(o); });
}
