#include <jig/dds/guarded_type.h>

#include <exception>
#include <mutex>
#include <utility>

namespace jig::dds {

using eprosima::fastdds::dds::TypeSupport;
using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

GuardedType::GuardedType(TypeSupport inner) : inner_(std::move(inner)) {
  setName(inner_->getName());
  m_typeSize = inner_->m_typeSize;
  m_isGetKeyDefined = inner_->m_isGetKeyDefined;
  auto_fill_type_object(inner_->auto_fill_type_object());
  auto_fill_type_information(inner_->auto_fill_type_information());
  type_identifier_ = inner_->type_identifier();
  type_object_ = inner_->type_object();
  type_information_ = inner_->type_information();
}

bool GuardedType::serialize(void* data, SerializedPayload_t* payload) {
  return inner_->serialize(data, payload);
}

bool GuardedType::deserialize(SerializedPayload_t* payload, void* data) {
  try {
    if (inner_->deserialize(payload, data)) return true;
  } catch (...) {
    // Fast CDR's BadParamException, or whatever else hostile bytes provoke.
  }
  // Fast DDS 2.9 ignores a false here and hands the sample on as valid data: what was
  // read before the bad byte must not pass for a sample, so the reader gets the type's
  // default one (all fields empty), which every receiver refuses or ignores.
  Reset(data);
  return false;
}

void GuardedType::Reset(void* data) {
  void* blank = inner_->createData();
  SerializedPayload_t payload(inner_->getSerializedSizeProvider(blank)());
  if (inner_->serialize(blank, &payload)) inner_->deserialize(&payload, data);
  inner_->deleteData(blank);
}

std::function<uint32_t()> GuardedType::getSerializedSizeProvider(void* data) {
  return inner_->getSerializedSizeProvider(data);
}

void* GuardedType::createData() { return inner_->createData(); }

void GuardedType::deleteData(void* data) { inner_->deleteData(data); }

bool GuardedType::getKey(void* data, InstanceHandle_t* handle, bool force_md5) {
  // The generated getKey serialises into one key buffer of the type object, and Fast DDS
  // calls it from the writing thread and the receive threads at once (one type serves a
  // topic's writer and reader): unserialised, two keys mix and a sample lands in another
  // fixture's instance.
  std::lock_guard<std::mutex> lock(key_mutex_);
  return inner_->getKey(data, handle, force_md5);
}

bool GuardedType::is_bounded() const { return inner_->is_bounded(); }

bool GuardedType::is_plain() const { return inner_->is_plain(); }

bool GuardedType::construct_sample(void* memory) const { return inner_->construct_sample(memory); }

}  // namespace jig::dds
