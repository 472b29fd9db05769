// jig-world's work: the voxel world of a scene file, published on the durable
// world-map topic, and published again when the file changes.
#pragma once

#include <jig/dds/participant.h>
#include <jig/dds/world_map_channel.h>
#include <jig/world/scene.h>
#include <jig/world/world_map.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

namespace jig::world_service {

struct WorldServerOptions {
  std::string scene_path;
  std::string name;       ///< the map's key on the topic; "" = the file name without .scene
  double resolution = 0;  ///< voxel edge (m); 0 = the scene's `resolution`, else 0.02
  bool watch = true;      ///< re-read the file when it changes
  std::chrono::milliseconds check_period{1000};  ///< how often the file's time is looked at
};

/** Reads and voxelises `path`; prints what it built ("PATH: N occupied voxels at R m, B bytes").
 * @throws std::invalid_argument (or the scene's own error) for a bad scene file. */
world::WorldMap BuildWorldMap(const std::string& path, const std::string& name, double resolution);

class WorldServer {
 public:
  /** Builds the first map (revision 1), before any DDS: a bad scene throws here.
   * @throws std::invalid_argument and the scene's errors. */
  explicit WorldServer(WorldServerOptions options);

  /** Publishes the map, then, with `watch`, publishes a new revision each time
   * the file changes into a different map, until `stop`. A broken edit or a
   * refused write is said on stderr; the last good map stays on the topic.
   * @throws std::runtime_error if Fast DDS refuses the writer. */
  void Run(dds::Participant& participant, const std::atomic<bool>& stop);

  const world::WorldMap& map() const { return map_; }

 private:
  void Publish(dds::WorldMapPublisher& publisher) const;
  void CheckFile(dds::WorldMapPublisher& publisher);

  WorldServerOptions options_;
  world::WorldMap map_;
  std::optional<std::filesystem::file_time_type> modified_;
};

}  // namespace jig::world_service
