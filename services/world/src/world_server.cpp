#include "world_server.h"

#include <jig/core/clock.h>
#include <jig/world/scene.h>
#include <octomap/octomap.h>

#include <iostream>
#include <thread>
#include <utility>

namespace jig::world_service {
namespace {

std::optional<std::filesystem::file_time_type> ModifiedTime(const std::string& path) {
  std::error_code ec;
  const auto t = std::filesystem::last_write_time(path, ec);
  if (ec) return std::nullopt;
  return t;
}

}  // namespace

world::WorldMap BuildWorldMap(const std::string& path, const std::string& name, double resolution) {
  const world::Scene scene = world::Scene::FromFile(path);
  const auto tree = world::BuildOctree(scene, resolution);
  world::WorldMap map;
  map.scene = name;
  map.resolution = tree->getResolution();
  map.octree = world::EncodeOctree(*tree);
  map.stamp_ns = core::WallClockNs();
  std::cout << "jig-world: " << path << ": " << world::CountOccupiedVoxels(*tree)
            << " occupied voxels at " << map.resolution << " m, " << map.octree.size() << " bytes"
            << std::endl;
  return map;
}

WorldServer::WorldServer(WorldServerOptions options) : options_(std::move(options)) {
  if (options_.name.empty()) {
    options_.name = std::filesystem::path(options_.scene_path).stem().string();
  }
  modified_ = ModifiedTime(options_.scene_path);
  map_ = BuildWorldMap(options_.scene_path, options_.name, options_.resolution);
  map_.revision = 1;
}

void WorldServer::Publish(dds::WorldMapPublisher& publisher) const {
  try {
    publisher.Publish(map_);
  } catch (const std::exception& e) {
    std::cerr << "jig-world: " << e.what() << "\n";
  }
}

void WorldServer::Run(dds::Participant& participant, const std::atomic<bool>& stop) {
  dds::WorldMapPublisher publisher(participant);
  Publish(publisher);
  std::cout << "jig-world: ready" << std::endl;
  auto last_check = std::chrono::steady_clock::now();
  while (!stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!options_.watch || std::chrono::steady_clock::now() - last_check < options_.check_period) {
      continue;
    }
    last_check = std::chrono::steady_clock::now();
    CheckFile(publisher);
  }
}

void WorldServer::CheckFile(dds::WorldMapPublisher& publisher) {
  const auto now_modified = ModifiedTime(options_.scene_path);
  if (!now_modified || now_modified == modified_) return;
  modified_ = now_modified;
  // A broken edit keeps the last good map on the topic.
  try {
    world::WorldMap next = BuildWorldMap(options_.scene_path, options_.name, options_.resolution);
    next.revision = map_.revision + 1;
    if (next.octree == map_.octree && next.resolution == map_.resolution) {
      std::cout << "jig-world: " << options_.scene_path << " changed, the map did not" << std::endl;
      return;
    }
    map_ = std::move(next);
    Publish(publisher);
    std::cout << "jig-world: published revision " << map_.revision << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "jig-world: " << e.what() << " (keeping revision " << map_.revision << ")\n";
  }
}

}  // namespace jig::world_service
