// Playbooks: the operators' scripts of a scenario, split by role, each line then read
// by the client as a command line.
#include <jig/core/words.h>
#include <jig/mission/scenario.h>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  jig::mission::Playbook playbook;
  try {
    playbook = jig::mission::Playbook::FromString(text, "fuzz.jig");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  for (const auto& [name, roles] : jig::mission::AssignRoles(4)) {
    std::istringstream script(playbook.ScriptFor(roles));
    std::string line;
    while (std::getline(script, line)) {
      try {
        jig::core::SplitWords(line);
      } catch (const std::invalid_argument&) {
      }
    }
  }
  return 0;
}
