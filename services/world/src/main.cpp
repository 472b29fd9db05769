// jig-world: publishes the voxel world (an OctoMap) built from a scene file on
// the durable world-map topic, so planners that start later still get it, and
// publishes again only when the scene file changes.
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <jig/dds/participant.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>

#include "world_server.h"

int main(int argc, char** argv) {
  int domain = -1;
  jig::world_service::WorldServerOptions options;
  CLI::App app(
      "Builds the voxel world (OctoMap) of a scene file and publishes it on the durable\n"
      "topic jig/world_map of DDS domain N: planners that start later still receive it.\n"
      "Publishes again when the scene file changes (checked every second).",
      "jig-world");
  jig::core::AddDomainOption(app, &domain);
  app.add_option("--scene", options.scene_path, "the scene file (see config/scenes/)")
      ->type_name("FILE")
      ->required();
  app.add_option_function<std::string>(
         "--resolution",
         [&](const std::string& text) {
           if (!jig::core::ParseNumberToken(text, false, &options.resolution) ||
               !std::isfinite(options.resolution) || options.resolution < 0.001) {
             throw std::invalid_argument("--resolution must be a number of metres >= 0.001 (got '" +
                                         text + "')");
           }
         },
         "voxel edge in metres (default: the scene's `resolution`, else 0.02)")
      ->type_name("M");
  app.add_option("--name", options.name,
                 "the map's key on the topic (default: the file name without .scene)")
      ->type_name("NAME");
  bool no_watch = false;
  app.add_flag("--no-watch", no_watch, "publish once, never re-read the file");
  if (auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;
  options.watch = !no_watch;

  // A bad scene is the operator's mistake, like a bad option: said before any DDS.
  std::optional<jig::world_service::WorldServer> server;
  try {
    server.emplace(options);
  } catch (const std::exception& e) {
    std::cerr << "jig-world: " << e.what() << "\n";
    return 2;
  }
  static std::atomic<bool> stop{false};
  jig::core::StopOnSignals(&stop);
  try {
    jig::dds::Participant participant(jig::dds::ParticipantOptions::FromEnv(domain, "jig-world"));
    server->Run(participant, stop);
  } catch (const std::exception& e) {
    std::cerr << "jig-world: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
