#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace jig::dds {

/** What the remote site (jig-executor --teleprog) says, in the lines it prints when it
 * stops, about the bytes teleprogramming's acknowledgements cost it. */
struct TeleprogSiteWire {
  /** Datagrams of the failure reports sent at once (jig/teleprog_acks), IP and UDP
   * headers included. */
  std::uint64_t failure_report_wire_bytes = 0;
  /** Bytes the acknowledgements added to the site reports it streams anyway. */
  std::uint64_t ack_bytes_in_samples = 0;
  /** Datagrams the site sent for the commands topic (heartbeats and ACKNACKs; none while
   * commands are best effort). */
  std::uint64_t command_control_wire_bytes = 0;
};

/** The figures of the site's closing lines in `log` (its whole output); 0 for any it
 * does not have (a site stopped before it said them). */
TeleprogSiteWire ParseTeleprogSiteLog(const std::string& log);

/** What a command costs on the wire, its acknowledgement included: the station's command
 * datagrams (`command_wire_bytes`, resends included) plus the site's acknowledgement
 * figures, over the `commands` of the history; 0 without commands. */
double TeleprogBytesPerCommand(std::uint64_t command_wire_bytes, const TeleprogSiteWire& site,
                               std::size_t commands);

}  // namespace jig::dds
