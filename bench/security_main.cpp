// jig-bench-security: what DDS Security costs. Fixture propagation (jig-bench-propagation's
// jig phase: A edits, B, C and D apply) with and without security, alternating in the same
// run, and the time a joining operator needs until the fixtures already on the domain
// have reached it (authentication handshake, secure discovery, delivery), both with a
// fresh PKI made by scripts/pki.

#include <jig/core/cli.h>
#include <jig/core/subprocess.h>
#include <jig/core/text.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/participant.h>
#include <jig/link/harness.h>
#include <jig/link/profile.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.h"

namespace jig::bench {
namespace {

constexpr const char* kDescription =
    "Measures what DDS Security costs jig: the median fixture propagation from one\n"
    "client to three others (jig-bench-propagation's jig phase) with security over the\n"
    "same without, alternating plain and secure runs, and the time a joining operator\n"
    "needs until a fixture already on the domain reaches it, with and without security.\n"
    "With --link PROFILE (root, network namespaces: scripts/link's harness) the joins are\n"
    "also timed across that shaped link, the holder on the robot's side and the joiner\n"
    "on the operators'. Prints one JSON line per run and join series, then a summary line\n"
    "(secure_ratio, handshake_ms; link_handshake_ms and link_plain_join_ms with --link).";

constexpr const char* kHeld = "Held";

struct Options {
  std::string role;  // empty: the parent; "holder": keeps one fixture on the domain;
                     // "joiner": joins once and writes how long the fixture took to --out
  long edits = 400;
  double rate = 100;
  long rounds = 3;
  long joins = 10;
  std::string link;
  long link_joins = 3;
  int domain = -1;
  bool keep = false;
  std::string out;
};

void AddOptions(CLI::App& app, Options& o) {
  app.add_option("--edits", o.edits, "edits per propagation run (default 400)")
      ->check(CLI::Range(20L, 1000000L))
      ->type_name("N");
  app.add_option("--rate", o.rate, "edits per second (default 100)")
      ->check(CLI::Range(1.0, 10000.0))
      ->type_name("HZ");
  app.add_option("--rounds", o.rounds,
                 "rounds of (plain, secure) propagation runs (default 3; 0: joins only)")
      ->check(CLI::Range(0L, 100L))
      ->type_name("R");
  app.add_option("--joins", o.joins, "joining operators timed per mode (default 10)")
      ->check(CLI::Range(1L, 1000L))
      ->type_name("J");
  core::AddDomainOption(app, &o.domain, /*required=*/false)
      ->description("DDS domain 0..232 (default: $JIG_DOMAIN, else 212)");
  app.add_option_function<std::string>(
         "--link", [&o](const std::string& t) { o.link = link::FindLinkProfile(t).name; },
         "also time the joins across this shaped link (drc-good, drc-bad, ...; needs root)")
      ->type_name("PROFILE");
  app.add_option("--link-joins", o.link_joins, "joins timed per mode across --link (default 3)")
      ->check(CLI::Range(1L, 100L))
      ->type_name("J");
  app.add_flag("--keep", o.keep, "keep the temporary folder (PKI, logs)");
  app.add_option("--role", o.role)->check(CLI::IsMember({"holder", "joiner"}))->group("");
  app.add_option("--out", o.out)->group("");
  app.final_callback([&o] {
    if (o.domain < 0) o.domain = 212;
  });
}

// The holder: one fixture on the domain (the durable state a joiner must get), until
// the parent is done with it (its marker file disappears).
int RunHolder(const Options& o) {
  dds::Participant participant(dds::ParticipantOptions::FromEnv(o.domain, "jig-bench:A"));
  dds::FixtureSession session(participant, core::Author{"A", RandomSession()}, nullptr);
  session.Create("GraspCylinder", kHeld, core::FrameRef::World(), core::Pose::Identity(),
                 {{"radius", "0.05"}, {"length", "0.3"}});
  WriteFileAtomic(o.out, "ready\n");
  while (FileExists(o.out) && !Interrupted()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return 0;
}

// The joiner (across a link): from its participant's creation until the held fixture
// is in its store, in ms, written to --out.
int RunJoiner(const Options& o) {
  const auto start = std::chrono::steady_clock::now();
  dds::Participant participant(dds::ParticipantOptions::FromEnv(o.domain, "jig-bench:B"));
  dds::FixtureSession session(participant, core::Author{"B", RandomSession()}, nullptr);
  if (!session.WaitUntil(
          [](const core::FixtureStore& store) { return store.FindLive(kHeld) != nullptr; },
          std::chrono::seconds(120))) {
    throw std::runtime_error("got no fixture within 120 s");
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  WriteFileAtomic(o.out, std::to_string(ms) + "\n");
  return 0;
}

class Parent {
 public:
  explicit Parent(const Options& o) : o_(o), dir_("jig-bench-security") {
    if (o.keep) dir_.Keep();
  }

  int Run() {
    pki_ = dir_.path() + "/pki";
    const std::string make = std::string(JIG_SOURCE_DIR) + "/scripts/pki " + pki_ +
                             " --operators A:fixturer,B:fixturer,C:fixturer,D:fixturer >" +
                             dir_.path() + "/pki.log 2>&1";
    if (std::system(make.c_str()) != 0) {
      throw std::runtime_error("scripts/pki failed: " + Tail(dir_.path() + "/pki.log"));
    }
    std::cerr << "security: PKI in " << pki_ << ", domain " << o_.domain << "\n";

    std::map<std::string, std::vector<double>> medians, all3;
    for (long round = 1; round <= o_.rounds; ++round) {
      // Alternating which goes first, so both see the same conditions on average.
      const std::vector<bool> order =
          round % 2 ? std::vector<bool>{false, true} : std::vector<bool>{true, false};
      for (const bool secure : order) {
        const nlohmann::json summary = Propagation(secure, round);
        const std::string mode = secure ? "secure" : "plain";
        medians[mode].push_back(summary.at("median_us").get<double>());
        all3[mode].push_back(summary.at("all3_median_us").get<double>());
        const nlohmann::ordered_json line = {{"phase", "propagation"},
                                             {"mode", mode},
                                             {"round", round},
                                             {"samples", summary.at("samples")},
                                             {"median_us", summary.at("median_us")},
                                             {"p99_us", summary.at("p99_us")},
                                             {"all3_median_us", summary.at("all3_median_us")}};
        std::cout << line.dump() << std::endl;
      }
    }
    std::map<std::string, std::vector<double>> joins;
    for (const bool secure : {false, true}) {
      const std::string mode = secure ? "secure" : "plain";
      joins[mode] = Joins(secure);
      const auto& v = joins[mode];
      const nlohmann::ordered_json line = {{"phase", "join"},
                                           {"mode", mode},
                                           {"joins", v.size()},
                                           {"median_ms", RoundTo(Quantile(v, 0.5), 1)},
                                           {"p90_ms", RoundTo(Quantile(v, 0.9), 1)},
                                           {"max_ms", RoundTo(Quantile(v, 1.0), 1)}};
      std::cout << line.dump() << std::endl;
    }
    std::map<std::string, std::vector<double>> link_joins;
    if (!o_.link.empty()) {
      for (const bool secure : {false, true}) {
        const std::string mode = secure ? "secure" : "plain";
        link_joins[mode] = LinkJoins(secure);
        const auto& v = link_joins[mode];
        const nlohmann::ordered_json line = {{"phase", "link_join"},
                                             {"link", o_.link},
                                             {"mode", mode},
                                             {"joins", v.size()},
                                             {"median_ms", RoundTo(Quantile(v, 0.5), 1)},
                                             {"max_ms", RoundTo(Quantile(v, 1.0), 1)}};
        std::cout << line.dump() << std::endl;
      }
    }
    const double plain = Quantile(medians["plain"], 0.5);
    const double secure = Quantile(medians["secure"], 0.5);
    const double ratio = plain > 0 ? secure / plain : 0;
    const double plain_all3 = Quantile(all3["plain"], 0.5);
    const double secure_all3 = Quantile(all3["secure"], 0.5);
    nlohmann::ordered_json summary = {
        {"summary", "security"},
        {"rounds", o_.rounds},
        {"edits_per_run", o_.edits},
        {"rate_hz", o_.rate},
        {"plain_median_us", RoundTo(plain, 1)},
        {"secure_median_us", RoundTo(secure, 1)},
        {"secure_ratio", RoundTo(ratio, 3)},
        {"plain_all3_median_us", RoundTo(plain_all3, 1)},
        {"secure_all3_median_us", RoundTo(secure_all3, 1)},
        {"all3_ratio", RoundTo(plain_all3 > 0 ? secure_all3 / plain_all3 : 0, 3)},
        {"joins", o_.joins},
        {"handshake_ms", RoundTo(Quantile(joins["secure"], 0.5), 1)},
        {"plain_join_ms", RoundTo(Quantile(joins["plain"], 0.5), 1)},
        {"goal_met", ratio > 0 && ratio <= 1.5}};
    if (!o_.link.empty()) {
      summary["link"] = o_.link;
      summary["link_handshake_ms"] = RoundTo(Quantile(link_joins["secure"], 0.5), 1);
      summary["link_plain_join_ms"] = RoundTo(Quantile(link_joins["plain"], 0.5), 1);
    }
    std::cout << summary.dump() << std::endl;
    return 0;
  }

 private:
  std::map<std::string, std::string> Env(bool secure) const {
    return {{"JIG_SECURITY", secure ? pki_ : ""}};
  }

  // One jig-bench-propagation run of its jig phase; its summary line.
  nlohmann::json Propagation(bool secure, long round) {
    const std::string mode = secure ? "secure" : "plain";
    const std::string log = dir_.path() + "/propagation-" + mode + std::to_string(round) + ".log";
    core::SubprocessOptions options;
    options.env = Env(secure);
    options.parent_death_signal = SIGKILL;
    core::Subprocess run({core::ExecutableDir() + "/jig-bench-propagation", "--phases", "jig",
                          "--edits", std::to_string(o_.edits), "--rate",
                          core::FormatFixed(o_.rate, 3), "--domain", std::to_string(o_.domain)},
                         log, options);
    const auto status = run.Wait(std::chrono::seconds(120 + static_cast<long>(o_.edits / o_.rate)));
    if (status != 0) {
      dir_.Keep();
      throw std::runtime_error("the " + mode + " propagation run failed: " + Tail(log));
    }
    // The last JSON line is its summary (the log also holds its progress on stderr).
    std::istringstream in(ReadFile(log));
    std::string line, last;
    while (std::getline(in, line)) {
      if (line.rfind("{\"summary\"", 0) == 0) last = line;
    }
    if (last.empty()) throw std::runtime_error("no summary from " + log);
    return nlohmann::json::parse(last);
  }

  // `joins` operators joining one after another while a holder keeps a fixture on the
  // domain: from the participant's creation until that fixture is in its store, in ms.
  std::vector<double> Joins(bool secure) {
    const std::string mode = secure ? "secure" : "plain";
    const std::string marker = dir_.path() + "/holder-" + mode;
    core::SubprocessOptions options;
    options.env = Env(secure);
    options.parent_death_signal = SIGKILL;
    core::Subprocess holder({core::ExecutableDir() + "/jig-bench-security", "--role", "holder",
                             "--out", marker, "--domain", std::to_string(o_.domain)},
                            dir_.path() + "/holder-" + mode + ".log", options);
    WaitFor([&] { return FileExists(marker); }, std::chrono::seconds(30), "the holder");
    dds::ParticipantOptions participant_options =
        dds::ParticipantOptions::FromEnv(o_.domain, "jig-bench:B");
    participant_options.security_dir = secure ? pki_ : "";
    std::vector<double> ms;
    for (long j = 0; j < o_.joins && !Interrupted(); ++j) {
      const auto start = std::chrono::steady_clock::now();
      dds::Participant participant(participant_options);
      dds::FixtureSession session(participant, core::Author{"B", RandomSession()}, nullptr);
      if (!session.WaitUntil(
              [](const core::FixtureStore& store) { return store.FindLive(kHeld) != nullptr; },
              std::chrono::seconds(30))) {
        throw std::runtime_error("joiner " + std::to_string(j + 1) + " (" + mode +
                                 ") got no fixture within 30 s");
      }
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count());
      std::cerr << "security: " << mode << " join " << j + 1 << ": " << ms.back() << " ms\n";
    }
    std::remove(marker.c_str());
    holder.Wait(std::chrono::seconds(10));
    return ms;
  }

  // The same joins across a shaped link: the holder on the robot's side, each joiner a
  // process of its own on the operators' side (a namespace is a process' property).
  std::vector<double> LinkJoins(bool secure) {
    const std::string mode = secure ? "secure" : "plain";
    const std::string why = link::NamespacesUnavailable();
    if (!why.empty()) throw std::runtime_error("--link needs network namespaces: " + why);
    link::HarnessOptions harness;
    harness.profile = link::FindLinkProfile(o_.link);
    harness.tag = secure ? "bsecs" : "bsecp";
    link::LinkHarness shaped(harness);
    const auto env = [&](link::Side side) {
      auto e = shaped.Environment(side);
      e["JIG_SECURITY"] = secure ? pki_ : "";
      return e;
    };
    const std::string self = core::ExecutableDir() + "/jig-bench-security";
    const std::string marker = dir_.path() + "/link-holder-" + mode;
    core::SubprocessOptions holder_options;
    holder_options.env = env(link::Side::kRobot);
    holder_options.parent_death_signal = SIGKILL;
    core::Subprocess holder(
        shaped.Command(link::Side::kRobot, {self, "--role", "holder", "--out", marker, "--domain",
                                            std::to_string(o_.domain)}),
        dir_.path() + "/link-holder-" + mode + ".log", holder_options);
    WaitFor([&] { return FileExists(marker); }, std::chrono::seconds(60), "the holder");
    std::vector<double> ms;
    for (long j = 0; j < o_.link_joins && !Interrupted(); ++j) {
      const std::string out = dir_.path() + "/link-join-" + mode + std::to_string(j + 1);
      const std::string log = out + ".log";
      core::SubprocessOptions options;
      options.env = env(link::Side::kOperator);
      options.parent_death_signal = SIGKILL;
      core::Subprocess joiner(
          shaped.Command(link::Side::kOperator, {self, "--role", "joiner", "--out", out, "--domain",
                                                 std::to_string(o_.domain)}),
          log, options);
      const auto status = joiner.Wait(std::chrono::seconds(150));
      if (status != 0 || !FileExists(out)) {
        dir_.Keep();
        throw std::runtime_error("joiner " + std::to_string(j + 1) + " (" + mode + ") across " +
                                 o_.link + " failed: " + Tail(log));
      }
      ms.push_back(std::stod(ReadFile(out)));
      std::cerr << "security: " << mode << " join " << j + 1 << " across " << o_.link << ": "
                << ms.back() << " ms\n";
    }
    std::remove(marker.c_str());
    holder.Wait(std::chrono::seconds(10));
    return ms;
  }

  Options o_;
  TempDir dir_;
  std::string pki_;
};

}  // namespace
}  // namespace jig::bench

int main(int argc, char** argv) {
  using namespace jig::bench;
  return RunBenchmark<Options>(
      argc, argv, "jig-bench-security", kDescription, AddOptions,
      [](const Options& o) { return o.role; }, [](const Options& o) { return Parent(o).Run(); },
      [](const Options& o) { return o.role == "joiner" ? RunJoiner(o) : RunHolder(o); });
}
