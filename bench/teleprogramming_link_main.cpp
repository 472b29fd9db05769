// scripts/bench teleprogramming: the bolting task (remove two bolts, insert one, one hole
// 8 mm from where the model has it) across the REAL acoustic link (10 kbit/s, 5 s each
// way, 1 % loss; jig-link's namespaces), every process real: the remote site
// (jig-executor --teleprog) on the robot side and one station (jig playing the bolts
// scenario's playbook) on the operator side, done two ways in the same run:
// teleprogramming and move-and-wait (the operator moves, then waits for the robot's state
// before the next move). Bytes per command are measured on the wire: the datagrams of the
// commands topic as the station's UDP transport counts them (IP and UDP headers included),
// the failure reports' datagrams, and the bytes the acknowledgements add to the actual
// positions the site streams anyway. --modelled runs the simulated-time model instead;
// --discovery compares discovery configurations first. The last line is the summary.
#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/subprocess.h>
#include <jig/dds/teleprog_wire.h>
#include <jig/link/harness.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.h"
#include "link_process.h"

namespace {

using Clock = std::chrono::steady_clock;
using jig::link::Side;
using Json = nlohmann::ordered_json;

constexpr const char* kDescription =
    "Runs the bolting task by teleprogramming and by move-and-wait across the real acoustic\n"
    "link (jig-link's namespaces; needs root): the remote site (jig-executor --teleprog) on\n"
    "the robot side, one station (jig, the bolts scenario's playbook) on the operator side,\n"
    "static discovery.\n"
    "Summary fields: teleprogramming_s, move_and_wait_s (task time of each way, from the\n"
    "start of the hand to the station hearing the last command's end), speedup (their\n"
    "ratio), link_use (the busier direction's bytes, everything the link carried, over its\n"
    "capacity during the teleprogrammed task), bytes_per_command (teleprogrammed: the\n"
    "command datagrams on the wire with IP and UDP headers, resends included, plus the\n"
    "failure reports' datagrams and the bytes acknowledgements added to the actual\n"
    "positions, over the commands), errors_injected, errors_detected, detection_commands\n"
    "(commands the robot ran after the faulty one up to the one that detected it).\n"
    "Each way's line also has its timeline (s on the station's clock): the faulty command\n"
    "made and sent, its failure heard, the search sent and the hole found, the redo's first\n"
    "command sent, the last command made and sent, done; to_failure_s, search_s, redo_s.\n"
    "--runs N: each way N times, alternating; the summary's figures are then the medians\n"
    "(speedup: of move-and-wait's over teleprogramming's) and speedups lists each run's.\n"
    "--modelled: the simulated-time model instead (jig-bench-teleprogramming-model).\n"
    "--discovery MODE...: first, per discovery configuration, match_s, match_bytes and\n"
    "idle_bytes_per_s.";

std::vector<Json> JsonLines(const std::string& log) {
  std::vector<Json> out;
  std::istringstream lines(jig::bench::ReadFile(log));
  for (std::string text; std::getline(lines, text);) {
    Json j = Json::parse(text, nullptr, false);
    if (j.is_object()) out.push_back(std::move(j));
  }
  return out;
}

// The result of `command` in a client's JSON log; null while there is none.
Json Result(const std::string& log, const std::string& command) {
  for (const auto& j : JsonLines(log)) {
    if (j.value("type", "") == "result" && j.value("command", "") == command) return j;
  }
  return nullptr;
}

std::uint64_t Bytes(const jig::link::LinkHarness& link, Side towards) {
  return link.Delivered(towards).bytes;
}

struct Run {
  std::unique_ptr<jig::link::LinkHarness> link;
  std::unique_ptr<jig::bench::LinkProcess> site, station;
};

// The link and the site, ready.
Run StartSite(const std::string& discovery, const std::string& dir, const std::string& bin,
              const std::string& domain) {
  Run run;
  jig::link::HarnessOptions options;
  options.profile = jig::link::FindLinkProfile("acoustic");
  run.link = std::make_unique<jig::link::LinkHarness>(options);
  auto env = run.link->Environment(Side::kRobot);
  env["JIG_DDS_DISCOVERY"] = discovery;
  env["JIG_TELEPROG_OPERATORS"] = "ana";
  run.site = std::make_unique<jig::bench::LinkProcess>(
      *run.link, Side::kRobot,
      std::vector<std::string>{bin + "/jig-executor", "--domain", domain, "--teleprog"}, env,
      dir + "/executor.log", SIGINT);
  jig::bench::WaitFor(
      [&] {
        return jig::bench::ReadFile(dir + "/executor.log").find("jig-executor: ready") !=
               std::string::npos;
      },
      std::chrono::seconds(30), "the remote site (" + dir + "/executor.log)");
  return run;
}

void StartStation(Run& run, const std::string& discovery, const std::string& dir,
                  const std::string& bin, const std::string& domain, const std::string& script) {
  jig::bench::WriteFile(dir + "/ana.jig", script);
  auto env = run.link->Environment(Side::kOperator);
  env["JIG_DDS_DISCOVERY"] = discovery;
  env["JIG_TELEPROG_OPERATORS"] = "ana";
  run.station = std::make_unique<jig::bench::LinkProcess>(
      *run.link, Side::kOperator,
      std::vector<std::string>{bin + "/jig", "--operator", "ana", "--domain", domain, "--json",
                               "--script", dir + "/ana.jig"},
      env, dir + "/ana.log", SIGINT);
}

Json Discovery(const std::string& discovery, const std::string& dir, const std::string& bin,
               const std::string& domain, double settle_s, double idle_s) {
  Run run = StartSite(discovery, dir, bin, domain);
  const std::uint64_t up0 = Bytes(*run.link, Side::kRobot);
  const std::uint64_t down0 = Bytes(*run.link, Side::kOperator);
  const auto started = Clock::now();
  StartStation(run, discovery, dir, bin, domain, "teleprogram connect timeout=300\nsleep 3600\n");
  Json connected = nullptr;
  jig::bench::WaitFor(
      [&] {
        connected = Result(dir + "/ana.log", "teleprogram connect");
        return !connected.is_null() || run.station->Exited();
      },
      std::chrono::seconds(320), "the station to match (" + dir + "/ana.log)",
      std::chrono::milliseconds(100));
  if (!connected.value("ok", false)) {
    throw std::runtime_error("the station did not match the site over " + discovery +
                             " discovery: " + jig::bench::Tail(dir + "/ana.log"));
  }
  const double match_s = std::chrono::duration<double>(Clock::now() - started).count();
  const std::uint64_t match_bytes =
      Bytes(*run.link, Side::kRobot) - up0 + Bytes(*run.link, Side::kOperator) - down0;
  std::this_thread::sleep_for(std::chrono::duration<double>(settle_s));
  const std::uint64_t up1 = Bytes(*run.link, Side::kRobot);
  const std::uint64_t down1 = Bytes(*run.link, Side::kOperator);
  std::this_thread::sleep_for(std::chrono::duration<double>(idle_s));
  const double up = (Bytes(*run.link, Side::kRobot) - up1) / idle_s;
  const double down = (Bytes(*run.link, Side::kOperator) - down1) / idle_s;
  return {{"discovery", discovery},
          {"shaper", jig::link::ShaperName(run.link->shaper())},
          {"match_s", jig::bench::RoundTo(match_s, 2)},
          {"match_bytes", match_bytes},
          {"idle_bytes_per_s", jig::bench::RoundTo(up + down, 1)},
          {"idle_to_robot_bytes_per_s", jig::bench::RoundTo(up, 1)},
          {"idle_to_operator_bytes_per_s", jig::bench::RoundTo(down, 1)},
          {"idle_s", idle_s}};
}

// The station's `at_s` of the first event `name` in a client's JSON log; null if none.
Json EventAt(const std::string& log, const std::string& name) {
  for (const auto& j : JsonLines(log)) {
    if (j.value("type", "") == "event" && j.value("event", "") == name && j.contains("at_s")) {
      return j["at_s"];
    }
  }
  return nullptr;
}

// Where the task's time went, on the station's clock (s since the hand started): the
// faulty command made and sent, its failure heard, the search's taps sent and the hole
// found, the redo's first command sent, the last command made and sent, the task done;
// then the three stretches between (to the failure, the search, the redo to the end).
Json Timeline(const std::string& log, const Json& history) {
  Json t = Json::object();
  if (!history.is_object()) return t;
  const Json& entries = history["commands"];
  auto time = [](const Json& e, const char* key) {
    return e.contains(key) && e[key].is_number() ? e[key].get<double>() : -1.0;
  };
  double first_sent = -1, faulty_made = -1, faulty_sent = -1, search_sent = -1;
  double redo_sent = -1, last_made = -1, last_sent = -1;
  std::uint32_t last_tap = 0;
  for (const auto& e : entries) {
    if (e.value("search", false)) last_tap = std::max(last_tap, e.value("id", 0u));
  }
  for (const auto& e : entries) {
    const double sent = time(e, "sent_s");
    if (sent >= 0 && (first_sent < 0 || sent < first_sent)) first_sent = sent;
    const bool search = e.value("search", false);
    if (search && sent >= 0 && (search_sent < 0 || sent < search_sent)) search_sent = sent;
    if (!search && faulty_made < 0 && e.value("status", "") == "failed" &&
        !e.value("overridden", false)) {
      faulty_made = time(e, "generated_s");
      faulty_sent = sent;
    }
    if (!search && last_tap > 0 && e.value("id", 0u) > last_tap && sent >= 0 &&
        (redo_sent < 0 || sent < redo_sent)) {
      redo_sent = sent;
    }
    if (e.value("status", "") == "executed") {
      last_made = std::max(last_made, time(e, "generated_s"));
      last_sent = std::max(last_sent, sent);
    }
  }
  auto put = [&t](const char* key, double v) {
    t[key] = v >= 0 ? Json(jig::bench::RoundTo(v, 2)) : Json(nullptr);
  };
  const Json failure = EventAt(log, "teleprogram failure");
  const Json found = EventAt(log, "teleprogram found");
  const Json done = EventAt(log, "teleprogram done");
  auto at = [](const Json& j) { return j.is_number() ? j.get<double>() : -1.0; };
  put("first_sent_s", first_sent);
  put("faulty_made_s", faulty_made);
  put("faulty_sent_s", faulty_sent);
  put("failure_heard_s", at(failure));
  put("search_sent_s", search_sent);
  put("found_s", at(found));
  put("redo_sent_s", redo_sent);
  put("last_made_s", last_made);
  put("last_sent_s", last_sent);
  put("done_s", at(done));
  if (at(failure) >= 0 && at(found) >= 0 && at(done) >= 0) {
    put("to_failure_s", at(failure));
    put("search_s", at(found) - at(failure));
    put("redo_s", at(done) - at(found));
  }
  return t;
}

// The playbook of the bolts scenario, waiting for the site first, in `mode`.
std::string Playbook(const std::string& mode) {
  const std::string path = std::string(JIG_CONFIG_DIR) + "/scenarios/bolts/playbook.jig";
  std::istringstream in(jig::bench::ReadFile(path));
  std::string out = "teleprogram connect timeout=300\n";
  bool started = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("teleprogram start", 0) == 0) {
      line += " mode=" + mode;
      started = true;
    } else if (line.rfind("teleprogram wait", 0) == 0) {
      // Move-and-wait takes a round trip per step: the playbook's timeouts are for
      // teleprogramming.
      const auto at = line.find(" timeout=");
      if (at != std::string::npos) line = line.substr(0, at);
      line += " timeout=900";
    }
    out += line + "\n";
  }
  if (!started) throw std::runtime_error(path + ": no 'teleprogram start' line");
  return out;
}

Json Task(const std::string& mode, const std::string& dir, const std::string& bin,
          const std::string& domain) {
  Run run = StartSite("static", dir, bin, domain);
  const std::uint64_t up0 = Bytes(*run.link, Side::kRobot);
  const std::uint64_t down0 = Bytes(*run.link, Side::kOperator);
  StartStation(run, "static", dir, bin, domain, Playbook(mode));
  const auto started = Clock::now();
  long last_said = 0;
  jig::bench::WaitFor(
      [&] {
        const long s =
            static_cast<long>(std::chrono::duration<double>(Clock::now() - started).count());
        if (s / 30 > last_said) {
          last_said = s / 30;
          std::cerr << "teleprogramming: " << mode << " running for " << s << " s\n";
        }
        return run.station->Exited();
      },
      std::chrono::seconds(1500), "the task (" + dir + "/ana.log)", std::chrono::milliseconds(200));
  const Json status = Result(dir + "/ana.log", "teleprogram status");
  const Json history = Result(dir + "/ana.log", "history");
  run.site->Stop();
  if (!status.is_object() || !status.value("done", false)) {
    throw std::runtime_error("the bolting task (" + mode +
                             ") did not end: " + jig::bench::Tail(dir + "/ana.log"));
  }
  const std::string site_log = dir + "/executor.log";
  const double task_s = status.value("elapsed_s", 0.0);
  const double up = Bytes(*run.link, Side::kRobot) - up0;
  const double down = Bytes(*run.link, Side::kOperator) - down0;
  const double capacity = 1e4 / 8 * task_s;
  const std::string truth = [&] {
    const std::string text = jig::bench::ReadFile(site_log);
    const auto at = text.find("jig-executor: truth: ");
    return at == std::string::npos ? std::string()
                                   : text.substr(at + 21, text.find('\n', at) - at - 21);
  }();
  const int commands = status.value("commands", 0);
  const std::uint64_t command_wire = status.value("command_wire_bytes", std::uint64_t{0});
  // The failure reports, the acknowledgements in the site reports and the commands
  // topic's heartbeats and ACKNACKs, were there any (best effort: none).
  const jig::dds::TeleprogSiteWire site_wire =
      jig::dds::ParseTeleprogSiteLog(jig::bench::ReadFile(site_log));
  const double per_command = jig::dds::TeleprogBytesPerCommand(
      command_wire, site_wire, static_cast<std::size_t>(std::max(commands, 0)));
  // Commands the robot ran after the faulty one, up to the one that detected it: the faulty
  // one is the failed one unless that was a verification (then the tool_on before it).
  int detection = 0;
  if (history.is_object()) {
    const Json& entries = history["commands"];
    for (std::size_t i = 0; i < entries.size(); ++i) {
      if (entries[i].value("status", "") != "failed" || entries[i].value("overridden", false)) {
        continue;
      }
      // A search's tap fails when it finds the hole: that is no error caught.
      if (!entries[i].value("verification", false) || entries[i].value("search", false)) continue;
      for (std::size_t j = i; j-- > 0;) {
        if (entries[j].value("type", "") == "tool_on") break;
        const std::string st = entries[j].value("status", "");
        detection += st == "executed" ? 1 : 0;
      }
      detection += 1;
    }
  }
  return {{"mode", mode},
          {"task_s", jig::bench::RoundTo(task_s, 2)},
          {"done", status.value("done", false)},
          {"errors_detected", status.value("errors_detected", 0)},
          {"commands", commands},
          {"sent", status.value("sent", 0)},
          {"resends", status.value("resends", 0)},
          {"batches", status.value("batches", 0)},
          {"payload_bytes", status.value("payload_bytes", 0)},
          {"command_wire_bytes", command_wire},
          {"failure_report_wire_bytes", site_wire.failure_report_wire_bytes},
          {"ack_bytes_in_samples", site_wire.ack_bytes_in_samples},
          {"command_control_wire_bytes", site_wire.command_control_wire_bytes},
          {"control_wire_bytes", status.value("control_wire_bytes", std::uint64_t{0})},
          {"bytes_per_command", jig::bench::RoundTo(per_command, 1)},
          {"detection_commands", detection},
          {"to_robot_bytes", up},
          {"to_operator_bytes", down},
          {"link_use", capacity > 0 ? jig::bench::RoundTo(std::max(up, down) / capacity, 3) : 0},
          {"timeline", Timeline(dir + "/ana.log", history)},
          {"truth", truth}};
}

int Main(int argc, char** argv) {
  // The simulated-time model has its own options: everything after --modelled is its.
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) != "--modelled") continue;
    const std::string model = jig::core::ExecutableDir() + "/jig-bench-teleprogramming-model";
    std::vector<char*> args = {const_cast<char*>(model.c_str())};
    for (int j = i + 1; j < argc; ++j) args.push_back(argv[j]);
    args.push_back(nullptr);
    execv(model.c_str(), args.data());
    std::cerr << "jig-bench-teleprogramming: cannot run " << model << ": " << std::strerror(errno)
              << "\n";
    return 1;
  }
  std::vector<std::string> modes;
  double settle_s = 20, idle_s = 60;
  bool modelled = false;
  bool wait_way = true;
  int domain = 220;
  CLI::App app(kDescription, "jig-bench-teleprogramming");
  app.add_flag("--modelled", modelled,
               "run the simulated-time model instead (its options follow; --modelled --help)");
  app.add_option("--discovery", modes,
                 "first compare these discovery configurations (simple, lean, static)")
      ->type_name("MODE ...")
      ->check(CLI::IsMember({"simple", "lean", "static"}));
  app.add_option("--settle", settle_s,
                 "--discovery: seconds after matching before the idle window (default 20)")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--idle", idle_s, "--discovery: seconds of the idle window (default 60)")
      ->check(CLI::Range(1.0, 3600.0));
  app.add_flag("!--no-move-and-wait", wait_way, "teleprogramming only (no speedup then)");
  int runs = 1;
  app.add_option("--runs", runs, "each way this many times; medians in the summary (default 1)")
      ->check(CLI::Range(1, 20));
  std::string keep;
  app.add_option("--keep", keep,
                 "keep every process's log in DIR (else a folder removed at the end)")
      ->type_name("DIR");
  jig::core::AddDomainOption(app, &domain, false)->description("DDS domain id (default 220)");
  if (auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;
  if (const std::string why = jig::link::NamespacesUnavailable(); !why.empty()) {
    std::cerr << "jig-bench-teleprogramming: the acoustic link needs network namespaces: " << why
              << " (--modelled runs the simulated-time model without them)\n";
    return 1;
  }
  const std::string bin = jig::core::ExecutableDir();
  jig::bench::TempDir temp("jig-bench-teleprogramming");
  if (!keep.empty()) std::filesystem::create_directories(keep);
  const std::string root = keep.empty() ? temp.path() : keep;
  const std::string d = std::to_string(domain);
  Json summary = {{"type", "summary"}, {"link", "acoustic"}, {"measured", "real link"}};
  for (const auto& mode : modes) {
    const std::string sub = root + "/" + mode;
    std::filesystem::create_directories(sub);
    std::cerr << "teleprogramming: " << mode << " discovery\n";
    const Json line = Discovery(mode, sub, bin, d, settle_s, idle_s);
    std::cout << line.dump() << std::endl;
    summary[mode + "_match_s"] = line["match_s"];
    summary[mode + "_idle_bytes_per_s"] = line["idle_bytes_per_s"];
  }
  std::vector<std::string> ways = {"teleprogram"};
  if (wait_way) ways.push_back("move-and-wait");
  std::vector<Json> teles, waits;
  for (int run = 1; run <= runs; ++run) {
    for (const auto& way : ways) {
      const std::string sub = root + "/" + way + (runs > 1 ? "-" + std::to_string(run) : "");
      std::filesystem::create_directories(sub);
      std::cerr << "teleprogramming: the bolting task, " << way
                << (runs > 1 ? " (run " + std::to_string(run) + " of " + std::to_string(runs) + ")"
                             : "")
                << "\n";
      Json line = Task(way, sub, bin, d);
      if (runs > 1) line["run"] = run;
      std::cout << line.dump() << std::endl;
      (way == "teleprogram" ? teles : waits).push_back(line);
    }
  }
  // The median of a field over the runs (the middle one's, or the mean of the middle two).
  const auto median = [](const std::vector<Json>& lines, const char* field) {
    std::vector<double> v;
    for (const auto& l : lines) v.push_back(l[field].get<double>());
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
  };
  const double tp = median(teles, "task_s");
  summary["runs"] = runs;
  summary["teleprogramming_s"] = jig::bench::RoundTo(tp, 2);
  if (!waits.empty()) {
    const double mw = median(waits, "task_s");
    summary["move_and_wait_s"] = jig::bench::RoundTo(mw, 2);
    summary["speedup"] = tp > 0 ? jig::bench::RoundTo(mw / tp, 2) : 0;
    if (runs > 1) {
      Json speedups = Json::array();
      for (int r = 0; r < runs; ++r) {
        const double t = teles[r]["task_s"].get<double>();
        speedups.push_back(
            t > 0 ? jig::bench::RoundTo(waits[r]["task_s"].get<double>() / t, 2) : 0.0);
      }
      summary["speedups"] = speedups;
    }
  }
  summary["link_use"] = jig::bench::RoundTo(median(teles, "link_use"), 3);
  summary["bytes_per_command"] = jig::bench::RoundTo(median(teles, "bytes_per_command"), 1);
  int detected = 0, detection = 0;
  for (const auto& l : teles) {
    detected += l["errors_detected"].get<int>();
    detection = std::max(detection, l["detection_commands"].get<int>());
  }
  summary["errors_injected"] = runs;
  summary["errors_detected"] = detected;
  summary["detection_commands"] = detection;  // the largest of any run
  summary["commands"] = jig::bench::RoundTo(median(teles, "commands"), 1);
  summary["resends"] = jig::bench::RoundTo(median(teles, "resends"), 1);
  std::cout << summary.dump() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return jig::bench::RunMain("jig-bench-teleprogramming", Main, argc, argv);
}
