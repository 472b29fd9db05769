// Scenario files (jig-mission reads them; scripts/demo names them): the text as if it
// were config/scenarios/valve/scenario, so relative scene and playbook names resolve.
#include <jig/mission/scenario.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto scenario = jig::mission::Scenario::FromString(
        text, JIG_SOURCE_DIR "/config/scenarios/valve/scenario", JIG_SOURCE_DIR "/config");
    scenario.max_points();
  } catch (const std::invalid_argument&) {
    // Refused with "FILE:LINE: ...": what a user is told.
  }
  return 0;
}
