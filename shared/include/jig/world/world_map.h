#pragma once

#include <cstdint>
#include <string>

namespace jig::world {

/** The voxel world as it travels between processes: OctoMap's binary encoding
 * (EncodeOctree) of the map of one scene, with its revision. Needs no OctoMap,
 * so the DDS layer can carry it without linking OctoMap. */
struct WorldMap {
  std::string scene;           ///< which world (the scene's name); the topic's key
  std::uint64_t revision = 0;  ///< 1 for the first map of a publisher, +1 for each change
  double resolution = 0;       ///< voxel edge (m)
  std::string octree;          ///< EncodeOctree bytes; DecodeOctree reads them back
  std::int64_t stamp_ns = 0;   ///< when the map was built (ns since the epoch)
};

}  // namespace jig::world
