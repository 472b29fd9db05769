// scripts/bench teleprog-link: teleprogramming's minimal process set across the
// acoustic link (10 kbit/s, 5 s each way, 1 % loss), every process real: the remote
// site (jig-executor --teleprog) on the robot side and one station (jig) on the
// operator side. Per discovery configuration: how long the station takes to match the
// site and the bytes that took, then the bytes per second crossing the link idle; then
// the bolting task with the cheapest one: task time, the insertion error detected and
// recovered, bytes per command on the wire. Bytes are IP packets as the link's delay
// line delivers them; the last line is the summary.
#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/subprocess.h>
#include <jig/link/harness.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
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
    "Runs the remote site of teleprogramming (jig-executor --teleprog) on the robot side\n"
    "and one station (jig) on the operator side of the acoustic link (jig-link's\n"
    "namespaces; needs root) and measures, per discovery configuration (simple, lean,\n"
    "static: JIG_DDS_DISCOVERY): match_s (the station's participant to both directions\n"
    "matched), match_bytes (both directions until then), idle_bytes_per_s (both\n"
    "directions, after settling). Then the bolting task with the cheapest: task_s,\n"
    "errors_detected, commands, bytes_per_command (the command datagrams captured by the\n"
    "link, over the commands sent) and link_use (the busier direction over its capacity).";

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

Json Task(const std::string& discovery, const std::string& dir, const std::string& bin,
          const std::string& domain) {
  Run run = StartSite(discovery, dir, bin, domain);
  StartStation(run, discovery, dir, bin, domain,
               "teleprogram connect timeout=300\n"
               "teleprogram start\n"
               "teleprogram wait failure timeout=120\n"
               "rewind\n"
               "teleprogram move Hole3 0.008 0 0\n"
               "resume\n"
               "teleprogram wait done timeout=300\n"
               "teleprogram status\n");
  const std::uint64_t up0 = Bytes(*run.link, Side::kRobot);
  const std::uint64_t down0 = Bytes(*run.link, Side::kOperator);
  jig::bench::WaitFor([&] { return run.station->Exited(); }, std::chrono::seconds(800),
                      "the task (" + dir + "/ana.log)", std::chrono::milliseconds(200));
  const Json status = Result(dir + "/ana.log", "teleprogram status");
  run.site->Stop();
  if (!status.is_object()) {
    throw std::runtime_error("the bolting task did not end: " + jig::bench::Tail(dir + "/ana.log"));
  }
  const double task_s = status.value("elapsed_s", 0.0);
  const double up = Bytes(*run.link, Side::kRobot) - up0;
  const double down = Bytes(*run.link, Side::kOperator) - down0;
  const double capacity = 1e4 / 8 * task_s;
  const std::string truth = [&] {
    const std::string text = jig::bench::ReadFile(dir + "/executor.log");
    const auto at = text.find("jig-executor: truth: ");
    return at == std::string::npos ? std::string()
                                   : text.substr(at + 21, text.find('\n', at) - at - 21);
  }();
  return {{"discovery", discovery},
          {"task_s", jig::bench::RoundTo(task_s, 2)},
          {"done", status.value("done", false)},
          {"errors_detected", status.value("errors_detected", 0)},
          {"commands", status.value("commands", 0)},
          {"sent", status.value("sent", 0)},
          {"payload_bytes", status.value("payload_bytes", 0)},
          {"to_robot_bytes", up},
          {"to_operator_bytes", down},
          {"link_use", capacity > 0 ? jig::bench::RoundTo(std::max(up, down) / capacity, 3) : 0},
          {"truth", truth}};
}

int Main(int argc, char** argv) {
  std::vector<std::string> modes = {"simple", "lean", "static"};
  double settle_s = 20, idle_s = 60;
  bool task = true;
  int domain = 219;
  CLI::App app(kDescription, "jig-bench-teleprog-link");
  app.add_option("--discovery", modes, "the configurations to compare (default all three)")
      ->type_name("MODE ...")
      ->check(CLI::IsMember({"simple", "lean", "static"}));
  app.add_option("--settle", settle_s, "seconds after matching before the idle window (default 20)")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--idle", idle_s, "seconds of the idle window (default 60)")
      ->check(CLI::Range(1.0, 3600.0));
  app.add_flag("!--no-task", task, "skip the bolting task");
  jig::core::AddDomainOption(app, &domain, false)->description("DDS domain id (default 219)");
  if (auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;
  if (const std::string why = jig::link::NamespacesUnavailable(); !why.empty()) {
    std::cerr << "jig-bench-teleprog-link: the acoustic link needs network namespaces: " << why
              << "\n";
    return 1;
  }
  const std::string bin = jig::core::ExecutableDir();
  jig::bench::TempDir dir("jig-bench-teleprog-link");
  const std::string d = std::to_string(domain);
  Json summary = {{"type", "summary"}};
  std::string cheapest;
  double cheapest_rate = -1;
  for (const auto& mode : modes) {
    const std::string sub = dir.path() + "/" + mode;
    std::filesystem::create_directories(sub);
    std::cerr << "teleprog-link: " << mode << " discovery\n";
    const Json line = Discovery(mode, sub, bin, d, settle_s, idle_s);
    std::cout << line.dump() << std::endl;
    summary[mode + "_match_s"] = line["match_s"];
    summary[mode + "_idle_bytes_per_s"] = line["idle_bytes_per_s"];
    const double rate = line["idle_bytes_per_s"].get<double>();
    if (cheapest_rate < 0 || rate < cheapest_rate) {
      cheapest_rate = rate;
      cheapest = mode;
    }
  }
  summary["cheapest"] = cheapest;
  if (task) {
    const std::string sub = dir.path() + "/task";
    std::filesystem::create_directories(sub);
    std::cerr << "teleprog-link: the bolting task over " << cheapest << " discovery\n";
    Json line = Task(cheapest, sub, bin, d);
    std::cout << line.dump() << std::endl;
    for (const char* key : {"task_s", "errors_detected", "commands", "link_use"}) {
      summary[key] = line[key];
    }
  }
  std::cout << summary.dump() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return jig::bench::RunMain("jig-bench-teleprog-link", Main, argc, argv);
}
