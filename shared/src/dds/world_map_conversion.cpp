#include <jig/dds/world_map_conversion.h>

namespace jig::dds {

idl::WorldMapMsg ToMsg(const world::WorldMap& map) {
  idl::WorldMapMsg msg;
  msg.scene(map.scene);
  msg.revision(map.revision);
  msg.resolution(map.resolution);
  msg.octree().assign(map.octree.begin(), map.octree.end());
  msg.stamp_ns(map.stamp_ns);
  return msg;
}

world::WorldMap FromMsg(const idl::WorldMapMsg& msg) {
  world::WorldMap map;
  map.scene = msg.scene();
  map.revision = msg.revision();
  map.resolution = msg.resolution();
  map.octree.assign(msg.octree().begin(), msg.octree().end());
  map.stamp_ns = msg.stamp_ns();
  return map;
}

}  // namespace jig::dds
