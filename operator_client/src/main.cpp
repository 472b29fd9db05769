// jig: the operator's terminal client. Wires a fixture session, the planning,
// executor and chat channels and the terminal to the command language.
#include <jig/client/client.h>
#include <jig/client/terminal.h>
#include <jig/core/cli.h>
#include <jig/dds/link_stats_channel.h>
#include <jig/dds/participant.h>
#include <jig/dds/world_map_channel.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>
#include <string>

int main(int argc, char** argv) {
  std::string operator_name, script, robot_path;
  bool json = false, stop_on_error = false;
  int domain = 0;
  CLI::App app{
      "The jig operator client: create, edit and watch the fixtures shared by every\n"
      "operator on a DDS domain.",
      "jig"};
  app.footer(
      "Environment: JIG_DDS_TRANSPORT=udp|shm|builtin (default udp), JIG_DDS_PEERS=ip,ip\n"
      "(unicast discovery peers), JIG_DDS_INTERFACES=all|ip,ip (default: loopback only),\n"
      "JIG_DDS_MAX_MESSAGE=bytes.\n"
      "Type `help` inside the client for its commands.");
  app.add_option_function<std::string>(
         "--operator",
         [&operator_name](const std::string& name) {
           jig::core::CheckName(name);
           operator_name = name;
         },
         "your operator name (letters, digits, _ and -)")
      ->type_name("NAME")
      ->required();
  jig::core::AddDomainOption(app, &domain, false)
      ->description("DDS domain id 0..232 (default: $JIG_DOMAIN, else 0)");
  app.add_option("--script", script,
                 "run the commands in FILE, one a line, then exit; '-' reads standard input. Exit "
                 "status 1 if any command failed.")
      ->type_name("FILE");
  app.add_flag("--stop-on-error", stop_on_error,
               "in a script, stop at the first command that fails");
  app.add_flag("--json", json, "print one JSON object per line for results and events");
  app.add_option("--robot", robot_path,
                 "the robot, for plan previews (default: $JIG_ROBOT, else the built-in "
                 "CHIMP-like robot)")
      ->type_name("URDF");
  if (const auto exit = jig::core::ParseCommandLine(app, argc, argv)) return *exit;

  std::ifstream script_file;
  const bool interactive = script.empty() && isatty(STDIN_FILENO);
  if (!script.empty() && script != "-") {
    script_file.open(script);
    if (!script_file) {
      std::cerr << "jig: cannot open script '" << script << "': " << std::strerror(errno) << "\n";
      return 2;
    }
  }

  const auto started = std::chrono::steady_clock::now();
  try {
    jig::client::Terminal terminal;
    std::random_device rd;
    jig::core::Author author{operator_name, (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
                                                static_cast<std::uint64_t>(getpid())};
    jig::dds::Participant participant(
        jig::dds::ParticipantOptions::FromEnv(domain, "jig:" + operator_name));
    // Measures the link all the time, and publishes it for the other end and the mission.
    jig::dds::LinkStatsChannel link(participant, "jig:" + operator_name);
    jig::client::Printer printer(json, interactive ? terminal.QueueingSink() : nullptr);
    jig::client::Printer* events = &printer;
    jig::dds::FixtureSession session(
        participant, author, [events](const jig::dds::SessionEvent& e) { events->Event(e); });
    jig::client::Client client(session, printer);
    jig::dds::PlanClient plans(participant,
                               [events](const jig::plan::PlanResult& r) { events->PlanEvent(r); });
    const auto model = jig::client::LoadPreviewModel(robot_path, JIG_DEFAULT_ROBOT);
    client.SetPlanning(&plans, model ? &*model : nullptr);
    jig::dds::ExecutorClient executor(
        participant, operator_name,
        [events](const jig::dds::ExecutorEventView& e) { events->ExecutorEvent(e); });
    client.SetExecutor(&executor);
    jig::dds::ChatChannel chat(participant, operator_name, author.session,
                               [events](const jig::dds::ChatLine& l) { events->ChatEvent(l); });
    client.SetChat(&chat);
    // The latest world map, for the scene pictures.
    std::mutex world_mutex;
    std::optional<jig::world::WorldMap> world;
    jig::dds::WorldMapSubscriber world_maps(participant, [&](jig::world::WorldMap map) {
      const std::lock_guard<std::mutex> lock(world_mutex);
      world = std::move(map);
    });
    client.SetWorldMap([&]() {
      const std::lock_guard<std::mutex> lock(world_mutex);
      return world;
    });
    jig::dds::FactChannel facts(participant, operator_name, author.session,
                                [events](const jig::dds::FactSetting& f) { events->FactEvent(f); });
    client.SetFacts(&facts);
    client.SetLinkStats(&link);
    client.SetTeleprog(&participant);
    client.SetInterrupt(&terminal.interrupt());
    int status = 0;
    if (interactive) {
      status = terminal.RunInteractive(client, operator_name + "@" + std::to_string(domain) + "> ");
    } else {
      status =
          terminal.RunScript(client, script_file.is_open() ? script_file : std::cin, stop_on_error);
    }
    client.EndActivity();
    terminal.Linger(started, session, chat);
    facts.Flush(std::chrono::milliseconds(3000));
    return status;
  } catch (const std::exception& e) {
    std::cerr << "jig: " << e.what() << "\n";
    return 3;
  }
}
