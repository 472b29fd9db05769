#include <jig/dds/teleprog_ack_conversion.h>
#include <jig/dds/teleprog_command_conversion.h>
#include <jig/dds/teleprog_wire.h>

#include <cctype>
#include <sstream>

namespace jig::dds {

namespace {

// The line of `log` that contains `marker`, "" when none does.
std::string LineWith(const std::string& log, const std::string& marker) {
  const auto at = log.find(marker);
  if (at == std::string::npos) return "";
  const auto start = log.rfind('\n', at);
  const auto begin = start == std::string::npos ? 0 : start + 1;
  return log.substr(begin, log.find('\n', at) - begin);
}

// "jig-executor: wire bytes: T tx N rx M; ...": N (sent) or M of `topic`.
std::uint64_t WireBytes(const std::string& line, const std::string& topic, bool tx) {
  const auto at = line.find(" " + topic + " tx ");
  if (at == std::string::npos) return 0;
  std::istringstream in(line.substr(at + topic.size() + 5));
  std::uint64_t sent = 0, received = 0;
  std::string word;
  in >> sent >> word >> received;
  return tx ? sent : received;
}

// The number just before `after` in `line`: "(1014 bytes added" gives 1014.
std::uint64_t NumberBefore(const std::string& line, const std::string& after) {
  const auto at = line.find(after);
  if (at == std::string::npos || at == 0) return 0;
  auto start = at;
  while (start > 0 && std::isdigit(static_cast<unsigned char>(line[start - 1]))) --start;
  return start == at ? 0 : std::stoull(line.substr(start, at - start));
}

}  // namespace

TeleprogSiteWire ParseTeleprogSiteLog(const std::string& log) {
  TeleprogSiteWire w;
  const std::string wire = LineWith(log, "jig-executor: wire bytes:");
  w.failure_report_wire_bytes = WireBytes(wire, kTeleprogAcksTopic, true);
  w.command_control_wire_bytes = WireBytes(wire, kTeleprogCommandsTopic, true);
  w.ack_bytes_in_samples = NumberBefore(LineWith(log, " acknowledgements in "), " bytes added");
  return w;
}

double TeleprogBytesPerCommand(std::uint64_t command_wire_bytes, const TeleprogSiteWire& site,
                               std::size_t commands) {
  if (commands == 0) return 0;
  return static_cast<double>(command_wire_bytes + site.failure_report_wire_bytes +
                             site.ack_bytes_in_samples + site.command_control_wire_bytes) /
         static_cast<double>(commands);
}

}  // namespace jig::dds
