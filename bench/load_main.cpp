// jig-bench-load: 4 operators (separate processes) editing their own and shared
// fixtures at a steady rate; checks that every copy is identical at the end, that
// no acknowledged edit was lost and that memory stays flat, and reports the edit
// rate and the time to converge after the last edit.

#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/participant.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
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
    "4 operators (separate processes), each with 5 fixtures of its own and 4 shared\n"
    "by all, edit at a steady rate. At the end every copy must be identical and no\n"
    "acknowledged edit lost. Prints one JSON line per operator, then a summary line\n"
    "(edits_per_s, converge_ms, lost_edits, identical, memory). Progress on stderr.";

constexpr int kOperators = 4;
constexpr int kOwnFixtures = 5;
constexpr int kSharedFixtures = 4;
// After every operator's done marker, how long a copy must not change to count as settled.
constexpr auto kQuiet = std::chrono::milliseconds(1000);

struct Options {
  std::string role;  // empty: the parent
  double seconds = 60;
  double rate = 50;
  long seed = 1;
  int domain = -1;
  bool keep = false;
  // The operator role only.
  int op = 0;
  std::string dir;
  long timeout_s = 120;
};

void AddOptions(CLI::App& app, Options& o) {
  app.footer("Transport as for jig: JIG_DDS_TRANSPORT, JIG_DDS_PEERS, JIG_DDS_INTERFACES.");
  app.add_option("--seconds", o.seconds, "length of the edit phase (default 60)")
      ->check(CLI::Range(1.0, 86400.0))
      ->type_name("S");
  app.add_option("--rate", o.rate, "edits per second per operator (default 50)")
      ->check(CLI::Range(0.1, 10000.0))
      ->type_name("HZ");
  app.add_option("--seed", o.seed,
                 "seed of the operators' choice of fixture and values (default 1)")
      ->check(CLI::Range(0L, 1000000000L))
      ->type_name("N");
  core::AddDomainOption(app, &o.domain, /*required=*/false)
      ->description("DDS domain 0..232 (default: $JIG_DOMAIN, else 211)");
  app.add_flag("--keep", o.keep, "keep the temporary folder with the operators' logs and dumps");
  // The operator role's options, set by the parent.
  app.add_option("--role", o.role)->check(CLI::IsMember({"operator"}))->group("");
  app.add_option("--op", o.op)->check(CLI::Range(1, kOperators))->group("");
  app.add_option("--dir", o.dir)->group("");
  app.add_option("--timeout-s", o.timeout_s)->check(CLI::Range(1L, 1000000L))->group("");
  app.final_callback([&o] {
    if (o.domain < 0) o.domain = 211;
    if (o.role == "operator" && (o.op == 0 || o.dir.empty())) {
      throw std::invalid_argument("--role operator needs --op and --dir");
    }
  });
}

std::string OperatorName(int op) { return "op" + std::to_string(op); }
std::string OwnFixture(int op, int i) { return OperatorName(op) + "_f" + std::to_string(i); }
std::string SharedFixture(int i) { return "Shared" + std::to_string(i); }
bool IsMarker(const std::string& name) {
  return name.rfind("Ready_", 0) == 0 || name.rfind("Done_", 0) == 0;
}

std::string ReportPath(const std::string& dir, int op, const std::string& what) {
  return dir + "/" + OperatorName(op) + "." + what;
}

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

int RunOperator(const Options& o) {
  const std::string me = OperatorName(o.op);
  const auto timeout = std::chrono::seconds(o.timeout_s);
  std::atomic<std::int64_t> last_change_ns{0};  // fixtures only, markers left out
  std::atomic<long> changes{0};
  // Local edits that lost to a concurrent one, by (fixture, revision): a lost edit
  // can be reported twice (once when the winner replaces it, once at commit).
  std::mutex conflicts_mutex;
  std::set<std::pair<std::string, std::uint64_t>> conflicts;
  dds::Participant participant(dds::ParticipantOptions::FromEnv(o.domain, "jig-bench:" + me));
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
        }
      });

  // Setup: own fixtures, the shared ones (op1 creates them), then a barrier so
  // every operator starts editing with every fixture in place.
  const std::map<std::string, std::string> initial = {{"radius", "0.05"}, {"length", "0.3"}};
  for (int i = 1; i <= kOwnFixtures; ++i) {
    session.Create("GraspCylinder", OwnFixture(o.op, i), core::FrameRef::World(),
                   core::Pose::Identity(), initial);
  }
  if (o.op == 1) {
    for (int i = 1; i <= kSharedFixtures; ++i) {
      session.Create("GraspCylinder", SharedFixture(i), core::FrameRef::World(),
                     core::Pose::Identity(), initial);
    }
  }
  std::vector<std::string> everything, ready, done;
  for (int op = 1; op <= kOperators; ++op) {
    for (int i = 1; i <= kOwnFixtures; ++i) everything.push_back(OwnFixture(op, i));
    ready.push_back("Ready_" + OperatorName(op));
    done.push_back("Done_" + OperatorName(op));
  }
  for (int i = 1; i <= kSharedFixtures; ++i) everything.push_back(SharedFixture(i));
  if (!session.WaitUntil([&](const core::FixtureStore& s) { return HasAllLive(s, everything); },
                         timeout)) {
    throw std::runtime_error("timed out waiting for every operator's fixtures");
  }
  WaitFor([&] { return session.MatchedReaders() >= kOperators - 1; }, timeout,
          "every operator's reader to match", std::chrono::milliseconds(20));
  session.Create("GraspCylinder", "Ready_" + me, core::FrameRef::World(), core::Pose::Identity(),
                 {});
  if (!session.WaitUntil([&](const core::FixtureStore& s) { return HasAllLive(s, ready); },
                         timeout)) {
    throw std::runtime_error("timed out waiting for every operator to be ready");
  }

  // The edit phase, on an absolute schedule.
  std::mt19937_64 rng(static_cast<std::uint64_t>(o.seed) * 1000003u + static_cast<unsigned>(o.op));
  const long count = std::max(1L, std::lround(o.rate * o.seconds));
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / o.rate));
  // Streamed to the file as edits are acknowledged, so the log itself does not
  // grow this process's memory (which is measured).
  std::ofstream acked(ReportPath(o.dir, o.op, "acked"));
  if (!acked) throw std::runtime_error("cannot write " + ReportPath(o.dir, o.op, "acked"));
  long acked_count = 0, refused = 0;
  std::int64_t first_commit_ns = 0, last_commit_ns = 0;
  long rss_start_kb = 0, rss_mid_kb = 0;
  // Operators tick a fraction of a period apart: all released by the same barrier,
  // they would otherwise edit at the same instants and collide far more than people do.
  const auto start = std::chrono::steady_clock::now() + period * (o.op - 1) / kOperators;
  auto next_progress = start;
  for (long i = 0; i < count; ++i) {
    std::this_thread::sleep_until(start + period * i);
    const bool shared = rng() % 2 == 0;
    const std::string name = shared ? SharedFixture(static_cast<int>(rng() % kSharedFixtures) + 1)
                                    : OwnFixture(o.op, static_cast<int>(rng() % kOwnFixtures) + 1);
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
    if (i == count / 10) rss_start_kb = RssKb();
    if (i == count / 2) rss_mid_kb = RssKb();
    if (std::chrono::steady_clock::now() >= next_progress) {
      WriteFileAtomic(ReportPath(o.dir, o.op, "progress"), std::to_string(acked_count) + "\n");
      next_progress += std::chrono::seconds(1);
    }
  }
  const long rss_end_kb = RssKb();
  WriteFileAtomic(ReportPath(o.dir, o.op, "progress"), std::to_string(acked_count) + "\n");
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
    if (!f.deleted) ++live;
    final_state << FormatKey(f.name, KeyOf(f)) << '\n';
  }
  acked.close();
  if (!acked) throw std::runtime_error("cannot write " + ReportPath(o.dir, o.op, "acked"));
  WriteFileAtomic(ReportPath(o.dir, o.op, "final"), final_state.str());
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
         << "rss_start_kb " << rss_start_kb << '\n'
         << "rss_mid_kb " << rss_mid_kb << '\n'
         << "rss_end_kb " << rss_end_kb << '\n';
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

int RunParent(const Options& o) {
  TempDir dir("jig-bench-load");
  if (o.keep) dir.Keep();
  std::cerr << "load: " << kOperators << " operators x " << o.rate << " edits/s for " << o.seconds
            << " s, domain " << o.domain << ", folder " << dir.path() << "\n";
  const long timeout_s = 120 + static_cast<long>(std::ceil(o.seconds));
  std::vector<std::unique_ptr<Child>> children;
  std::vector<Child*> raw;
  for (int op = 1; op <= kOperators; ++op) {
    std::ostringstream rate, seconds;
    rate << o.rate;
    seconds << o.seconds;
    children.push_back(std::make_unique<Child>(
        OperatorName(op),
        std::vector<std::string>{"--role", "operator", "--op", std::to_string(op), "--dir",
                                 dir.path(), "--domain", std::to_string(o.domain), "--rate",
                                 rate.str(), "--seconds", seconds.str(), "--seed",
                                 std::to_string(o.seed), "--timeout-s", std::to_string(timeout_s)},
        ReportPath(dir.path(), op, "log")));
    raw.push_back(children.back().get());
  }

  // Wait for every report, with progress every 5 s; a failed child ends the run.
  const auto started = std::chrono::steady_clock::now();
  const auto deadline = started + std::chrono::seconds(2 * timeout_s);
  auto next_progress = started + std::chrono::seconds(5);
  std::string failure;
  for (;;) {
    int reported = 0;
    for (int op = 1; op <= kOperators; ++op) {
      if (FileExists(ReportPath(dir.path(), op, "report"))) ++reported;
    }
    if (reported == kOperators) break;
    for (Child* c : raw) {
      if (c->Wait(std::chrono::milliseconds(0))) {
        failure = c->name() + " left before reporting; its log ends:\n" + Tail(c->log());
      }
    }
    if (failure.empty() && Interrupted()) failure = "interrupted";
    if (failure.empty() && std::chrono::steady_clock::now() >= deadline) {
      failure = "timed out waiting for the operators' reports";
    }
    if (!failure.empty()) break;
    if (std::chrono::steady_clock::now() >= next_progress) {
      const auto elapsed = std::chrono::duration_cast<std::chrono::seconds>(
          std::chrono::steady_clock::now() - started);
      std::cerr << "load: " << elapsed.count() << " s, acknowledged edits:";
      for (int op = 1; op <= kOperators; ++op) {
        std::string p = ReadFile(ReportPath(dir.path(), op, "progress"));
        if (!p.empty() && p.back() == '\n') p.pop_back();
        std::cerr << ' ' << OperatorName(op) << '=' << (p.empty() ? "0" : p);
      }
      std::cerr << ", reported " << reported << "/" << kOperators << "\n";
      next_progress += std::chrono::seconds(5);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (failure.empty()) {
    WriteFile(dir.path() + "/exit", "");
    failure = WaitAll(raw, std::chrono::steady_clock::now() + std::chrono::seconds(30));
  }
  if (!failure.empty()) {
    for (Child* c : raw) c->Kill();
    if (!Interrupted()) dir.Keep();  // the logs tell why
    std::cerr << "jig-bench-load: " << failure
              << (Interrupted() ? "" : "\n(logs in " + dir.path() + ")") << "\n";
    return 1;
  }

  std::vector<std::map<std::string, std::string>> reports;
  std::vector<std::pair<std::string, WriteKey>> all_acked;
  std::vector<std::map<std::string, WriteKey>> finals;
  for (int op = 1; op <= kOperators; ++op) {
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
  long lost = 0, total_acked = 0, conflicts = 0, refused = 0;
  long rss_start = 0, rss_end = 0, growth = 0;
  std::int64_t first_commit = 0, last_commit = 0, last_change = 0;
  for (int i = 0; i < kOperators; ++i) {
    const auto& r = reports[i];
    const long op_lost = LostEdits(all_acked, finals[i]);
    identical = identical && r.at("digest") == reports[0].at("digest");
    lost = std::max(lost, op_lost);
    total_acked += Num(r, "acked");
    conflicts += Num(r, "conflicts");
    refused += Num(r, "refused");
    rss_start = std::max<long>(rss_start, Num(r, "rss_start_kb"));
    rss_end = std::max<long>(rss_end, Num(r, "rss_end_kb"));
    growth = std::max<long>(growth, Num(r, "rss_end_kb") - Num(r, "rss_start_kb"));
    if (Num(r, "first_commit_ns") > 0 &&
        (first_commit == 0 || Num(r, "first_commit_ns") < first_commit)) {
      first_commit = Num(r, "first_commit_ns");
    }
    last_commit = std::max(last_commit, Num(r, "last_commit_ns"));
    last_change = std::max(last_change, Num(r, "last_change_ns"));
  }
  for (int i = 0; i < kOperators; ++i) {
    const auto& r = reports[i];
    const nlohmann::ordered_json line = {
        {"operator", OperatorName(i + 1)},
        {"edits", Num(r, "acked")},
        {"refused", Num(r, "refused")},
        {"conflicts", Num(r, "conflicts")},
        {"live", Num(r, "live")},
        {"digest", r.at("digest")},
        {"lost_edits", LostEdits(all_acked, finals[i])},
        {"last_change_ms_after_last_edit",
         RoundTo(static_cast<double>(Num(r, "last_change_ns") - last_commit) / 1e6, 2)},
        {"rss_start_kb", Num(r, "rss_start_kb")},
        {"rss_mid_kb", Num(r, "rss_mid_kb")},
        {"rss_end_kb", Num(r, "rss_end_kb")}};
    std::cout << line.dump() << std::endl;
  }
  const double duration_s = static_cast<double>(last_commit - first_commit) / 1e9;
  const nlohmann::ordered_json summary = {
      {"summary", "load"},
      {"operators", kOperators},
      {"seconds", o.seconds},
      {"rate_per_operator", o.rate},
      {"edits", total_acked},
      {"refused", refused},
      {"conflicts", conflicts},
      {"edit_phase_s", RoundTo(duration_s, 3)},
      {"edits_per_s", duration_s > 0 ? RoundTo(total_acked / duration_s, 1) : 0.0},
      {"converge_ms",
       RoundTo(std::max<double>(0, static_cast<double>(last_change - last_commit) / 1e6), 2)},
      {"lost_edits", lost},
      {"identical", identical},
      {"rss_start_kb", rss_start},
      {"rss_end_kb", rss_end},
      {"memory_growth_kb", growth}};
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
