#pragma once

#include <jig/idl/world.h>
#include <jig/world/world_map.h>

namespace jig::dds {

idl::WorldMapMsg ToMsg(const world::WorldMap& map);
world::WorldMap FromMsg(const idl::WorldMapMsg& msg);

}  // namespace jig::dds
