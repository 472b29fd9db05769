#pragma once

#include <string>
#include <vector>

namespace jig::link {

/** The two ends of the link. */
enum class Side { kRobot, kOperator };

/** What a link does to every packet in one direction (both directions alike). */
struct LinkState {
  double rate_bps = 0;  ///< bits per second; 0: not limited
  double delay_s = 0;   ///< one way, seconds
  double loss = 0;      ///< fraction of packets dropped, 0..1
};

/** A link between the operators and the robot: the one table that the link
 * harness shapes and that jig's DDS configuration is sized from. */
struct LinkProfile {
  std::string name;
  /** One state, or several the link alternates between every `period_s`. */
  std::vector<LinkState> states;
  double period_s = 0;  ///< seconds per state when alternating; 0: steady
  /** Robot state publications per simulated second, decimated to the link. */
  double robot_state_hz = 0;
  /** Where the numbers come from (shown in --help). */
  std::string origin;

  bool shaped() const;
  bool alternating() const { return states.size() > 1; }
  /** The slowest state's rate (bits/s; 0 when unshaped) and longest delay (s). */
  double min_rate_bps() const;
  double max_delay_s() const;
};

/** Every profile: local, drc-good, drc-bad, drc, acoustic. */
const std::vector<LinkProfile>& LinkProfiles();

/** @throws std::invalid_argument "link profile must be local, drc-good, drc-bad, drc or
 * acoustic (got 'NAME')". */
const LinkProfile& FindLinkProfile(const std::string& name);

/** "100 kbit/s, 1 s one way, 1 % loss" (or "unshaped"). */
std::string DescribeState(const LinkState& state);

/** One line per profile with its numbers, for --help. */
std::string DescribeLinkProfiles();

/** A rate "100k", "1M", "1.5Mbit", "9600" in bits per second.
 * @throws std::invalid_argument "OPTION must be a rate in bits/s such as 100k or 1M (got 'x')",
 * or "OPTION must not be negative (got '-5k')". */
double ParseRate(const std::string& option, const std::string& text);

}  // namespace jig::link
