#include <jig/dds/topics.h>
#include <jig/dds/world_map_channel.h>
#include <jig/dds/world_map_conversion.h>
#include <jig/idl/worldPubSubTypes.h>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <iostream>

namespace jig::dds {

using namespace eprosima::fastdds::dds;

namespace {

Topic* WorldMapTopic(Participant& participant) {
  return participant.GetTopic(kWorldMapTopic, TypeSupport(new idl::WorldMapMsgPubSubType()));
}

}  // namespace

WorldMapPublisher::WorldMapPublisher(Participant& participant) {
  writer_.Open(participant, WorldMapTopic(participant), WorldMapWriterQos(), "world map");
}

void WorldMapPublisher::Publish(const world::WorldMap& map) {
  idl::WorldMapMsg msg = ToMsg(map);
  writer_.Write(&msg, "the map of " + map.scene);
}

class WorldMapSubscriber::Listener : public DataReaderListener {
 public:
  explicit Listener(WorldMapSubscriber* owner) : owner_(owner) {}
  void on_data_available(DataReader* reader) override {
    idl::WorldMapMsg msg;
    SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      try {
        owner_->on_map_(FromMsg(msg));
      } catch (const std::exception& e) {
        std::cerr << "jig: dropped a world map: " << e.what() << '\n';
      }
    }
  }

 private:
  WorldMapSubscriber* owner_;
};

WorldMapSubscriber::WorldMapSubscriber(Participant& participant,
                                       std::function<void(world::WorldMap)> on_map)
    : on_map_(std::move(on_map)), listener_(std::make_unique<Listener>(this)) {
  reader_.Open(participant, WorldMapTopic(participant), WorldMapReaderQos(), listener_.get(),
               StatusMask::data_available(), "world map");
}

WorldMapSubscriber::~WorldMapSubscriber() = default;

}  // namespace jig::dds
