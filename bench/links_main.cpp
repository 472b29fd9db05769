// scripts/bench links: jig across shaped links (network namespaces, tc, the delay
// line), every process real. Per profile: the link's own round trip, what crosses
// the link with every service and three clients idle, fixture edits made across
// the link (time to reach the robot side, bytes on the wire for each, repairs and
// acknowledgements included), an e-stop over drc-bad, and the valve mission unshaped
// and over drc. Bytes are counted per packet (IP headers included) where the link
// delivers them; the last line is the summary.
#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <jig/link/harness.h>
#include <jig/link/sizing.h>
#include <netinet/in.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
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
    "Runs jig's services on the robot side and three clients on the operator side of a\n"
    "shaped link (jig-link's namespaces; needs root) and measures, per profile: the\n"
    "link's round trip (rtt_ms), bytes per second crossing it with everything idle\n"
    "(idle_bytes_per_s; goal <= 125), bytes on the wire for one fixture edit delivered to\n"
    "the robot side, acknowledgements included (bytes_per_edit; goal <= 300), and the time\n"
    "an edit takes to reach the robot side (edit_s; over acoustic the summary's\n"
    "acoustic_edit_s, median of 5; goal <= 6 s). Over drc-bad, an e-stop right behind a\n"
    "burst of edits: the time from the client to the executor (estop_ms_drc_bad; floor\n"
    "1000, goal <= 1200). Then the valve mission (jig-mission --link) unshaped and over\n"
    "drc: task_s, points, bytes each way, and drc_valve_ratio (drc / local, goal <= 1.2\n"
    "with full points).";

// The link's own round trip (a UDP echo below jig), median of `n`, in ms.
double LinkRoundTripMs(const jig::link::LinkHarness& link, int n) {
  const int server = jig::link::SocketInNamespace(link.ns(Side::kRobot), SOCK_DGRAM);
  const int client = jig::link::SocketInNamespace(link.ns(Side::kOperator), SOCK_DGRAM);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(7399);
  inet_pton(AF_INET, link.address(Side::kRobot).c_str(), &a.sin_addr);
  bind(server, reinterpret_cast<sockaddr*>(&a), sizeof a);
  std::vector<double> rtts;
  for (int i = 0; i < n; ++i) {
    const auto start = Clock::now();
    sendto(client, "p", 1, 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
    pollfd p{server, POLLIN, 0};
    if (poll(&p, 1, 15000) <= 0) continue;
    char b[8];
    sockaddr_in from{};
    socklen_t len = sizeof from;
    recvfrom(server, b, sizeof b, 0, reinterpret_cast<sockaddr*>(&from), &len);
    sendto(server, "p", 1, 0, reinterpret_cast<sockaddr*>(&from), len);
    pollfd q{client, POLLIN, 0};
    if (poll(&q, 1, 15000) <= 0) continue;
    recv(client, b, sizeof b, 0);
    rtts.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  close(server);
  close(client);
  return rtts.empty() ? -1 : jig::bench::Quantile(rtts, 0.5);
}

std::uint64_t Bytes(const jig::link::LinkHarness& link) {
  return link.Delivered(Side::kRobot).bytes + link.Delivered(Side::kOperator).bytes;
}

// How often `needle` occurs in `log`.
std::size_t Count(const std::string& log, const std::string& needle) {
  const std::string text = jig::bench::ReadFile(log);
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// The delay of ana's e-stop as the executor noted it ("estop from ana, 1002.31 ms after
// it was sent"), from a client's JSON log; negative while there is none.
double EstopMs(const std::string& log) {
  std::istringstream lines(jig::bench::ReadFile(log));
  const std::string mark = "estop from ana, ";
  for (std::string text; std::getline(lines, text);) {
    const Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object() || j.value("event", "") != "executor") continue;
    const std::string detail = j.value("detail", "");
    if (detail.rfind(mark, 0) != 0) continue;
    double ms = -1;
    jig::core::ParseNumberToken(
        detail.substr(mark.size(), detail.find(' ', mark.size()) - mark.size()), false, &ms);
    return ms;
  }
  return -1;
}

// A Fast DDS discovery server's profile for `profile`: its announcements and lease as
// jig's participants have them, its datagrams under the link's limit.
std::string DiscoveryServerXml(const std::string& profile_name) {
  const auto s = jig::link::SizeForLink(jig::link::FindLinkProfile(profile_name), Side::kRobot,
                                        jig::link::Role::kOther);
  auto duration = [](const char* tag, double seconds) {
    return fmt::format("<{0}><sec>{1}</sec><nanosec>0</nanosec></{0}>", tag,
                       static_cast<long long>(std::ceil(seconds)));
  };
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
      "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>\n"
      "<transport_descriptors><transport_descriptor><transport_id>udp</transport_id>"
      "<type>UDPv4</type><maxMessageSize>{}</maxMessageSize></transport_descriptor>"
      "</transport_descriptors>\n"
      "<participant profile_name=\"jig.discovery_server\" is_default_profile=\"true\"><rtps>"
      "<userTransports><transport_id>udp</transport_id></userTransports>"
      "<useBuiltinTransports>false</useBuiltinTransports>"
      "<builtin><discovery_config><discoveryProtocol>SERVER</discoveryProtocol>{}{}"
      "</discovery_config></builtin></rtps></participant>\n</profiles></dds>\n",
      s.max_message_size ? s.max_message_size : 1400, duration("leaseDuration", s.lease_s),
      duration("leaseAnnouncement", s.announce_s));
}

Json RunProfile(const std::string& profile_name, const std::string& dir, int edits, double idle_s,
                double settle_s, bool estop, bool server, bool gateway, std::vector<double>* edit_s,
                std::vector<double>* edit_bytes, double* idle_rate, double* estop_ms) {
  const std::string d = "7";
  jig::link::HarnessOptions options;
  options.profile = jig::link::FindLinkProfile(profile_name);
  if (gateway) {
    options.bridge = jig::core::ExecutableDir() + "/jig-bridge";
    options.domain = std::stoi(d);
    options.bridge_log_dir = dir;
  }
  jig::link::LinkHarness link(options);
  if (link.shaper() != jig::link::Shaper::kDelayLine) {
    throw std::runtime_error("bytes are counted by jig's delay line: run with it (got " +
                             jig::link::ShaperName(link.shaper()) + ")");
  }
  const double rtt_ms = LinkRoundTripMs(link, 3);
  const std::string bin = jig::core::ExecutableDir();
  const std::string scene = std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene";
  std::vector<std::unique_ptr<jig::bench::LinkProcess>> procs;
  const std::string server_at = link.address(Side::kRobot) + ":11811";
  auto env = [&](Side side) {
    auto e = link.Environment(side);
    // Fast DDS makes every participant a client of this server (ROS_DISCOVERY_SERVER).
    if (server) e["ROS_DISCOVERY_SERVER"] = server_at;
    return e;
  };
  auto start = [&](Side side, std::vector<std::string> args, const std::string& name) {
    procs.push_back(std::make_unique<jig::bench::LinkProcess>(link, side, args, env(side),
                                                              dir + "/" + name + ".log", SIGTERM));
  };
  if (server) {
    jig::bench::WriteFile(dir + "/server.xml", DiscoveryServerXml(profile_name));
    procs.push_back(std::make_unique<jig::bench::LinkProcess>(
        link, Side::kRobot,
        std::vector<std::string>{"fast-discovery-server", "-i", "0", "-l",
                                 link.address(Side::kRobot), "-p", "11811", "-x",
                                 dir + "/server.xml"},
        link.Environment(Side::kRobot), dir + "/discovery-server.log", SIGINT));
  }
  start(Side::kRobot, {bin + "/jig-world", "--domain", d, "--scene", scene, "--no-watch"}, "world");
  start(Side::kRobot, {bin + "/jig-planner", "--domain", d}, "planner");
  start(Side::kRobot,
        {bin + "/jig-executor", "--domain", d, "--scene", scene, "--link", profile_name},
        "executor");
  start(Side::kRobot, {bin + "/jig-store", "--domain", d, "--db", dir + "/robot.db"},
        "robot-store");
  start(Side::kOperator, {bin + "/jig-store", "--domain", d, "--db", dir + "/operator.db"},
        "operator-store");
  // ben watches at the robot's side; ana edits, cat and dan look on across the link.
  const double window_s = std::max(3.0, 4 * rtt_ms / 1000);
  std::string ben = "fixture create Point BenMark pose=\"0 0 0 0 0 0\"\n";
  std::string ana =
      "wait fixture BenMark timeout=300\nsleep 3\nfixture create Point Probe pose=\"1 0 1 0 0 "
      "0\"\n";
  ana += fmt::format("sleep {}\n", settle_s + idle_s + 1);
  for (int i = 0; i < edits; ++i) {
    ben += fmt::format("wait fixture Probe revision>={} timeout=900\n", i + 2);
    ana += fmt::format("fixture set Probe pose=\"1 0 {} 0 0 0\"\nsleep {}\n", 1 + 0.01 * (i + 1),
                       window_s);
  }
  if (estop) {
    // The e-stop right behind a burst of edits, so that it has to overtake them.
    for (int i = 0; i < 4; ++i) {
      ana += fmt::format("fixture set Probe pose=\"1 0 {} 0 0 0\"\n", 2 + 0.01 * i);
    }
    ana += "estop\nsleep 5\nestop release\n";
  }
  ben += "sleep 3600\n";
  ana += "sleep 3600\n";
  jig::bench::WriteFile(dir + "/ben.jig", ben);
  jig::bench::WriteFile(dir + "/ana.jig", ana);
  jig::bench::WriteFile(dir + "/idle.jig", "sleep 3600\n");
  auto client = [&](Side side, const std::string& name, const std::string& script) {
    start(side,
          {bin + "/jig", "--operator", name, "--domain", d, "--json", "--script",
           dir + "/" + script + ".jig"},
          name);
  };
  client(Side::kRobot, "ben", "ben");
  client(Side::kOperator, "ana", "ana");
  client(Side::kOperator, "cat", "idle");
  client(Side::kOperator, "dan", "idle");
  const std::string alog = dir + "/ana.log", blog = dir + "/ben.log";
  // Samples of the bytes delivered, and the moments each edit was made and arrived.
  std::vector<std::pair<Clock::time_point, std::uint64_t>> samples;
  std::vector<Clock::time_point> made, arrived;
  const auto deadline =
      Clock::now() +
      std::chrono::seconds(static_cast<int>(300 + settle_s + idle_s + edits * (window_s + 60)));
  Clock::time_point up{};
  while (Clock::now() < deadline && arrived.size() < static_cast<std::size_t>(edits)) {
    if (jig::bench::Interrupted()) throw std::runtime_error("interrupted");
    const auto now = Clock::now();
    samples.push_back({now, Bytes(link)});
    if (up == Clock::time_point{} && Count(alog, "\"command\":\"fixture create\"") == 1) {
      up = now;
      std::cerr << "links: " << profile_name << ": everyone is up; idle from " << settle_s
                << " s on\n";
    }
    const std::size_t m = Count(alog, "\"command\":\"fixture set\"");
    while (made.size() < m) made.push_back(now);
    const std::size_t a = Count(blog, "\"command\":\"wait fixture\"");
    while (arrived.size() < a) arrived.push_back(now);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (arrived.size() < static_cast<std::size_t>(edits)) {
    throw std::runtime_error(fmt::format("{}: {} of {} edits arrived (logs in {})", profile_name,
                                         arrived.size(), edits, dir));
  }
  *estop_ms = -1;
  const auto estop_deadline = Clock::now() + std::chrono::seconds(120);
  while (estop && *estop_ms < 0 && Clock::now() < estop_deadline) {
    if (jig::bench::Interrupted()) throw std::runtime_error("interrupted");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    *estop_ms = EstopMs(blog);
  }
  if (estop && *estop_ms < 0) {
    throw std::runtime_error(
        fmt::format("{}: the e-stop did not reach the executor within 120 s "
                    "(logs in {})",
                    profile_name, dir));
  }
  auto bytes_at = [&](Clock::time_point t) {
    std::uint64_t b = samples.front().second;
    for (const auto& [when, value] : samples) {
      if (when > t) break;
      b = value;
    }
    return static_cast<double>(b);
  };
  const auto idle_from =
      up + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(settle_s));
  const auto idle_to = idle_from + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(idle_s));
  *idle_rate = (bytes_at(idle_to) - bytes_at(idle_from)) / idle_s;
  const auto window =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(window_s));
  // Each edit's way to the robot side: written at ana's, applied at ben's (one clock).
  std::istringstream lines(jig::bench::ReadFile(blog));
  for (std::string text; std::getline(lines, text);) {
    const Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.value("event", "") == "updated" && j.value("fixture", "") == "Probe") {
      edit_s->push_back((j["applied_ns"].get<double>() - j["written_ns"].get<double>()) / 1e9);
    }
  }
  for (int i = 0; i < edits; ++i) {
    edit_bytes->push_back(bytes_at(made[i] + window) - bytes_at(made[i]) - *idle_rate * window_s);
  }
  Json line = {{"profile", profile_name},
               {"scenario", "edits"},
               {"task_s", nullptr},
               {"points", nullptr},
               {"rx_bytes", link.Delivered(Side::kRobot).bytes},
               {"tx_bytes", link.Delivered(Side::kOperator).bytes},
               {"rtt_ms", jig::bench::RoundTo(rtt_ms, 1)},
               {"idle_bytes_per_s", jig::bench::RoundTo(*idle_rate, 1)},
               {"edit_s", jig::bench::RoundTo(jig::bench::Quantile(*edit_s, 0.5), 3)},
               {"bytes_per_edit", jig::bench::RoundTo(jig::bench::Quantile(*edit_bytes, 0.5), 0)},
               {"edits", edits},
               {"estop_ms", estop ? Json(jig::bench::RoundTo(*estop_ms, 1)) : Json(nullptr)},
               {"shaper", jig::link::ShaperName(link.shaper())},
               {"discovery", server ? "server" : "simple"},
               {"gateway", gateway}};
  return line;
}

// jig-mission SCENARIO across `profile` (period_s > 0: its alternation), to the end; the
// summary it printed, or a null value.
Json RunMission(const std::string& scenario, const std::string& profile, double period_s,
                const std::string& dir, bool gateway) {
  std::string command =
      fmt::format("'{}/jig-mission' '{}' --json --link '{}' --keep '{}' --gateway {}",
                  jig::core::ExecutableDir(), scenario, profile, dir, gateway ? "on" : "off");
  if (period_s > 0) command += fmt::format(" --link-period {}", period_s);
  if (profile == "local") command += " --domain 231";
  command += fmt::format(" > '{}/mission.out' 2>&1", dir);
  std::filesystem::create_directories(dir);
  std::system(command.c_str());
  Json summary;
  std::istringstream lines(jig::bench::ReadFile(dir + "/mission.out"));
  for (std::string text; std::getline(lines, text);) {
    Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.contains("points")) summary = std::move(j);
  }
  return summary;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> profiles = {"drc-bad", "acoustic"};
  long edits = 5;
  double idle_s = 60, settle_s = 30;
  bool keep = false, full = false, missions = true, server = false;
  std::string gateway = "on";
  double drc_period_s = 10;
  CLI::App app(kDescription, "jig-bench-links");
  app.add_option_function<std::string>(
         "--profiles",
         [&](const std::string& list) {
           profiles = jig::core::Split(list, ',');
           for (const auto& p : profiles) jig::link::FindLinkProfile(p);
         },
         "comma-separated link profiles (default drc-bad,acoustic)")
      ->type_name("LIST");
  app.add_option_function<std::string>(
         "--edits",
         [&](const std::string& t) {
           edits = static_cast<long>(jig::core::ParseNumberIn(t, "--edits", 1, 100));
         },
         "fixture edits per profile (default 5)")
      ->type_name("N");
  app.add_option_function<std::string>(
         "--idle",
         [&](const std::string& t) { idle_s = jig::core::ParseNumberIn(t, "--idle", 5, 3600); },
         "seconds of idle traffic measured (default 60)")
      ->type_name("S");
  app.add_option_function<std::string>(
         "--settle",
         [&](const std::string& t) { settle_s = jig::core::ParseNumberIn(t, "--settle", 0, 3600); },
         "seconds after everyone is up before idle traffic is measured (default 30)")
      ->type_name("S");
  app.add_option_function<std::string>(
         "--discovery",
         [&](const std::string& t) {
           if (t != "simple" && t != "server") {
             throw std::invalid_argument("--discovery must be simple or server (got '" + t + "')");
           }
           server = t == "server";
         },
         "simple (default: every participant announces itself to every other) or server\n"
         "(fast-discovery-server on the robot side, every participant its client)")
      ->type_name("KIND");
  app.add_flag("--keep", keep, "keep the processes' logs (their folder is printed)");
  app.add_flag(
      "--full", full,
      "the valve mission under drc with its 60 s period (default: 10 s, so that a task of\n"
      "about a minute sees both states)");
  app.add_flag("!--no-missions", missions, "skip the valve missions (local and drc)");
  app.add_option_function<std::string>(
         "--gateway",
         [&](const std::string& t) {
           if (t != "on" && t != "off" && t != "both") {
             throw std::invalid_argument("--gateway must be on, off or both (got '" + t + "')");
           }
           gateway = t;
         },
         "one jig-bridge per side crosses the link (on, the default), every process's own\n"
         "participant does (off), or both in turn in one run (off first: the summary's *_off\n"
         "figures)")
      ->type_name("on|off|both");
  if (auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;
  if (const std::string why = jig::link::NamespacesUnavailable(); !why.empty()) {
    std::cerr << "jig-bench-links: " << why << "\n";
    return 1;
  }
  jig::bench::CatchInterrupts();
  try {
    jig::bench::TempDir dir("jig-bench-links");
    if (keep) {
      dir.Keep();
      std::cerr << "links: logs in " << dir.path() << "\n";
    }
    Json summary = {{"type", "summary"}};
    auto figure = [](double v, int digits) -> Json {
      return v < 0 ? Json(nullptr) : Json(jig::bench::RoundTo(v, digits));
    };
    std::vector<bool> ways;
    if (gateway != "on") ways.push_back(false);
    if (gateway != "off") ways.push_back(true);
    for (const bool way : ways) {
      double idle = -1, acoustic_edit = -1, edit_bytes = -1, estop_ms = -1;
      for (const auto& p : profiles) {
        std::vector<double> edit_s, bytes;
        double idle_rate = 0, estop = -1;
        const std::string sub = dir.path() + "/" + p + (way ? "" : "-direct");
        std::filesystem::create_directories(sub);
        std::cerr << "links: " << p << (way ? " (through the bridges)" : " (no bridges)")
                  << ": idle traffic and fixture edits\n";
        Json line = RunProfile(p, sub, static_cast<int>(edits), idle_s, settle_s, p == "drc-bad",
                               server, way, &edit_s, &bytes, &idle_rate, &estop);
        if (p == "drc-bad") estop_ms = estop;
        std::cout << line.dump() << std::endl;
        if (p == "acoustic") {
          acoustic_edit = jig::bench::Quantile(edit_s, 0.5);
          idle = idle_rate;
          edit_bytes = jig::bench::Quantile(bytes, 0.5);
        } else if (idle < 0) {
          idle = idle_rate;
          edit_bytes = jig::bench::Quantile(bytes, 0.5);
        }
      }
      // With both, the run without bridges is the baseline beside the summary's figures.
      const std::string suffix = way || ways.size() == 1 ? "" : "_off";
      summary["bytes_per_edit" + suffix] = figure(edit_bytes, 0);
      summary["idle_bytes_per_s" + suffix] = figure(idle, 1);
      summary["acoustic_edit_s" + suffix] = figure(acoustic_edit, 3);
      summary["estop_ms_drc_bad" + suffix] = figure(estop_ms, 1);
    }
    summary["gateway"] = gateway;
    Json ratio = nullptr, points_full = nullptr;
    if (missions) {
      const double period = full ? 60 : drc_period_s;
      Json runs[2];
      const char* names[2] = {"local", "drc"};
      for (int i = 0; i < 2; ++i) {
        std::cerr << "links: the valve mission over " << names[i] << "\n";
        runs[i] = RunMission("valve", names[i], i == 1 ? period : 0,
                             dir.path() + "/mission-" + names[i], gateway != "off");
        if (!runs[i].is_object()) {
          throw std::runtime_error(std::string("jig-mission valve --link ") + names[i] +
                                   " printed no summary (logs in " + dir.path() + ")");
        }
        const auto& profile = jig::link::FindLinkProfile(names[i]);
        Json line = {{"profile", names[i]},
                     {"scenario", "valve"},
                     {"task_s", runs[i].value("task_s", 0.0)},
                     {"points", runs[i].value("points", 0)},
                     {"max_points", runs[i].value("max_points", 0)},
                     {"rx_bytes", runs[i].contains("rx_bytes") ? runs[i]["rx_bytes"] : Json(0)},
                     {"tx_bytes", runs[i].contains("tx_bytes") ? runs[i]["tx_bytes"] : Json(0)},
                     // The round trip the operators' link statistics measured in the run
                     // (jig/link_stats), else the profile's (its slowest state).
                     {"rtt_ms", runs[i].contains("rtt_ms") && runs[i]["rtt_ms"].is_number()
                                    ? Json(jig::bench::RoundTo(runs[i]["rtt_ms"].get<double>(), 1))
                                    : Json(2e3 * profile.max_delay_s())},
                     {"rtt_measured", runs[i].contains("rtt_ms") && runs[i]["rtt_ms"].is_number()},
                     {"period_s", i == 1 ? Json(period) : Json(nullptr)}};
        std::cout << line.dump() << std::endl;
      }
      const double local_s = runs[0].value("task_s", 0.0);
      if (local_s > 0) ratio = jig::bench::RoundTo(runs[1].value("task_s", 0.0) / local_s, 3);
      points_full = runs[1].value("points", 0) == runs[1].value("max_points", -1) &&
                    !runs[1].value("stopped", true);
      summary["drc_period_s"] = period;
    }
    summary["drc_valve_ratio"] = ratio;
    summary["drc_valve_points_full"] = points_full;
    std::cout << summary.dump() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "jig-bench-links: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
