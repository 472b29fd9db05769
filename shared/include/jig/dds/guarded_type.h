#pragma once

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>

namespace jig::dds {

/** A generated type's support whose deserialize never throws. fastddsgen's code
 * catches only Fast CDR's NotEnoughMemoryException; a sample with an unknown
 * encapsulation or a boolean byte other than 0 or 1 (any writer on the domain can
 * send one) throws BadParamException out of it, on Fast DDS's receive thread (which
 * deserialises a keyed sample to find its instance) where nothing catches it: the
 * receiving process aborted (jig-test-inject --hostile showed it on a client). Here
 * deserialize returns false instead and leaves the type's default sample (every field
 * empty) in `data`, which every receiver refuses or ignores; the samples after it
 * arrive. Everything else is the generated type's: name, sizes, keys, serialisation;
 * getKey, whose generated code uses one buffer of the type object, is called by one
 * thread at a time. Participant::GetTopic registers every jig type through it. */
class GuardedType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit GuardedType(eprosima::fastdds::dds::TypeSupport inner);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  /** false, instead of an exception, for any payload the generated code cannot read;
   * `data` then holds the type's default sample. */
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override;
  bool is_bounded() const override;
  bool is_plain() const override;
  bool construct_sample(void* memory) const override;

 private:
  void Reset(void* data);

  eprosima::fastdds::dds::TypeSupport inner_;
  std::mutex key_mutex_;
};

}  // namespace jig::dds
