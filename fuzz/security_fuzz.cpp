// Security option values: `--security DIR` and JIG_SECURITY (the directory checked and
// made absolute), the participant name an identity is taken from, and the permissions'
// topic patterns against the topic a process writes (with the refusal it then says).
// Input: DIR, then lines "PARTICIPANT", "TOPIC", then the writable topic patterns.
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <jig/dds/security.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> lines = jig::core::Split(text, '\n');
  while (lines.size() < 3) lines.emplace_back();
  try {
    jig::core::CheckSecurityDir(lines[0]);
  } catch (const std::invalid_argument&) {
    // "--security: 'DIR' is not a jig PKI ...".
  }
  jig::dds::SecurityIdentity id;
  id.dir = lines[0];
  id.name = jig::dds::IdentityOf(lines[1]);
  id.role = lines.size() > 3 && !lines[3].empty() && lines[3][0] == 's' ? "service" : "observer";
  id.writable_topics.assign(lines.begin() + 3, lines.end());
  if (!id.MayWrite(lines[2])) id.WriteRefusal(lines[2]);
  jig::dds::TopicWhat(lines[2]);
  return 0;
}
