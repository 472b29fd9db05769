// jig-executor: the robot executor over DDS. It wires the execution core (the
// queue of tagged segments, its validation, the controllers and the simulated
// robot) to its DDS side, the ExecutorServer.
#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <jig/link/profile.h>
#include <jig/dds/participant.h>
#include <jig/execution/executor.h>
#include <jig/execution/pacer.h>
#include <jig/execution/simulator.h>
#include <jig/robot_executor/executor_server.h>
#include <jig/world/scene.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace {

std::atomic<bool> g_stop{false};

// (0, 10000]: a rate or a speed.
double ParsePositive(const std::string& option, const std::string& text) {
  double v = 0;
  if (!jig::core::ParseNumberToken(text, false, &v) || !std::isfinite(v) || v <= 0 || v > 10000) {
    throw std::invalid_argument(option + " must be a number in (0, 10000] (got '" + text + "')");
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  std::string scene_path, robot_path = JIG_DEFAULT_ROBOT, link = "local";
  double speed = 1.0, state_rate = 0;
  jig::core::Pose base;
  std::vector<std::pair<std::string, jig::core::Pose>> model_errors;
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
         "--speed", [&](const std::string& t) { speed = ParsePositive("--speed", t); },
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
  std::string links;
  for (const auto& p : jig::link::LinkProfiles()) {
    links += fmt::format("{}{} ({} Hz)", links.empty() ? "" : ", ", p.name, p.robot_state_hz);
  }
  app.add_option_function<std::string>(
         "--link", [&](const std::string& t) { link = jig::link::FindLinkProfile(t).name; },
         "the link to the operators, which sets the robot state rate so it takes about 12% of\n"
         "the link: " +
             links + "; default local")
      ->type_name("PROFILE");
  app.add_option_function<std::string>(
         "--state-rate",
         [&](const std::string& t) { state_rate = ParsePositive("--state-rate", t); },
         "robot state publications per simulated second (overrides --link)")
      ->type_name("HZ");
  if (auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;
  if (domain < 0 || scene_path.empty()) {
    std::cerr << "jig-executor: " << (domain < 0 ? "--domain N" : "--scene FILE")
              << " is required\n"
              << "Run 'jig-executor --help' for the options.\n";
    return 2;
  }
  if (state_rate == 0) state_rate = jig::link::FindLinkProfile(link).robot_state_hz;

  std::optional<jig::robot::RobotModel> model;
  std::optional<jig::world::Scene> scene;
  try {
    model = jig::robot::RobotModel::FromUrdfFile(robot_path);
    scene = jig::world::Scene::FromFile(scene_path);
  } catch (const std::exception& e) {
    std::cerr << "jig-executor: " << e.what() << "\n";
    return 2;
  }
  jig::core::StopOnSignals(&g_stop);
  try {
    auto sim = std::make_unique<jig::execution::SimulatedRobot>(*model);
    sim->LoadScene(*scene);
    for (const auto& [object, delta] : model_errors) {
      if (!sim->FindObject(object)) {
        std::cerr << "jig-executor: --model-error: the scene has no task object '" << object
                  << "'\n";
        return 2;
      }
      sim->SetModelError(object, delta);
    }
    sim->SetBase(base);
    const jig::execution::SimulatedRobot& simulator = *sim;  // owned by the executor
    jig::execution::Executor executor(*model, std::move(sim));

    jig::dds::Participant participant(
        jig::dds::ParticipantOptions::FromEnv(domain, "jig-executor"));
    jig::robot_executor::ExecutorServer server(participant, executor, simulator, *model,
                                               {state_rate, speed});
    // Real time needs a real-time thread where the system grants one.
    const bool realtime = speed <= 1.0 && jig::execution::TryRealTimePriority();
    std::cout << "jig-executor: " << model->name() << " in " << scene_path << ", speed x" << speed
              << ", domain " << domain << ", state at " << state_rate << " Hz (" << link << ")"
              << (realtime ? ", real-time priority" : "") << std::endl;
    std::cout << "jig-executor: ready" << std::endl;
    const long ticks = server.Run(g_stop);
    std::cout << "jig-executor: stopped after " << ticks << " ticks" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "jig-executor: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
