// jig-world: publishes the voxel world (an OctoMap) built from a scene file on
// the durable world-map topic, so planners that start later still get it, and
// publishes again only when the scene file changes.
#include <jig/core/cli.h>
#include <jig/core/clock.h>
#include <jig/core/text.h>
#include <jig/dds/participant.h>
#include <jig/dds/world_map_channel.h>
#include <jig/world/scene.h>
#include <jig/world/world_map.h>
#include <octomap/octomap.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

namespace {

std::atomic<bool> g_stop{false};

std::optional<std::filesystem::file_time_type> ModifiedTime(const std::string& path) {
  std::error_code ec;
  const auto t = std::filesystem::last_write_time(path, ec);
  if (ec) return std::nullopt;
  return t;
}

// Reads and voxelises the scene; prints what it built.
jig::world::WorldMap Build(const std::string& path, const std::string& name, double resolution) {
  const jig::world::Scene scene = jig::world::Scene::FromFile(path);
  const auto tree = jig::world::BuildOctree(scene, resolution);
  jig::world::WorldMap map;
  map.scene = name;
  map.resolution = tree->getResolution();
  map.octree = jig::world::EncodeOctree(*tree);
  map.stamp_ns = jig::core::WallClockNs();
  std::cout << "jig-world: " << path << ": " << jig::world::CountOccupiedVoxels(*tree)
            << " occupied voxels at " << map.resolution << " m, " << map.octree.size() << " bytes"
            << std::endl;
  return map;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  std::string scene_path;
  std::string name;
  double resolution = 0;
  bool watch = true;
  CLI::App app(
      "Builds the voxel world (OctoMap) of a scene file and publishes it on the durable\n"
      "topic jig/world_map of DDS domain N: planners that start later still receive it.\n"
      "Publishes again when the scene file changes (checked every second).",
      "jig-world");
  jig::core::AddDomainOption(app, &domain);
  app.add_option("--scene", scene_path, "the scene file (see config/scenes/)")
      ->type_name("FILE")
      ->required();
  app.add_option_function<std::string>(
         "--resolution",
         [&](const std::string& text) {
           if (!jig::core::ParseNumberToken(text, false, &resolution) ||
               !std::isfinite(resolution) || resolution < 0.001) {
             throw std::invalid_argument("--resolution must be a number of metres >= 0.001 (got '" +
                                         text + "')");
           }
         },
         "voxel edge in metres (default: the scene's `resolution`, else 0.02)")
      ->type_name("M");
  app.add_option("--name", name,
                 "the map's key on the topic (default: the file name without .scene)")
      ->type_name("NAME");
  bool no_watch = false;
  app.add_flag("--no-watch", no_watch, "publish once, never re-read the file");
  if (auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;
  watch = !no_watch;
  if (name.empty()) name = std::filesystem::path(scene_path).stem().string();

  // A bad scene is the operator's mistake, like a bad option: say so before any DDS.
  jig::world::WorldMap map;
  auto modified = ModifiedTime(scene_path);
  try {
    map = Build(scene_path, name, resolution);
  } catch (const std::exception& e) {
    std::cerr << "jig-world: " << e.what() << "\n";
    return 2;
  }
  map.revision = 1;

  jig::core::StopOnSignals(&g_stop);

  try {
    jig::dds::Participant participant(jig::dds::ParticipantOptions::FromEnv(domain, "jig-world"));
    jig::dds::WorldMapPublisher publisher(participant);
    // A refused write is said; the last good map stays on the topic.
    const auto publish = [&publisher](const jig::world::WorldMap& m) {
      try {
        publisher.Publish(m);
      } catch (const std::exception& e) {
        std::cerr << "jig-world: " << e.what() << "\n";
      }
    };
    publish(map);
    std::cout << "jig-world: ready" << std::endl;

    auto last_check = std::chrono::steady_clock::now();
    while (!g_stop) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (!watch || std::chrono::steady_clock::now() - last_check < std::chrono::seconds(1)) {
        continue;
      }
      last_check = std::chrono::steady_clock::now();
      const auto now_modified = ModifiedTime(scene_path);
      if (!now_modified || now_modified == modified) continue;
      modified = now_modified;
      // A broken edit keeps the last good map on the topic.
      try {
        jig::world::WorldMap next = Build(scene_path, name, resolution);
        next.revision = map.revision + 1;
        if (next.octree == map.octree && next.resolution == map.resolution) {
          std::cout << "jig-world: " << scene_path << " changed, the map did not" << std::endl;
          continue;
        }
        map = std::move(next);
        publish(map);
        std::cout << "jig-world: published revision " << map.revision << std::endl;
      } catch (const std::exception& e) {
        std::cerr << "jig-world: " << e.what() << " (keeping revision " << map.revision << ")\n";
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "jig-world: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
