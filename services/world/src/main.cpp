// jig-world: publishes the voxel world (an OctoMap) built from a scene file on
// the durable world-map topic, so planners that start later still get it, and
// publishes again only when the scene file changes.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <jig/idl/worldPubSubTypes.h>
#include <octomap/octomap.h>

#include "jig/core/cli.h"
#include "jig/dds/participant.h"
#include "jig/dds/topics.h"
#include "jig/dds/world_map_conversion.h"
#include "jig/world/scene.h"
#include "jig/world/world_map.h"

namespace {

std::atomic<bool> g_stop{false};

const char* kUsage =
    "usage: jig-world --domain N --scene FILE [--resolution M] [--name NAME] [--no-watch]\n"
    "\n"
    "Builds the voxel world (OctoMap) of a scene file and publishes it on the durable\n"
    "topic jig/world_map of DDS domain N: planners that start later still receive it.\n"
    "Publishes again when the scene file changes (checked every second).\n"
    "\n"
    "  --domain N       DDS domain id 0..232 (default: $JIG_DOMAIN)\n"
    "  --scene FILE     the scene file (see config/scenes/)\n"
    "  --resolution M   voxel edge in metres (default: the scene's `resolution`, else 0.02)\n"
    "  --name NAME      the map's key on the topic (default: the file name without .scene)\n"
    "  --no-watch       publish once, never re-read the file\n"
    "  --help           this text\n";

std::optional<std::filesystem::file_time_type> ModifiedTime(const std::string& path) {
  std::error_code ec;
  const auto t = std::filesystem::last_write_time(path, ec);
  if (ec) return std::nullopt;
  return t;
}

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Reads and voxelises the scene; prints what it built.
jig::world::WorldMap Build(const std::string& path, const std::string& name, double resolution) {
  const jig::world::Scene scene = jig::world::Scene::FromFile(path);
  const auto tree = jig::world::BuildOctree(scene, resolution);
  jig::world::WorldMap map;
  map.scene = name;
  map.resolution = tree->getResolution();
  map.octree = jig::world::EncodeOctree(*tree);
  map.stamp_ns = NowNs();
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
  try {
    jig::core::ArgReader args(argc, argv);
    while (args.Next()) {
      const std::string& a = args.option();
      if (args.IsHelp()) {
        std::cout << kUsage;
        return 0;
      } else if (a == "--domain") {
        domain = jig::dds::ParseDomain(args.Value());
      } else if (a == "--scene") {
        scene_path = args.Value();
      } else if (a == "--resolution") {
        const std::string text = args.Value();
        char* end = nullptr;
        resolution = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(resolution) || resolution < 0.001) {
          throw std::invalid_argument("--resolution must be a number of metres >= 0.001 (got '" +
                                      text + "')");
        }
      } else if (a == "--name") {
        name = args.Value();
      } else if (a == "--no-watch") {
        watch = false;
      } else {
        args.Unknown();
      }
    }
    if (domain < 0) domain = jig::dds::DomainFromEnv(-1);
    if (domain < 0) throw std::invalid_argument("--domain N is required");
    if (scene_path.empty()) throw std::invalid_argument("--scene FILE is required");
  } catch (const std::exception& e) {
    std::cerr << "jig-world: " << e.what() << "\n\n" << kUsage;
    return 2;
  }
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
    using namespace eprosima::fastdds::dds;
    jig::dds::Participant participant(jig::dds::ParticipantOptions::FromEnv(domain, "jig-world"));
    Topic* topic = participant.GetTopic(jig::dds::kWorldMapTopic,
                                        TypeSupport(new jig::idl::WorldMapMsgPubSubType()));
    DataWriter* writer =
        participant.publisher()->create_datawriter(topic, jig::dds::WorldMapWriterQos());
    if (writer == nullptr) throw std::runtime_error("cannot create the world-map writer");
    const auto publish = [writer](const jig::world::WorldMap& m) {
      jig::idl::WorldMapMsg msg = jig::dds::ToMsg(m);
      if (!writer->write(&msg)) {
        std::cerr << "jig-world: writing the map of " << m.scene << " failed\n";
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
