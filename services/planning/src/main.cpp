// jig-planner: answers plan requests that name fixtures, with trajectory
// segments tagged with the fixtures they satisfy. It wires the planner core to
// its DDS side (the PlanningServer) and does nothing else.
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <jig/dds/participant.h>
#include <jig/planning/planner.h>

#include <atomic>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "planning_server.h"

namespace {

std::atomic<bool> g_stop{false};

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  std::string robot_path = JIG_DEFAULT_ROBOT;
  std::string start_text;
  jig::core::Pose base;
  double world_wait_s = 5;
  CLI::App app(
      "Answers plan requests that reference fixtures (Plan(to=F.c), Plan(along=F.c, to=G.d))\n"
      "with trajectory segments tagged with the fixtures they satisfy, planning against the\n"
      "voxel world that jig-world publishes.",
      "jig-planner");
  jig::core::AddDomainOption(app, &domain);
  app.add_option("--robot", robot_path, "the robot (default: the built-in CHIMP-like robot)")
      ->type_name("URDF");
  app.add_option("--start", start_text,
                 "the configuration plans start from until the executor publishes the robot's "
                 "state (default: all joints at 0 within limits)")
      ->type_name("\"q1 q2 ...\"");
  app.add_option_function<std::string>(
         "--base", [&](const std::string& t) { base = jig::core::Pose::Parse(t); },
         "the robot base's pose in the world while its state is unknown (default: the origin)")
      ->type_name("POSE");
  app.add_option("--world-wait", world_wait_s,
                 "seconds a request waits for the first world map before it is refused as "
                 "no_world (default: 5)")
      ->check(CLI::Range(0.0, 3600.0))
      ->type_name("S");
  std::string state_path;
  app.add_option("--state", state_path,
                 "keep every answer in FILE and, when it exists, publish its answers again at\n"
                 "start: plans outlive a crash, and no request is answered twice")
      ->type_name("FILE");
  if (auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;

  std::optional<jig::robot::RobotModel> loaded;
  try {
    loaded = jig::robot::RobotModel::FromUrdfFile(robot_path);
  } catch (const std::exception& e) {
    std::cerr << "jig-planner: " << e.what() << "\n";
    return 2;
  }
  jig::core::StopOnSignals(&g_stop);
  try {
    const jig::robot::RobotModel& model = *loaded;
    Eigen::VectorXd home = model.Clamp(Eigen::VectorXd::Zero(model.num_variables()));
    if (!start_text.empty()) {
      std::vector<double> values;
      for (const auto& word : jig::core::SplitWhitespace(start_text)) {
        values.push_back(jig::core::ParseNumber(word, "--start"));
      }
      if (static_cast<int>(values.size()) != model.num_variables()) {
        throw std::invalid_argument("--start needs " + std::to_string(model.num_variables()) +
                                    " numbers (got " + std::to_string(values.size()) + ")");
      }
      home = Eigen::Map<Eigen::VectorXd>(values.data(), model.num_variables());
    }
    jig::planning::Planner planner(model);
    planner.SetBase(base);
    jig::dds::Participant participant(jig::dds::ParticipantOptions::FromEnv(domain, "jig-planner"));
    jig::planning_service::PlanningServerOptions server_options;
    server_options.world_wait =
        std::chrono::milliseconds(static_cast<std::int64_t>(world_wait_s * 1000 + 0.5));
    server_options.state_file = state_path;
    jig::planning_service::PlanningServer server(participant, planner, home, server_options);
    std::cout << "jig-planner: " << model.name() << " (" << model.num_variables()
              << " joints), domain " << domain << std::endl;
    if (server.restored() > 0) {
      std::cout << "jig-planner: " << server.restored() << " answers restored from " << state_path
                << " and published again" << std::endl;
    }
    std::cout << "jig-planner: ready" << std::endl;
    server.Run(g_stop);
  } catch (const std::exception& e) {
    std::cerr << "jig-planner: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
