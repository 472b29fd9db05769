#pragma once

#include <string>
#include <vector>

namespace jig::dds {

/** A link between the operators and the robot, and what each participant does
 * about it: the one table of link profiles. */
struct LinkProfile {
  std::string name;
  double bandwidth_bps = 0;  ///< bits per second; 0: unshaped (the local network)
  double latency_s = 0;      ///< one way
  /** Robot state publications per simulated second, so the state takes about 12% of
   * the link (a sample is about 300 bytes on the wire). */
  double robot_state_hz = 0;
};

/** Every profile: local, drc-good, drc-bad, teleprogramming. */
const std::vector<LinkProfile>& LinkProfiles();

/** @throws std::invalid_argument "--link must be local, drc-good, drc-bad or
 * teleprogramming (got 'NAME')". */
const LinkProfile& FindLinkProfile(const std::string& name);

}  // namespace jig::dds
