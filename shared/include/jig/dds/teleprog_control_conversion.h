#pragma once

#include <jig/idl/teleprog.h>

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>

namespace jig::dds {

/** Topic jig/teleprog_control: the station's resume and world-model edits to the remote
 * site, reliable, every one kept until taken; the site applies each id once. */
inline constexpr const char* kTeleprogControlTopic = "jig/teleprog_control";

/** What the station tells the remote site besides commands. */
struct TeleprogControl {
  enum class Kind : std::uint8_t { kResume = 1, kFeature = 2 };
  std::uint32_t id = 0;  ///< unique per station session
  Kind kind = Kind::kResume;
  std::uint16_t seq = 0;  ///< kResume: commands are accepted from this sequence number on
  std::string feature;    ///< kFeature: the fixture feature's name (at most 11 characters)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< kFeature: its origin, m, world
};

/** @throws std::invalid_argument "feature name 'X' is longer than 11 characters". */
idl::TeleControlMsg ToMsg(const TeleprogControl& control);
/** @throws std::invalid_argument "control kind 7 is not resume (1) or feature (2)". */
TeleprogControl FromMsg(const idl::TeleControlMsg& msg);
/** Bytes of the sample's serialized payload (CDR encapsulation included). */
std::size_t SerializedSize(const idl::TeleControlMsg& msg);

}  // namespace jig::dds
