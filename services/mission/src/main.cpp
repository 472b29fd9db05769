// jig-mission: one DRC task end to end. Reads the options and the scenario and
// hands them to the mission's run (mission_runner.h).
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <jig/link/harness.h>
#include <jig/link/profile.h>
#include <jig/mission/setup.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bolts_mission.h"
#include "mission_runner.h"
#include "processes.h"

namespace {

constexpr const char* kDescription =
    "Runs a DRC manipulation task end to end on this machine: jig-world, jig-planner,\n"
    "jig-executor (the simulated robot, with the scenario's model error) and N jig\n"
    "operator clients, each running its roles of the scenario's playbook. Prints who\n"
    "does what, then the score against the simulator's truth, the task time and its\n"
    "breakdown (trajectory execution, teleoperation, driving, planning, comms,\n"
    "fixturing, other). Every process it started is stopped when it ends, also on\n"
    "Ctrl-C.";

constexpr const char* kFooter =
    "Exit status: 0 full points, 1 fewer points or a stop, 2 bad input, 130 / 143\n"
    "interrupted by SIGINT / SIGTERM. Every run is recorded (see --record) unless\n"
    "--no-record is given. The task time is wall-clock time: with --fast\n"
    "the robot's motion takes a twentieth of it, planning does not.";

namespace fs = std::filesystem;

// `given`, refused when it exists; else a new file under recordings/ named by the
// scenario and the time.
std::string RecordingPath(const std::string& given, const std::string& scenario) {
  if (!given.empty()) {
    if (fs::exists(given)) {
      throw std::invalid_argument("--record " + given +
                                  " exists (a recording is never overwritten)");
    }
    return fs::absolute(given).string();
  }
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &utc);
  const fs::path dir = fs::absolute("recordings");
  fs::create_directories(dir);
  const std::string base = scenario + "-" + stamp;
  fs::path path = dir / (base + ".db");
  for (int n = 2; fs::exists(path); ++n) path = dir / (base + "-" + std::to_string(n) + ".db");
  return path.string();
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario = "valve";
  jig::mission::RunOptions options;
  options.domain = -1;
  std::vector<std::pair<std::string, jig::core::Pose>> model_errors;
  bool speed_given = false;
  bool timeout_given = false;
  const auto set_speed = [&](double speed) {
    if (speed_given) throw std::invalid_argument("--fast and --speed: give one of them");
    options.speed = speed;
    speed_given = true;
  };

  CLI::App app(kDescription, "jig-mission");
  app.footer(kFooter);
  app.add_option("SCENARIO", scenario,
                 "valve (default), door (push), door_pull, door_spring, debris, wall, hose,\n"
                 "bolts (teleprogramming across the acoustic link), or a scenario directory");
  app.add_option_function<std::string>(
         "--operators",
         [&](const std::string& v) {
           if (v != "0" && v != "2" && v != "3" && v != "4") {
             throw std::invalid_argument("--operators must be 0, 2, 3 or 4 (got '" + v + "')");
           }
           options.operators = std::stoi(v);
         },
         "2, 3 (default) or 4 scripted operators; 0: people are the operators (the robot\n"
         "side only: it prints the jig command each person joins with, then waits for the\n"
         "task to be done or for Ctrl-C, and prints the score)")
      ->type_name("N");
  app.add_flag_callback(
      "--fast", [&] { set_speed(20); },
      "run the simulation 20x faster than real time (= --speed 20)");
  app.add_option_function<std::string>(
         "--speed",
         [&](const std::string& v) {
           set_speed(jig::core::ParseNumberIn(v, "--speed", 0.1, 1000));
         },
         "simulated seconds per wall second (default 1)")
      ->type_name("X");
  app.add_flag("--json", options.json, "the last line is a JSON summary");
  jig::core::AddDomainOption(app, &options.domain, /*required=*/false)
      ->description("DDS domain id (default: $JIG_DOMAIN, else a random one in 200..229)");
  app.add_option_function<std::string>(
         "--link", [&](const std::string& v) { options.link = jig::link::FindLinkProfile(v).name; },
         "the link between the operators and the robot; a shaped one runs the robot's\n"
         "services and the operators in two network namespaces joined by a link shaped\n"
         "below every process (as jig-link does; needs root), never unshaped:\n" +
             jig::link::DescribeLinkProfiles())
      ->type_name("PROFILE");
  app.add_option_function<std::string>(
         "--link-period",
         [&](const std::string& v) {
           options.link_period_s = jig::core::ParseNumberIn(v, "--link-period", 1, 86400);
         },
         "seconds each state of an alternating link (drc) lasts (default: the profile's, 60)")
      ->type_name("S");
  app.add_option_function<std::string>(
         "--gateway", [&](const std::string& v) { options.gateway = jig::link::ParseGateway(v); },
         "on a shaped link, one jig-bridge per side is its only participant across (on, the\n"
         "default), or every process's own participant crosses it (off)")
      ->type_name("on|off");
  app.add_option_function<std::vector<std::string>>(
         "--model-error",
         [&](const std::vector<std::string>& values) {
           for (const auto& v : values) {
             model_errors.push_back(jig::core::ParseNamedPose("--model-error", v));
           }
         },
         "replaces the scenario's model error of object O (\"x y z r p y\"); repeatable")
      ->type_name("O=P")
      ->allow_extra_args(false);
  app.add_option_function<std::string>(
         "--timeout",
         [&](const std::string& v) {
           options.timeout_s = jig::core::ParseNumberIn(v, "--timeout", 1, 86400);
           timeout_given = true;
         },
         "give up after S wall seconds (default 900; 14400 with --operators 0)")
      ->type_name("S");
  app.add_option_function<std::string>(
         "--time-limit",
         [&](const std::string& v) {
           options.time_limit_s = jig::core::ParseNumberIn(v, "--time-limit", 1, 86400);
         },
         "stop the task after S seconds of task time (simulated) and judge it as it stands "
         "(default 1800: the Trials' 30 minutes)")
      ->type_name("S");
  app.add_option("--keep", options.keep,
                 "keep every process' log in DIR (default: a temporary directory, removed at the "
                 "end unless the task stopped or lost points)")
      ->type_name("DIR");
  app.add_option_function<std::string>(
         "--faults",
         [&](const std::string& v) {
           const auto& kinds = jig::mission::FaultKinds();
           options.faults.clear();
           for (const std::string& kind : jig::core::Split(v, ',')) {
             if (kind == "all") {
               options.faults = kinds;
               continue;
             }
             if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
               throw std::invalid_argument("--faults: no process kind '" + kind + "' (have " +
                                           jig::core::Join(kinds, ", ") + ", all)");
             }
             if (std::find(options.faults.begin(), options.faults.end(), kind) ==
                 options.faults.end()) {
               options.faults.push_back(kind);
             }
           }
         },
         "kill (SIGKILL) each process kind of KINDS once, at a random moment, and start it\n"
         "again: executor, planner, world, store, operator (an extra operator editing), or\n"
         "all; the JSON summary then says what was lost")
      ->type_name("KINDS");
  app.add_option_function<std::string>(
         "--fault-seed",
         [&](const std::string& v) {
           options.fault_seed =
               static_cast<unsigned>(jig::core::ParseNumberIn(v, "--fault-seed", 0, 4294967295.0));
         },
         "the seed the crash moments are drawn with (default 1)")
      ->type_name("N");
  app.add_option_function<std::string>(
         "--fault-window",
         [&](const std::string& v) {
           options.fault_window_s = jig::core::ParseNumberIn(v, "--fault-window", 3, 86400);
         },
         "the crash moments are drawn in [2, S] wall seconds after the operators start\n"
         "(default 8: a valve run at --fast lasts about 10 s)")
      ->type_name("S");
  std::string record;
  bool no_record = false;
  auto* record_option =
      app.add_option("--record", record,
                     "record the run into FILE (default: recordings/SCENARIO-UTCTIME.db in the "
                     "current directory); it is never overwritten")
          ->type_name("FILE");
  app.add_flag("--no-record", no_record, "do not record the run")->excludes(record_option);
  if (const auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;

  // A teleprogramming scenario (bolts) is the remote site and one station across its link.
  const std::string dir = scenario.find('/') == std::string::npos
                              ? std::string(JIG_CONFIG_DIR) + "/scenarios/" + scenario
                              : scenario;
  if (jig::mission::IsTeleprogScenario(dir)) {
    if (options.domain < 0) options.domain = 200 + static_cast<int>(std::random_device{}() % 30);
    jig::mission::CatchStopSignals();
    try {
      return jig::mission::RunBoltsMission(dir, options);
    } catch (const std::exception& e) {
      std::cerr << "jig-mission: " << e.what() << "\n";
      return 1;
    }
  }
  std::optional<jig::mission::MissionSetup> setup;
  try {
    setup = jig::mission::MissionSetup::Load(scenario, JIG_CONFIG_DIR, model_errors);
  } catch (const std::exception& e) {
    std::cerr << "jig-mission: " << e.what() << "\n"
              << "Run 'jig-mission --help' for the options.\n";
    return 2;
  }
  if (options.link_period_s > 0 && !jig::link::FindLinkProfile(options.link).alternating()) {
    std::cerr << "jig-mission: --link-period applies to an alternating link (drc); '"
              << options.link << "' is steady\nRun 'jig-mission --help' for the options.\n";
    return 2;
  }
  if (jig::link::FindLinkProfile(options.link).shaped()) {
    if (const std::string why = jig::link::NamespacesUnavailable(); !why.empty()) {
      std::cerr << "jig-mission: --link " << options.link << " runs the task across a shaped link "
                << "between network namespaces, and " << why
                << " (or use --link local to run it unshaped)\n";
      return 1;
    }
  }
  if (!no_record) {
    try {
      options.recording = RecordingPath(record, setup->scenario.name);
      options.scenario = scenario;
    } catch (const std::exception& e) {
      std::cerr << "jig-mission: " << e.what() << "\n";
      return 2;
    }
  }
  if (options.operators == 0 && !timeout_given) options.timeout_s = 14400;
  if (options.domain < 0) options.domain = 200 + static_cast<int>(std::random_device{}() % 30);
  jig::mission::CatchStopSignals();
  return jig::mission::RunMission(*setup, options);
}
