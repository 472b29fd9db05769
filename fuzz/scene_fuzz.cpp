// Scene files (jig-world and jig-executor read them; scenarios name them).
#include <jig/world/scene.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    jig::world::Scene::FromString(text, "fuzz.scene");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
