// jig-executor: the robot executor over DDS. It wires the execution core (the
// queue of tagged segments, its validation, the controllers and the simulated
// robot) to its DDS side, the ExecutorServer.
#include <jig/core/cli.h>
#include <jig/dds/link_stats_channel.h>
#include <jig/dds/link_transport.h>
#include <jig/dds/participant.h>
#include <jig/execution/pacer.h>
#include <jig/link/profile.h>
#include <jig/robot_executor/executor_server.h>
#include <jig/robot_executor/executor_state.h>
#include <jig/robot_executor/simulated_executor.h>
#include <jig/robot_executor/teleprog_server.h>
#include <jig/world/scene.h>

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  namespace rx = jig::robot_executor;
  int domain = -1;
  std::string scene_path, robot_path = JIG_DEFAULT_ROBOT, link = "local", state_path;
  double speed = 1.0, state_rate = 0, loop_report = 0;
  bool teleprog = false;
  jig::core::Pose base;
  std::vector<rx::ModelError> model_errors;
  CLI::App app(
      "Runs the robot: a queue of trajectory segments from plans, each validated against\n"
      "the current fixtures right before it runs, executed with the controller it needs,\n"
      "on the built-in simulated robot (1 kHz).",
      "jig-executor");
  jig::core::AddDomainOption(app, &domain, false);
  app.add_option("--scene", scene_path, "the scene whose task objects the simulator models")
      ->type_name("FILE");
  app.add_option("--robot", robot_path, "the robot (default: the built-in CHIMP-like robot)")
      ->type_name("URDF");
  app.add_option_function<std::string>(
         "--speed", [&](const std::string& t) { speed = rx::ParseRate("--speed", t); },
         "simulated seconds per wall second (default 1: real time)")
      ->type_name("X");
  app.add_option_function<std::string>(
         "--base", [&](const std::string& t) { base = jig::core::Pose::Parse(t); },
         "the base's start pose \"x y z roll pitch yaw\" (default origin)")
      ->type_name("POSE");
  app.add_option_function<std::vector<std::string>>(
         "--model-error",
         [&](const std::vector<std::string>& all) {
           for (const auto& t : all)
             model_errors.push_back(jig::core::ParseNamedPose("--model-error", t));
         },
         "the true pose of scene object O is its nominal pose times P (\"x y z roll pitch yaw\"\n"
         "in the object's frame); repeatable")
      ->type_name("O=P");
  app.add_option_function<std::string>(
         "--link", [&](const std::string& t) { link = jig::link::FindLinkProfile(t).name; },
         "the link to the operators, which sets the robot state rate so it takes about 12% of\n"
         "the link: " +
             rx::LinkRatesText() + "; default local")
      ->type_name("PROFILE");
  app.add_option_function<std::string>(
         "--state-rate",
         [&](const std::string& t) { state_rate = rx::ParseRate("--state-rate", t); },
         "robot state publications per simulated second (overrides --link)")
      ->type_name("HZ");
  app.add_option("--state", state_path,
                 "keep the executor's state in FILE (the segments that ran, the simulated robot\n"
                 "and task objects), and start from it when it exists: after a crash the robot\n"
                 "stands at rest where it stopped and no segment that ran runs again")
      ->type_name("FILE");
  app.add_option("--loop-report", loop_report,
                 "print the 1 kHz loop's figures (ticks, rate, ticks past their deadline) every\n"
                 "S wall seconds; they are printed once at the end in any case")
      ->check(CLI::Range(0.1, 86400.0))
      ->type_name("S");
  app.add_flag("--teleprog", teleprog,
               "be the remote site of teleprogramming instead: the station's symbolic commands\n"
               "run on the simulated subsea bolting box (config/scenarios/bolts; one hole 8 mm\n"
               "from where the model has it), with only the teleprogramming topics; no --scene");
  if (auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;
  static std::atomic<bool> stop{false};
  if (teleprog) {
    if (domain < 0) {
      std::cerr << "jig-executor: --domain N is required\n"
                << "Run 'jig-executor --help' for the options.\n";
      return 2;
    }
    jig::core::StopOnSignals(&stop);
    try {
      jig::dds::Participant participant(
          jig::dds::ParticipantOptions::FromEnv(domain, "jig-executor"));
      rx::TeleprogServerOptions options;
      options.speed = speed;
      options.sample_period_s = rx::TeleprogSamplePeriod(participant.sizing());
      options.log = &std::cout;
      rx::TeleprogServer server(participant, jig::teleprog::DefaultBoltsLayout(), options);
      std::cout << "jig-executor: teleprogramming site (subsea bolting box), speed x" << speed
                << ", domain " << domain << ", actual positions every " << options.sample_period_s
                << " s (" << (participant.link() ? participant.link()->name : link) << "), "
                << jig::dds::DiscoveryName(participant.discovery()) << " discovery" << std::endl;
      std::cout << "jig-executor: ready" << std::endl;
      const long ticks = server.Run(stop);
      std::cout << "jig-executor: " << server.delivered() << " commands delivered, "
                << server.duplicates() << " of them again, " << server.executor().started()
                << " run" << std::endl;
      std::cout << "jig-executor: " << server.AckText() << std::endl;
      if (const jig::dds::LinkCounters* counters = participant.link_counters()) {
        // The wire bytes of each teleprogramming topic (whole datagrams, IP and UDP included).
        std::cout << "jig-executor: wire bytes:";
        for (const auto& [topic, bytes] : counters->PerTopic()) {
          std::cout << " " << topic << " tx " << bytes.wire_tx << " rx " << bytes.wire_rx << ";";
        }
        std::cout << std::endl;
      }
      std::cout << "jig-executor: truth: " << server.TruthText() << std::endl;
      std::cout << "jig-executor: stopped after " << ticks << " ticks" << std::endl;
    } catch (const std::exception& e) {
      std::cerr << "jig-executor: " << e.what() << "\n";
      return 3;
    }
    return 0;
  }
  if (domain < 0 || scene_path.empty()) {
    std::cerr << "jig-executor: " << (domain < 0 ? "--domain N" : "--scene FILE")
              << " is required\n"
              << "Run 'jig-executor --help' for the options.\n";
    return 2;
  }
  // Behind a side's jig-bridge the robot side's own readers (the planner) get every state;
  // the bridge decimates it to the link's rate.
  const char* gateway_env = std::getenv("JIG_LINK_GATEWAY");
  const bool gateway = gateway_env && std::string(gateway_env) == "1";
  if (state_rate == 0) {
    state_rate = jig::link::FindLinkProfile(gateway ? "local" : link).robot_state_hz;
  }

  // A bad robot, scene or model error is the operator's mistake: said before any DDS.
  std::optional<jig::robot::RobotModel> model;
  std::optional<rx::SimulatedExecutor> robot;
  std::optional<rx::SavedExecutorState> saved;
  try {
    model = jig::robot::RobotModel::FromUrdfFile(robot_path);
    if (!state_path.empty()) saved = rx::LoadExecutorState(state_path);
    try {
      robot.emplace(*model, jig::world::Scene::FromFile(scene_path), base, model_errors,
                    saved ? saved->simulator : "");
    } catch (const std::invalid_argument& e) {
      if (!saved) throw;
      throw std::invalid_argument(state_path + ": " + e.what());
    }
  } catch (const std::exception& e) {
    std::cerr << "jig-executor: " << e.what() << "\n";
    return 2;
  }
  jig::core::StopOnSignals(&stop);
  try {
    jig::dds::Participant participant(
        jig::dds::ParticipantOptions::FromEnv(domain, "jig-executor"));
    rx::ExecutorServerOptions server_options;
    server_options.state_rate_hz = state_rate;
    server_options.speed = speed;
    server_options.status_period_s = participant.sizing().status_period_s;
    server_options.idle_repeat_s = participant.sizing().idle_repeat_s;
    server_options.state_file = state_path;
    server_options.loop_report_s = loop_report;
    // The robot's end of the link statistics: it measures and publishes the link too.
    jig::dds::LinkStatsChannel link_stats(participant, "jig-executor");
    rx::ExecutorServer server(participant, robot->executor(), robot->simulator(), *model,
                              server_options);
    if (saved) {
      server.Restore(*saved);
      std::cout << "jig-executor: restored from " << state_path
                << ": t=" << robot->executor().robot_state().time << " s, " << saved->started.size()
                << " segments ran before"
                << (saved->active.empty() ? "" : " (" + saved->active + " cut short)")
                << "; the robot is at rest where it stopped" << std::endl;
    }
    // Real time needs a real-time thread where the system grants one.
    const bool realtime = speed <= 1.0 && jig::execution::TryRealTimePriority();
    std::cout << "jig-executor: " << model->name() << " in " << scene_path << ", speed x" << speed
              << ", domain " << domain << ", state at " << state_rate << " Hz (" << link
              << (gateway ? ", decimated across the link by jig-bridge" : "") << ")"
              << (realtime ? ", real-time priority" : "") << std::endl;
    std::cout << "jig-executor: ready" << std::endl;
    const long ticks = server.Run(stop);
    std::cout << "jig-executor: " << server.loop_figures().Text() << std::endl;
    const jig::link::LinkFigures f = link_stats.figures();
    std::cout << "jig-executor: link: round trip " << jig::link::DurationText(f.rtt_s) << ", "
              << f.rx_bytes << " B received, " << f.tx_bytes << " B sent" << std::endl;
    std::cout << "jig-executor: stopped after " << ticks << " ticks" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "jig-executor: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
