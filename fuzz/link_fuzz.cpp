// Link-profile option values: a profile's name (JIG_LINK_PROFILE, --link) and rates
// (--rate).
#include <jig/link/profile.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    jig::link::FindLinkProfile(text);
  } catch (const std::invalid_argument&) {
  }
  try {
    jig::link::ParseRate("--rate", text);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
