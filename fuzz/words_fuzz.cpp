// The client's command line: every line typed or read from a script is split into
// words once (quotes, escapes), then its numbers are parsed by the text module.
#include <jig/core/text.h>
#include <jig/core/words.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string line(reinterpret_cast<const char*>(data), size);
  try {
    for (const std::string& word : jig::core::SplitWords(line)) {
      try {
        jig::core::ParseNumber(word, "value");
      } catch (const std::invalid_argument&) {
      }
    }
  } catch (const std::invalid_argument&) {
    // Refused with a reason: what a user is told.
  }
  return 0;
}
