#include "bolts_mission.h"

#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/subprocess.h>
#include <jig/core/text.h>
#include <jig/core/words.h>
#include <jig/dds/teleprog_wire.h>
#include <jig/link/harness.h>
#include <jig/teleprog/bolts_task.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "processes.h"

namespace jig::mission {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

struct Score {
  std::string title, hole, want;  // want: "empty" or "in"
};

struct BoltsScenario {
  std::string name, description, link = "acoustic", playbook;
  std::string off_hole;
  Eigen::Vector3d off = Eigen::Vector3d::Zero();
  std::vector<Score> scores;
};

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

BoltsScenario LoadBolts(const std::string& dir) {
  BoltsScenario s;
  s.name = fs::path(dir).filename().string();
  const std::string file = dir + "/scenario";
  int n = 0;
  for (const auto& line : Lines(file)) {
    ++n;
    const auto words = core::SplitWords(line);
    if (words.empty()) continue;
    const std::string where = fmt::format("{}:{}: ", file, n);
    const std::string& key = words[0];
    if (key == "teleprog" && words.size() == 2 && words[1] == "bolts") continue;
    if (key == "description" && words.size() == 2) {
      s.description = words[1];
    } else if (key == "link" && words.size() == 2) {
      s.link = link::FindLinkProfile(words[1]).name;
    } else if (key == "playbook" && words.size() == 2) {
      s.playbook = dir + "/" + words[1];
    } else if (key == "model_error" && words.size() == 3) {
      std::istringstream v(words[2]);
      double x = NAN, y = NAN, z = NAN;
      v >> x >> y >> z;
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
        throw std::invalid_argument(where + "model_error needs \"x y z\" in m (got '" + words[2] +
                                    "')");
      }
      s.off_hole = words[1];
      s.off = {x, y, z};
    } else if (key == "score" && words.size() == 4 && (words[3] == "empty" || words[3] == "in")) {
      s.scores.push_back({words[1], words[2], words[3]});
    } else {
      throw std::invalid_argument(where + "unknown or malformed line '" + core::Trim(line) + "'");
    }
  }
  // The site and the station both build the box of teleprog::DefaultBoltsLayout: a file
  // that says otherwise would describe a task nobody runs.
  const teleprog::BoltsLayout layout = teleprog::DefaultBoltsLayout();
  if (s.off_hole != layout.off_hole || (s.off - layout.off).norm() > 1e-9) {
    throw std::invalid_argument(fmt::format(
        "{}: the bolting box's model error is built in ({} off by {} {} {} m); got {} off by "
        "{} {} {} m",
        file, layout.off_hole, layout.off.x(), layout.off.y(), layout.off.z(),
        s.off_hole.empty() ? "none" : s.off_hole, s.off.x(), s.off.y(), s.off.z()));
  }
  if (s.playbook.empty() || !fs::is_regular_file(s.playbook)) {
    throw std::invalid_argument(file + ": no playbook file (got '" + s.playbook + "')");
  }
  if (s.scores.empty()) throw std::invalid_argument(file + ": no score line");
  return s;
}

// The result of `command` in a client's JSON log; null while there is none.
Json Result(const std::string& log, const std::string& command) {
  std::istringstream lines(ReadText(log));
  Json found = nullptr;
  for (std::string text; std::getline(lines, text);) {
    Json j = Json::parse(text, nullptr, false);
    if (j.is_object() && j.value("type", "") == "result" && j.value("command", "") == command) {
      found = std::move(j);
    }
  }
  return found;
}

// What the site's truth line says of `hole`: "empty", "in" (fully in) or "out".
std::string HoleState(const std::string& truth, const std::string& hole) {
  const auto at = truth.find(hole + " ");
  if (at == std::string::npos) return "unknown";
  const std::string rest = truth.substr(at + hole.size() + 1);
  if (rest.rfind("empty", 0) == 0) return "empty";
  if (rest.rfind("bolt in (0.0 mm out)", 0) == 0) return "in";
  return "out";
}

}  // namespace

bool IsTeleprogScenario(const std::string& dir) {
  for (const auto& line : Lines(dir + "/scenario")) {
    const auto words = core::SplitWords(line);
    if (!words.empty()) return words[0] == "teleprog";
  }
  return false;
}

int RunBoltsMission(const std::string& dir, const RunOptions& options) {
  BoltsScenario s;
  try {
    s = LoadBolts(dir);
  } catch (const std::exception& e) {
    std::cerr << "jig-mission: " << e.what() << "\n";
    return 2;
  }
  if (const std::string why = link::NamespacesUnavailable(); !why.empty()) {
    std::cerr << "jig-mission: the " << s.name << " scenario runs the remote site and the "
              << "station across the " << s.link << " link between network namespaces, and " << why
              << "; nothing was run (scripts/bench teleprogramming runs the same task "
              << "over a modelled link without them)\n";
    return 1;
  }
  const std::string bin = core::ExecutableDir();
  char tmpl[] = "/tmp/jig-bolts.XXXXXX";
  const std::string work = options.keep.empty() ? (mkdtemp(tmpl) ? tmpl : "") : options.keep;
  if (work.empty()) throw std::runtime_error("cannot make a temporary directory");
  fs::create_directories(work);
  const std::string domain = std::to_string(options.domain);
  std::cout << "jig-mission: " << s.name << ": " << s.description << "\n";

  link::HarnessOptions link_options;
  link_options.profile = link::FindLinkProfile(s.link);
  link::LinkHarness harness(link_options);
  std::cout << fmt::format("   link {}: {} ({}); logs in {}\n", s.link,
                           link::DescribeState(harness.state()), link::ShaperName(harness.shaper()),
                           work);
  auto env = [&](link::Side side) {
    auto e = harness.Environment(side);
    e["JIG_DDS_DISCOVERY"] = "static";
    e["JIG_TELEPROG_OPERATORS"] = "ana";
    return e;
  };
  std::vector<std::string> site_args = {bin + "/jig-executor", "--domain", domain, "--teleprog"};
  if (options.speed != 1) {
    site_args.insert(site_args.end(), {"--speed", fmt::format("{}", options.speed)});
  }
  Process site("site", harness.Command(link::Side::kRobot, site_args), work + "/executor.log", {},
               env(link::Side::kRobot));
  const auto ready_by = Clock::now() + std::chrono::seconds(30);
  while (ReadText(work + "/executor.log").find("jig-executor: ready") == std::string::npos) {
    if (Clock::now() > ready_by || site.Poll() || StopSignal()) {
      std::cerr << "jig-mission: the remote site did not start: "
                << ReadText(work + "/executor.log");
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::cout << "   remote site (jig-executor --teleprog) ready on the robot side\n"
            << "   ana's station plays " << s.playbook << " on the operator side\n"
            << std::flush;
  const auto up0 = harness.Delivered(link::Side::kRobot).bytes;
  const auto down0 = harness.Delivered(link::Side::kOperator).bytes;
  const std::string log = work + "/ana.log";
  Process ana("ana",
              harness.Command(link::Side::kOperator, {bin + "/jig", "--operator", "ana", "--domain",
                                                      domain, "--json", "--script", s.playbook}),
              log, {}, env(link::Side::kOperator));
  const auto until = Clock::now() + std::chrono::duration<double>(options.timeout_s);
  bool failure_said = false;
  while (!ana.Poll() && Clock::now() < until && !StopSignal()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (!failure_said) {
      const Json waited = Result(log, "teleprogram wait");
      if (waited.is_object()) {
        failure_said = true;
        std::cout << "   " << waited.value("message", waited.value("error", "")) << "\n"
                  << std::flush;
      }
    }
  }
  if (!ana.Poll()) ana.Stop();
  site.Stop();
  if (const int sig = StopSignal()) return 128 + sig;
  const auto up = harness.Delivered(link::Side::kRobot).bytes - up0;
  const auto down = harness.Delivered(link::Side::kOperator).bytes - down0;

  const Json status = Result(log, "teleprogram status");
  const std::string executor = ReadText(work + "/executor.log");
  const auto at = executor.find("jig-executor: truth: ");
  const std::string truth =
      at == std::string::npos ? "" : executor.substr(at + 21, executor.find('\n', at) - at - 21);
  int points = 0;
  for (const auto& score : s.scores) {
    const bool ok = HoleState(truth, score.hole) == score.want;
    points += ok ? 1 : 0;
    std::cout << fmt::format("   {} {}\n", ok ? "[x]" : "[ ]", score.title);
  }
  const double task_s = status.is_object() ? status.value("elapsed_s", 0.0) : 0.0;
  const int commands = status.is_object() ? status.value("commands", 0) : 0;
  const double capacity = link_options.profile.min_rate_bps() / 8 * task_s;
  // What a command costs on the wire with its acknowledgement, as scripts/bench
  // teleprogramming counts it: the station's command datagrams (resends included), the
  // failure reports' datagrams and what the acknowledgements added to the site reports.
  const std::uint64_t command_wire =
      status.is_object() ? status.value("command_wire_bytes", std::uint64_t{0}) : 0;
  const double bytes_per_command =
      dds::TeleprogBytesPerCommand(command_wire, dds::ParseTeleprogSiteLog(executor),
                                   static_cast<std::size_t>(std::max(commands, 0)));
  const double link_use = capacity > 0 ? std::max(up, down) / capacity : 0;
  std::cout << fmt::format(
      "score {}/{}; task {:.1f} s; {} commands; errors injected 1, detected {}; {:.1f} B per "
      "command on the wire, acknowledgement included ({:.0f} B per command of all the link "
      "carried, both ways); link use {:.3f}; truth: {}\n",
      points, s.scores.size(), task_s, commands,
      status.is_object() ? status.value("errors_detected", 0) : 0, bytes_per_command,
      commands > 0 ? double(up + down) / commands : 0.0, link_use,
      truth.empty() ? "(none: see " + work + ")" : truth);
  if (options.json) {
    const Json summary = {
        {"scenario", s.name},
        {"points", points},
        {"max_points", s.scores.size()},
        {"task_s", std::round(task_s * 100) / 100},
        {"errors_detected", status.is_object() ? status.value("errors_detected", 0) : 0},
        {"errors_injected", 1},
        {"commands", commands},
        {"bytes_per_command", std::round(bytes_per_command * 10) / 10},
        {"link_use", std::round(link_use * 1000) / 1000},
        {"link", s.link},
        {"to_robot_bytes", up},
        {"to_operator_bytes", down},
        {"done", status.is_object() && status.value("done", false)}};
    std::cout << summary.dump() << std::endl;
  }
  const bool full = points == static_cast<int>(s.scores.size());
  if (options.keep.empty() && full) {
    std::error_code ec;
    fs::remove_all(work, ec);
  }
  return full ? 0 : 1;
}

}  // namespace jig::mission
