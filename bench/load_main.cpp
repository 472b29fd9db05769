// jig-bench-load: N operators (separate processes, 32 by default) editing 1000 fixtures
// at 200 edits/s in all while a real jig-executor runs its 1 kHz loop on the same domain;
// checks that every copy is identical at the end and no acknowledged edit was lost, and
// reports the time to converge after the last edit, each process's memory slope after
// warm-up and the executor's ticks past their deadline during the edits.

#include <jig/core/cli.h>
#include <jig/core/subprocess.h>
#include <jig/core/text.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/participant.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "bench_util.h"

namespace jig::bench {
namespace {

constexpr const char* kDescription =
    "N operators (separate processes: a DDS participant and the fixture session of the\n"
    "jig client each) own an equal share of the fixtures and edit their own and anyone's\n"
    "at a steady rate, together --edits-per-s, while a real jig-executor runs its 1 kHz\n"
    "loop on the same domain (it reads every fixture edit too). At the end every copy must\n"
    "be identical and no acknowledged edit lost. Prints one JSON line per operator, then a\n"
    "summary line (operators, fixtures, edits_per_s, lost_edits, identical, converge_ms,\n"
    "rss_growth_kb_per_min, executor_tick_rate, executor_deadline_misses). Progress on\n"
    "stderr.";

constexpr int kMaxOperators = 64;
// After every operator's done marker, how long a copy must not change to count as settled.
constexpr auto kQuiet = std::chrono::milliseconds(1000);
// Memory is sampled this often; the slope is fitted to the samples after the warm-up.
constexpr auto kRssPeriod = std::chrono::seconds(5);
constexpr double kWarmUpFraction = 0.25;
// Propagation latency histogram: bucket b holds latencies below 1.05^b us.
constexpr int kLatencyBuckets = 420;
constexpr double kLatencyGrowth = 1.05;

struct Options {
  std::string role;  // empty: the parent
  int operators = 32;
  long fixtures = 1000;
  double edits_per_s = 200;
  double minutes = 10;
  long seed = 1;
  int domain = -1;
  int lease_s = 4;
  bool keep = false;
  bool executor = true;
  // The operator role only.
  int op = 0;
  std::string dir;
  long timeout_s = 120;
};

void AddOptions(CLI::App& app, Options& o) {
  app.footer("Transport as for jig: JIG_DDS_TRANSPORT, JIG_DDS_PEERS, JIG_DDS_INTERFACES.");
  app.add_option("--operators", o.operators, "operator processes (default 32)")
      ->check(CLI::Range(2, kMaxOperators))
      ->type_name("N");
  app.add_option("--fixtures", o.fixtures, "fixtures on the domain, shared out (default 1000)")
      ->check(CLI::Range(1L, 100000L))
      ->type_name("F");
  app.add_option("--edits-per-s", o.edits_per_s, "edits per second of all operators (default 200)")
      ->check(CLI::Range(0.1, 100000.0))
      ->type_name("HZ");
  app.add_option("--minutes", o.minutes, "length of the edit phase (default 10)")
      ->check(CLI::Range(0.05, 1440.0))
      ->type_name("M");
  app.add_option("--seed", o.seed,
                 "seed of the operators' choice of fixture and values (default 1)")
      ->check(CLI::Range(0L, 1000000000L))
      ->type_name("N");
  core::AddDomainOption(app, &o.domain, /*required=*/false)
      ->description("DDS domain 0..232 (default: $JIG_DOMAIN, else 211)");
  app.add_option("--lease", o.lease_s,
                 "the operators' participant lease in seconds (default 4, as jig's): with many\n"
                 "processes on few cores one may not run for longer, and its peers drop it")
      ->check(CLI::Range(1, 600))
      ->type_name("S");
  app.add_flag("!--no-executor", o.executor, "run no jig-executor beside the operators");
  app.add_flag("--keep", o.keep, "keep the temporary folder with the operators' logs and dumps");
  // The operator role's options, set by the parent.
  app.add_option("--role", o.role)->check(CLI::IsMember({"operator"}))->group("");
  app.add_option("--op", o.op)->check(CLI::Range(1, kMaxOperators))->group("");
  app.add_option("--dir", o.dir)->group("");
  app.add_option("--timeout-s", o.timeout_s)->check(CLI::Range(1L, 1000000L))->group("");
  app.final_callback([&o] {
    if (o.domain < 0) o.domain = 211;
    if (o.role == "operator" && (o.op == 0 || o.dir.empty())) {
      throw std::invalid_argument("--role operator needs --op and --dir");
    }
    if (o.op > o.operators) {
      throw std::invalid_argument("--op " + std::to_string(o.op) + " is above --operators " +
                                  std::to_string(o.operators));
    }
  });
}

std::string OperatorName(int op) { return "op" + std::to_string(op); }
// Fixture i (1-based) is F0001..; operator ((i - 1) mod N) + 1 creates it.
std::string FixtureName(long i) {
  char name[16];
  std::snprintf(name, sizeof name, "F%04ld", i);
  return name;
}
int OwnerOf(long i, int operators) { return static_cast<int>((i - 1) % operators) + 1; }
bool IsMarker(const std::string& name) {
  return name.rfind("Ready_", 0) == 0 || name.rfind("Done_", 0) == 0;
}

std::string ReportPath(const std::string& dir, int op, const std::string& what) {
  return dir + "/" + OperatorName(op) + "." + what;
}

double EditSeconds(const Options& o) { return o.minutes * 60; }

// ---- The operator role.

// The merge order's key of a write, compared like core::CompareWrites.
using WriteKey = std::tuple<std::uint32_t, bool, std::uint64_t, std::string, std::uint64_t>;

WriteKey KeyOf(const core::Fixture& f) {
  return {f.stamp.generation, f.deleted, f.stamp.revision, f.stamp.author, f.stamp.session};
}

std::string FormatKey(const std::string& name, const WriteKey& k) {
  std::ostringstream s;
  s << name << ' ' << std::get<0>(k) << ' ' << std::get<1>(k) << ' ' << std::get<2>(k) << ' '
    << std::get<3>(k) << ' ' << std::get<4>(k);
  return s.str();
}

std::map<std::string, std::string> RandomParams(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> radius(0.01, 0.1);
  std::uniform_real_distribution<double> length(0.1, 0.5);
  // radius first: the draws keep the order they had.
  std::string r = core::FormatFixed(radius(rng), 5);
  return {{"radius", std::move(r)}, {"length", core::FormatFixed(length(rng), 5)}};
}

bool HasAllLive(const core::FixtureStore& store, const std::vector<std::string>& names) {
  for (const auto& n : names) {
    if (store.FindLive(n) == nullptr) return false;
  }
  return true;
}

void AtomicMax(std::atomic<std::int64_t>& value, std::int64_t candidate) {
  std::int64_t held = value.load();
  while (held < candidate && !value.compare_exchange_weak(held, candidate)) {
  }
}

// Latencies from a write's commit to its arrival here, in fixed buckets: the counts
// of a long run must not grow this process's memory, which is measured.
class LatencyHistogram {
 public:
  void Add(double us) {
    const int b = us < 1 ? 0
                         : std::min(kLatencyBuckets - 1,
                                    static_cast<int>(std::log(us) / std::log(kLatencyGrowth)) + 1);
    ++counts_[b];
    ++total_;
  }
  long total() const { return total_; }
  // The upper edge (us) of the bucket that holds quantile `q`.
  double Quantile(double q) const {
    const long n = total_;
    if (n == 0) return 0;
    const long rank = std::max(1L, static_cast<long>(std::ceil(q * n)));
    long seen = 0;
    for (int b = 0; b < kLatencyBuckets; ++b) {
      seen += counts_[b];
      if (seen >= rank) return std::pow(kLatencyGrowth, b);
    }
    return std::pow(kLatencyGrowth, kLatencyBuckets - 1);
  }

 private:
  std::array<std::atomic<long>, kLatencyBuckets> counts_{};
  std::atomic<long> total_{0};
};

// Least-squares slope of (seconds, KiB) samples in KiB per minute; 0 with fewer than 2.
double SlopeKbPerMin(const std::vector<std::pair<double, long>>& samples) {
  if (samples.size() < 2) return 0;
  double mt = 0, mr = 0;
  for (const auto& [t, r] : samples) {
    mt += t;
    mr += static_cast<double>(r);
  }
  mt /= static_cast<double>(samples.size());
  mr /= static_cast<double>(samples.size());
  double num = 0, den = 0;
  for (const auto& [t, r] : samples) {
    num += (t - mt) * (static_cast<double>(r) - mr);
    den += (t - mt) * (t - mt);
  }
  return den > 0 ? num / den * 60 : 0;
}

int RunOperator(const Options& o) {
  const std::string me = OperatorName(o.op);
  const auto timeout = std::chrono::seconds(o.timeout_s);
  std::atomic<std::int64_t> last_change_ns{0};  // fixtures only, markers left out
  std::atomic<long> changes{0};
  LatencyHistogram latency;
  std::atomic<std::int64_t> latency_max_ns{0};
  // Local edits that lost to a concurrent one, by (fixture, revision): a lost edit
  // can be reported twice (once when the winner replaces it, once at commit).
  std::mutex conflicts_mutex;
  std::set<std::pair<std::string, std::uint64_t>> conflicts;
  dds::ParticipantOptions participant_options =
      dds::ParticipantOptions::FromEnv(o.domain, "jig-bench:" + me);
  participant_options.lease_duration_s = o.lease_s;
  dds::Participant participant(participant_options);
  dds::FixtureSession session(
      participant, core::Author{me, RandomSession()}, [&](const dds::SessionEvent& e) {
        using Type = dds::SessionEvent::Type;
        if (e.type == Type::kConflictLost) {
          std::lock_guard<std::mutex> lock(conflicts_mutex);
          if (conflicts.emplace(e.fixture, e.lost_revision).second && conflicts.size() <= 5) {
            std::cerr << me << ": edit " << e.fixture << " r" << e.lost_revision << " lost to "
                      << e.author << " r" << e.revision << "\n";
          }
        }
        if ((e.type == Type::kCreated || e.type == Type::kUpdated || e.type == Type::kDeleted) &&
            !IsMarker(e.fixture)) {
          AtomicMax(last_change_ns, e.applied_ns);
          ++changes;
          if (e.type == Type::kUpdated && e.written_ns > 0) {
            const std::int64_t ns = e.applied_ns - e.written_ns;
            latency.Add(static_cast<double>(ns) / 1e3);
            AtomicMax(latency_max_ns, ns);
          }
        }
      });

  // Setup: this operator's share of the fixtures, then a barrier so every operator
  // starts editing with every fixture in place.
  const std::map<std::string, std::string> initial = {{"radius", "0.05"}, {"length", "0.3"}};
  std::vector<std::string> everything, mine, ready, done;
  for (long i = 1; i <= o.fixtures; ++i) {
    everything.push_back(FixtureName(i));
    if (OwnerOf(i, o.operators) == o.op) mine.push_back(FixtureName(i));
  }
  for (const auto& name : mine) {
    session.Create("GraspCylinder", name, core::FrameRef::World(), core::Pose::Identity(), initial);
  }
  for (int op = 1; op <= o.operators; ++op) {
    ready.push_back("Ready_" + OperatorName(op));
    done.push_back("Done_" + OperatorName(op));
  }
  // Until every fixture is here and every operator's reader matched, what is missing
  // goes to the parent every second (setup is the slow part with many operators).
  const auto setup_until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    long live = 0;
    const bool all = session.WaitUntil(
        [&](const core::FixtureStore& s) {
          live = 0;
          for (const auto& n : everything) live += s.FindLive(n) != nullptr;
          return live == static_cast<long>(everything.size());
        },
        std::chrono::seconds(1));
    const long matched = static_cast<long>(session.MatchedReaders());
    WriteFileAtomic(ReportPath(o.dir, o.op, "setup"),
                    std::to_string(live) + " " + std::to_string(matched) + "\n");
    if (all && matched >= o.operators - 1) break;
    if (std::chrono::steady_clock::now() >= setup_until) {
      throw std::runtime_error("timed out in setup: " + std::to_string(live) + " of " +
                               std::to_string(everything.size()) + " fixtures, " +
                               std::to_string(matched) + " readers matched");
    }
  }
  session.Create("GraspCylinder", "Ready_" + me, core::FrameRef::World(), core::Pose::Identity(),
                 {});
  if (!session.WaitUntil([&](const core::FixtureStore& s) { return HasAllLive(s, ready); },
                         timeout)) {
    throw std::runtime_error("timed out waiting for every operator to be ready");
  }

  // The edit phase, on an absolute schedule.
  std::mt19937_64 rng(static_cast<std::uint64_t>(o.seed) * 1000003u + static_cast<unsigned>(o.op));
  const double rate = o.edits_per_s / o.operators;
  const double seconds = EditSeconds(o);
  const long count = std::max(1L, std::lround(rate * seconds));
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / rate));
  // Streamed to the file as edits are acknowledged, so the log itself does not
  // grow this process's memory (which is measured).
  std::ofstream acked(ReportPath(o.dir, o.op, "acked"));
  if (!acked) throw std::runtime_error("cannot write " + ReportPath(o.dir, o.op, "acked"));
  long acked_count = 0, refused = 0;
  std::int64_t first_commit_ns = 0, last_commit_ns = 0;
  std::vector<std::pair<double, long>> rss;  // (s since the start, KiB)
  rss.reserve(static_cast<std::size_t>(seconds / 5) + 4);
  // Operators tick a fraction of a period apart: all released by the same barrier,
  // they would otherwise edit at the same instants and collide far more than people do.
  const auto start = std::chrono::steady_clock::now() + period * (o.op - 1) / o.operators;
  auto next_progress = start;
  auto next_rss = start;
  for (long i = 0; i < count; ++i) {
    std::this_thread::sleep_until(start + period * i);
    // Half the edits on the operator's own fixtures, half on anyone's.
    const std::string name =
        rng() % 2 == 0 ? mine[rng() % mine.size()] : everything[rng() % everything.size()];
    try {
      const core::Fixture v = session.Set(name, RandomParams(rng), std::nullopt);
      AtomicMax(last_change_ns, NowNs());
      ++acked_count;
      if (first_commit_ns == 0) first_commit_ns = v.stamp.stamp_ns;
      last_commit_ns = std::max(last_commit_ns, v.stamp.stamp_ns);
      acked << FormatKey(name, KeyOf(v)) << ' ' << v.stamp.stamp_ns << '\n';
    } catch (const std::exception& e) {
      if (refused++ < 5)
        std::cerr << me << ": edit of " << name << " refused: " << e.what() << "\n";
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_rss) {
      rss.emplace_back(std::chrono::duration<double>(now - start).count(), RssKb());
      next_rss += kRssPeriod;
    }
    if (now >= next_progress) {
      WriteFileAtomic(ReportPath(o.dir, o.op, "progress"), std::to_string(acked_count) + "\n");
      next_progress += std::chrono::seconds(1);
    }
  }
  rss.emplace_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                   RssKb());
  WriteFileAtomic(ReportPath(o.dir, o.op, "progress"), std::to_string(acked_count) + "\n");
  WriteFileAtomic(ReportPath(o.dir, o.op, "edited"), "");
  session.Create("GraspCylinder", "Done_" + me, core::FrameRef::World(), core::Pose::Identity(),
                 {});

  // Every other operator's last edit precedes its done marker on its writer, so
  // once all markers are here every edit is too; then wait for the copy to settle.
  if (!session.WaitUntil([&](const core::FixtureStore& s) { return HasAllLive(s, done); },
                         timeout)) {
    throw std::runtime_error("timed out waiting for every operator's done marker");
  }
  long seen = changes;
  auto quiet_since = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - quiet_since < kQuiet) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (changes != seen) {
      seen = changes;
      quiet_since = std::chrono::steady_clock::now();
    }
  }

  std::ostringstream final_state;
  long live = 0;
  for (const core::Fixture& f : session.All()) {
    if (IsMarker(f.name)) continue;
    if (!f.deleted) ++live;
    final_state << FormatKey(f.name, KeyOf(f)) << '\n';
  }
  acked.close();
  if (!acked) throw std::runtime_error("cannot write " + ReportPath(o.dir, o.op, "acked"));
  WriteFileAtomic(ReportPath(o.dir, o.op, "final"), final_state.str());
  // The slope after the warm-up: allocator pools, Fast DDS' histories and the
  // store's maps fill during the first part of the run.
  const double warm_up_s = kWarmUpFraction * seconds;
  std::vector<std::pair<double, long>> warm;
  for (const auto& sample : rss) {
    if (sample.first >= warm_up_s) warm.push_back(sample);
  }
  std::ostringstream report;
  report << "digest " << HashHex(session.Digest()) << '\n'
         << "live " << live << '\n'
         << "acked " << acked_count << '\n'
         << "refused " << refused << '\n'
         << "conflicts " <<
      [&] {
        std::lock_guard<std::mutex> lock(conflicts_mutex);
        return conflicts.size();
      }() << '\n'
         << "first_commit_ns " << first_commit_ns << '\n'
         << "last_commit_ns " << last_commit_ns << '\n'
         << "last_change_ns " << last_change_ns << '\n'
         << "received " << latency.total() << '\n'
         << "latency_p50_us " << std::lround(latency.Quantile(0.5)) << '\n'
         << "latency_p99_us " << std::lround(latency.Quantile(0.99)) << '\n'
         << "latency_max_us " << latency_max_ns / 1000 << '\n'
         << "rss_start_kb " << (warm.empty() ? 0 : warm.front().second) << '\n'
         << "rss_end_kb " << rss.back().second << '\n'
         << "rss_samples " << warm.size() << '\n'
         << "rss_slope_milli_kb_per_min " << std::lround(SlopeKbPerMin(warm) * 1000) << '\n';
  WriteFileAtomic(ReportPath(o.dir, o.op, "report"), report.str());

  // Stay until every operator has reported, so no copy sees a peer leave (and
  // relays) while another is still settling.
  WaitFor([&] { return FileExists(o.dir + "/exit"); }, timeout, "the parent's exit signal",
          std::chrono::milliseconds(20));
  return 0;
}

// ---- The parent.

std::map<std::string, std::string> ReadReport(const std::string& path) {
  std::map<std::string, std::string> out;
  std::istringstream in(ReadFile(path));
  std::string key, value;
  while (in >> key >> value) out[key] = value;
  return out;
}

std::int64_t Num(const std::map<std::string, std::string>& report, const std::string& key) {
  auto it = report.find(key);
  return it == report.end() ? 0 : std::stoll(it->second);
}

// name -> key of every write listed in a dump (one "name gen deleted rev author session" a line).
std::vector<std::pair<std::string, WriteKey>> ReadKeys(const std::string& path) {
  std::vector<std::pair<std::string, WriteKey>> out;
  std::istringstream in(ReadFile(path));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::string name, author;
    std::uint32_t generation = 0;
    bool deleted = false;
    std::uint64_t revision = 0, session = 0;
    if (l >> name >> generation >> deleted >> revision >> author >> session) {
      out.emplace_back(name, WriteKey{generation, deleted, revision, author, session});
    }
  }
  return out;
}

// Acknowledged edits whose fixture's final version orders below them: edits
// that vanished without being superseded (a missing fixture counts too).
long LostEdits(const std::vector<std::pair<std::string, WriteKey>>& acked,
               const std::map<std::string, WriteKey>& final_state) {
  long lost = 0;
  for (const auto& [name, key] : acked) {
    auto it = final_state.find(name);
    if (it == final_state.end() || it->second < key) ++lost;
  }
  return lost;
}

// A jig-executor on the domain, idle at 1 kHz with the valves scene, reporting its loop
// every second; the figures of its latest report are kept.
class Executor {
 public:
  struct Loop {
    long ticks = 0, late = 0;
    double wall_s = 0, late_max_us = 0;
  };

  Executor(const Options& o, const std::string& dir) {
    core::SubprocessOptions options;
    options.parent_death_signal = SIGKILL;
    options.on_line = [this](const std::string& line) { OnLine(line); };
    process_ = std::make_unique<core::Subprocess>(
        std::vector<std::string>{core::ExecutableDir() + "/jig-executor", "--domain",
                                 std::to_string(o.domain), "--scene",
                                 std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene",
                                 "--base", "0 -0.55 0 0 0 0", "--loop-report", "1"},
        dir + "/executor.log", options);
    WaitFor(
        [this] {
          if (!process_->running()) {
            throw std::runtime_error("jig-executor left: " + Tail(process_->log()));
          }
          std::lock_guard<std::mutex> lock(mutex_);
          return ready_;
        },
        std::chrono::seconds(60), "jig-executor to be ready", std::chrono::milliseconds(20));
  }
  ~Executor() {
    if (process_) process_->Stop(std::chrono::milliseconds(5000));
  }

  Loop latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }
  bool realtime() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return realtime_;
  }
  bool running() { return process_->running(); }
  const std::string& log() const { return process_->log(); }

 private:
  // "jig-executor: loop: T ticks in W s (R Hz), L late (P %), latest by X us"
  void OnLine(const std::string& line) {
    Loop l;
    double rate = 0, percent = 0;
    std::lock_guard<std::mutex> lock(mutex_);
    if (std::sscanf(line.c_str(),
                    "jig-executor: loop: %ld ticks in %lf s (%lf Hz), %ld late (%lf %%), latest "
                    "by %lf us",
                    &l.ticks, &l.wall_s, &rate, &l.late, &percent, &l.late_max_us) == 6) {
      latest_ = l;
    } else if (line == "jig-executor: ready") {
      ready_ = true;
    } else if (line.find("real-time priority") != std::string::npos) {
      realtime_ = true;
    }
  }

  mutable std::mutex mutex_;
  Loop latest_;
  bool ready_ = false, realtime_ = false;
  std::unique_ptr<core::Subprocess> process_;
};

bool AllExist(const std::string& dir, int operators, const std::string& what) {
  for (int op = 1; op <= operators; ++op) {
    if (!FileExists(ReportPath(dir, op, what))) return false;
  }
  return true;
}

int RunParent(const Options& o) {
  TempDir dir("jig-bench-load");
  if (o.keep) dir.Keep();
  const double seconds = EditSeconds(o);
  std::cerr << "load: " << o.operators << " operators, " << o.fixtures << " fixtures, "
            << o.edits_per_s << " edits/s in all for " << seconds << " s, domain " << o.domain
            << ", folder " << dir.path() << "\n";
  std::unique_ptr<Executor> executor;
  if (o.executor) {
    executor = std::make_unique<Executor>(o, dir.path());
    std::cerr << "load: jig-executor ready" << (executor->realtime() ? " (real-time priority)" : "")
              << "\n";
  }
  // Setup (every fixture to every operator) grows with operators times fixtures.
  const long timeout_s =
      300 + o.operators * o.fixtures / 50 + static_cast<long>(std::ceil(seconds));
  std::vector<std::unique_ptr<Child>> children;
  std::vector<Child*> raw;
  for (int op = 1; op <= o.operators; ++op) {
    std::ostringstream rate, minutes;
    rate << o.edits_per_s;
    minutes << o.minutes;
    children.push_back(std::make_unique<Child>(
        OperatorName(op), std::vector<std::string>{"--role",        "operator",
                                                   "--op",          std::to_string(op),
                                                   "--operators",   std::to_string(o.operators),
                                                   "--fixtures",    std::to_string(o.fixtures),
                                                   "--dir",         dir.path(),
                                                   "--domain",      std::to_string(o.domain),
                                                   "--edits-per-s", rate.str(),
                                                   "--minutes",     minutes.str(),
                                                   "--seed",        std::to_string(o.seed),
                                                   "--timeout-s",   std::to_string(timeout_s)},
        ReportPath(dir.path(), op, "log")));
    raw.push_back(children.back().get());
  }

  // Wait for every report, with progress every 5 s; a failed child ends the run. The
  // executor's loop is read when every operator has started and when every one has
  // finished editing.
  const auto started = std::chrono::steady_clock::now();
  const auto deadline = started + std::chrono::seconds(2 * timeout_s);
  auto next_progress = started + std::chrono::seconds(5);
  std::optional<Executor::Loop> loop_from, loop_to;
  double setup_s = -1;  // until every operator edits
  std::string failure;
  for (;;) {
    if (setup_s < 0 && AllExist(dir.path(), o.operators, "progress")) {
      setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    }
    if (executor && !loop_from && AllExist(dir.path(), o.operators, "progress")) {
      loop_from = executor->latest();
    }
    if (executor && loop_from && !loop_to && AllExist(dir.path(), o.operators, "edited")) {
      loop_to = executor->latest();
    }
    if (AllExist(dir.path(), o.operators, "report")) break;
    for (Child* c : raw) {
      if (c->Wait(std::chrono::milliseconds(0))) {
        failure = c->name() + " left before reporting; its log ends:\n" + Tail(c->log());
      }
    }
    if (failure.empty() && executor && !executor->running()) {
      failure = "jig-executor left; its log ends:\n" + Tail(executor->log());
    }
    if (failure.empty() && Interrupted()) failure = "interrupted";
    if (failure.empty() && std::chrono::steady_clock::now() >= deadline) {
      failure = "timed out waiting for the operators' reports";
    }
    if (!failure.empty()) break;
    if (std::chrono::steady_clock::now() >= next_progress) {
      const auto elapsed = std::chrono::duration_cast<std::chrono::seconds>(
          std::chrono::steady_clock::now() - started);
      long acked = 0, reported = 0, editing = 0;
      for (int op = 1; op <= o.operators; ++op) {
        const std::string p = ReadFile(ReportPath(dir.path(), op, "progress"));
        if (!p.empty()) {
          ++editing;
          acked += std::stol(p);
        }
        if (FileExists(ReportPath(dir.path(), op, "report"))) ++reported;
      }
      std::cerr << "load: " << elapsed.count() << " s, " << editing << "/" << o.operators
                << " editing, " << acked << " edits acknowledged";
      if (editing < o.operators) {
        // Setup: the fewest fixtures and matched readers any operator has.
        long live = -1, matched = -1;
        for (int op = 1; op <= o.operators; ++op) {
          std::istringstream in(ReadFile(ReportPath(dir.path(), op, "setup")));
          long l = 0, m = 0;
          in >> l >> m;
          live = live < 0 ? l : std::min(live, l);
          matched = matched < 0 ? m : std::min(matched, m);
        }
        std::cerr << ", setup: fixtures >= " << live << ", readers >= " << matched;
      }
      if (executor) {
        const Executor::Loop l = executor->latest();
        std::cerr << ", executor " << l.ticks << " ticks, " << l.late << " late";
      }
      std::cerr << ", reported " << reported << "/" << o.operators << "\n";
      next_progress += std::chrono::seconds(5);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (failure.empty()) {
    WriteFile(dir.path() + "/exit", "");
    failure = WaitAll(raw, std::chrono::steady_clock::now() + std::chrono::seconds(60));
  }
  if (!failure.empty()) {
    for (Child* c : raw) c->Kill();
    if (!Interrupted()) dir.Keep();  // the logs tell why
    std::cerr << "jig-bench-load: " << failure
              << (Interrupted() ? "" : "\n(logs in " + dir.path() + ")") << "\n";
    return 1;
  }
  executor.reset();  // stopped: its last line is in its log

  std::vector<std::map<std::string, std::string>> reports;
  std::vector<std::pair<std::string, WriteKey>> all_acked;
  std::vector<std::map<std::string, WriteKey>> finals;
  for (int op = 1; op <= o.operators; ++op) {
    reports.push_back(ReadReport(ReportPath(dir.path(), op, "report")));
    const auto acked = ReadKeys(ReportPath(dir.path(), op, "acked"));
    all_acked.insert(all_acked.end(), acked.begin(), acked.end());
    std::map<std::string, WriteKey> final_state;
    for (const auto& [name, key] : ReadKeys(ReportPath(dir.path(), op, "final"))) {
      final_state[name] = key;
    }
    finals.push_back(std::move(final_state));
  }

  bool identical = true;
  long lost = 0, total_acked = 0, conflicts = 0, refused = 0, live_min = o.fixtures;
  long rss_start = 0, rss_end = 0;
  double slope_max = -1e300;
  std::int64_t first_commit = 0, last_commit = 0, last_change = 0;
  double latency_p50 = 0, latency_p99 = 0, latency_max = 0;
  for (int i = 0; i < o.operators; ++i) {
    const auto& r = reports[i];
    identical = identical && r.at("digest") == reports[0].at("digest");
    lost = std::max(lost, LostEdits(all_acked, finals[i]));
    total_acked += Num(r, "acked");
    conflicts += Num(r, "conflicts");
    refused += Num(r, "refused");
    live_min = std::min<long>(live_min, Num(r, "live"));
    rss_start = std::max<long>(rss_start, Num(r, "rss_start_kb"));
    rss_end = std::max<long>(rss_end, Num(r, "rss_end_kb"));
    slope_max = std::max(slope_max, Num(r, "rss_slope_milli_kb_per_min") / 1000.0);
    if (Num(r, "first_commit_ns") > 0 &&
        (first_commit == 0 || Num(r, "first_commit_ns") < first_commit)) {
      first_commit = Num(r, "first_commit_ns");
    }
    last_commit = std::max(last_commit, Num(r, "last_commit_ns"));
    last_change = std::max(last_change, Num(r, "last_change_ns"));
    latency_p50 = std::max<double>(latency_p50, Num(r, "latency_p50_us") / 1e3);
    latency_p99 = std::max<double>(latency_p99, Num(r, "latency_p99_us") / 1e3);
    latency_max = std::max<double>(latency_max, Num(r, "latency_max_us") / 1e3);
  }
  for (int i = 0; i < o.operators; ++i) {
    const auto& r = reports[i];
    const nlohmann::ordered_json line = {
        {"operator", OperatorName(i + 1)},
        {"edits", Num(r, "acked")},
        {"refused", Num(r, "refused")},
        {"conflicts", Num(r, "conflicts")},
        {"live", Num(r, "live")},
        {"digest", r.at("digest")},
        {"lost_edits", LostEdits(all_acked, finals[i])},
        {"received", Num(r, "received")},
        {"latency_p50_ms", RoundTo(Num(r, "latency_p50_us") / 1e3, 3)},
        {"latency_p99_ms", RoundTo(Num(r, "latency_p99_us") / 1e3, 3)},
        {"latency_max_ms", RoundTo(Num(r, "latency_max_us") / 1e3, 3)},
        {"last_change_ms_after_last_edit",
         RoundTo(static_cast<double>(Num(r, "last_change_ns") - last_commit) / 1e6, 2)},
        {"rss_start_kb", Num(r, "rss_start_kb")},
        {"rss_end_kb", Num(r, "rss_end_kb")},
        {"rss_samples", Num(r, "rss_samples")},
        {"rss_growth_kb_per_min", RoundTo(Num(r, "rss_slope_milli_kb_per_min") / 1000.0, 1)}};
    std::cout << line.dump() << std::endl;
  }
  const double duration_s = static_cast<double>(last_commit - first_commit) / 1e9;
  const double converge_ms =
      std::max<double>(0, static_cast<double>(last_change - last_commit) / 1e6);
  // One round trip: an edit out and an answer back, each as slow as the slowest copy's
  // 99th percentile of arrival.
  const double round_trip_ms = 2 * latency_p99;
  nlohmann::ordered_json summary = {
      {"summary", "load"},
      {"operators", o.operators},
      {"fixtures", o.fixtures},
      {"live_fixtures_min", live_min},
      {"minutes", o.minutes},
      {"lease_s", o.lease_s},
      {"setup_s", RoundTo(setup_s, 1)},
      {"target_edits_per_s", o.edits_per_s},
      {"edits", total_acked},
      {"refused", refused},
      {"conflicts", conflicts},
      {"edit_phase_s", RoundTo(duration_s, 3)},
      {"edits_per_s", duration_s > 0 ? RoundTo(total_acked / duration_s, 1) : 0.0},
      {"lost_edits", lost},
      {"identical", identical},
      {"converge_ms", RoundTo(converge_ms, 2)},
      {"latency_p50_ms", RoundTo(latency_p50, 3)},
      {"latency_p99_ms", RoundTo(latency_p99, 3)},
      {"latency_max_ms", RoundTo(latency_max, 3)},
      {"round_trip_ms", RoundTo(round_trip_ms, 3)},
      {"converged_within_round_trip", converge_ms <= round_trip_ms},
      {"rss_start_kb", rss_start},
      {"rss_end_kb", rss_end},
      {"rss_growth_kb_per_min", RoundTo(slope_max, 1)}};
  if (loop_from && loop_to) {
    const long ticks = loop_to->ticks - loop_from->ticks;
    const double wall = loop_to->wall_s - loop_from->wall_s;
    const long late = loop_to->late - loop_from->late;
    summary["executor_ticks"] = ticks;
    summary["executor_tick_rate"] = wall > 0 ? RoundTo(ticks / wall, 1) : 0.0;
    summary["executor_deadline_misses"] = late;
    summary["executor_deadline_miss_rate"] =
        ticks > 0 ? RoundTo(static_cast<double>(late) / ticks, 6) : 0.0;
    summary["executor_late_max_us_whole_run"] = RoundTo(loop_to->late_max_us, 0);
  }
  std::cout << summary.dump() << std::endl;
  return identical && lost == 0 ? 0 : 1;
}

}  // namespace
}  // namespace jig::bench

int main(int argc, char** argv) {
  using namespace jig::bench;
  return RunBenchmark<Options>(
      argc, argv, "jig-bench-load", kDescription, AddOptions,
      [](const Options& o) { return o.role.empty() ? "" : OperatorName(o.op); }, RunParent,
      RunOperator);
}
