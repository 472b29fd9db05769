#include <gtest/gtest.h>
#include <jig/dds/guarded_type.h>
#include <jig/idl/fixturePubSubTypes.h>

#include <cstring>
#include <vector>

namespace jig::dds {
namespace {

using eprosima::fastdds::dds::TypeSupport;
using eprosima::fastrtps::rtps::SerializedPayload_t;

SerializedPayload_t Payload(const std::vector<unsigned char>& bytes) {
  SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  return payload;
}

SerializedPayload_t Serialised(idl::FixtureMsg msg) {
  idl::FixtureMsgPubSubType type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  EXPECT_TRUE(type.serialize(&msg, &payload));
  return payload;
}

// A payload whose encapsulation is neither CDR_BE nor CDR_LE: the generated code lets
// Fast CDR's exception out of deserialize; the guarded type refuses the sample.
TEST(GuardedTypeTest, AnUnknownEncapsulationIsRefusedNotThrown) {
  SerializedPayload_t payload = Payload({0x00, 0x07, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00});
  idl::FixtureMsg msg;
  idl::FixtureMsgPubSubType generated;
  EXPECT_ANY_THROW(generated.deserialize(&payload, &msg));
  GuardedType guarded{TypeSupport(new idl::FixtureMsgPubSubType())};
  msg.name("Axis1");
  EXPECT_FALSE(guarded.deserialize(&payload, &msg));
  // Nothing of an earlier sample, nor of this one, passes for data.
  EXPECT_EQ(msg.name(), "");
}

// `deleted` is a boolean: any byte but 0 or 1 there makes Fast CDR throw.
TEST(GuardedTypeTest, ABooleanByteOtherThanZeroOrOneIsRefused) {
  idl::FixtureMsg sample;
  sample.name("Axis1");
  sample.deleted(true);
  SerializedPayload_t payload = Serialised(sample);
  // The one byte 0x01 that is the deleted flag, after the name.
  std::vector<unsigned char> bytes(payload.data, payload.data + payload.length);
  SerializedPayload_t clean = Payload(bytes);
  GuardedType guarded{TypeSupport(new idl::FixtureMsgPubSubType())};
  idl::FixtureMsg back;
  ASSERT_TRUE(guarded.deserialize(&clean, &back));
  ASSERT_TRUE(back.deleted());
  int flipped = 0;
  for (std::size_t i = 4; i < bytes.size(); ++i) {
    std::vector<unsigned char> hostile = bytes;
    if (hostile[i] != 0x01) continue;
    hostile[i] = 0x02;
    SerializedPayload_t bad = Payload(hostile);
    idl::FixtureMsg out;
    // Whatever the byte was, reading never throws; where it was the flag it is refused.
    bool ok = true;
    EXPECT_NO_THROW(ok = guarded.deserialize(&bad, &out));
    if (!ok) ++flipped;
  }
  EXPECT_GE(flipped, 1);
}

TEST(GuardedTypeTest, KeepsTheGeneratedTypesNameSizeAndKey) {
  idl::FixtureMsgPubSubType generated;
  GuardedType guarded{TypeSupport(new idl::FixtureMsgPubSubType())};
  EXPECT_STREQ(guarded.getName(), "jig::idl::FixtureMsg");
  EXPECT_EQ(guarded.m_typeSize, generated.m_typeSize);
  EXPECT_EQ(guarded.m_isGetKeyDefined, generated.m_isGetKeyDefined);
  idl::FixtureMsg sample;
  sample.name("Axis1");
  SerializedPayload_t payload = Serialised(sample);
  idl::FixtureMsg back;
  ASSERT_TRUE(guarded.deserialize(&payload, &back));
  EXPECT_EQ(back.name(), "Axis1");
}

}  // namespace
}  // namespace jig::dds
