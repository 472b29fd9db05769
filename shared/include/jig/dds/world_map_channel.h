#pragma once

#include <jig/dds/endpoint.h>
#include <jig/dds/participant.h>
#include <jig/world/world_map.h>

#include <functional>
#include <memory>

namespace jig::dds {

/** The world map's publisher side (jig-world): durable, the last map per scene. */
class WorldMapPublisher {
 public:
  /** @throws std::runtime_error if Fast DDS refuses the writer. */
  explicit WorldMapPublisher(Participant& participant);
  /** @throws std::runtime_error "Fast DDS refused to write the map of SCENE". */
  void Publish(const world::WorldMap& map);

 private:
  Writer writer_;
};

/** The world map's reader side (planners): `on_map` runs on a middleware thread for
 * every map received, the durable one a late joiner gets included. A sample that
 * does not convert is dropped with a message on stderr. */
class WorldMapSubscriber {
 public:
  /** @throws std::runtime_error if Fast DDS refuses the reader. */
  WorldMapSubscriber(Participant& participant, std::function<void(world::WorldMap)> on_map);
  ~WorldMapSubscriber();
  WorldMapSubscriber(const WorldMapSubscriber&) = delete;
  WorldMapSubscriber& operator=(const WorldMapSubscriber&) = delete;

 private:
  class Listener;
  std::function<void(world::WorldMap)> on_map_;
  std::unique_ptr<Listener> listener_;
  Reader reader_;  // last: closed before the listener and the callback go
};

}  // namespace jig::dds
