#pragma once

#include <jig/link/profile.h>

#include <cstdint>
#include <string>
#include <vector>

namespace jig::link {

/** What a participant does, which sets its share of its side's link budget. */
enum class Role { kExecutor, kPlanner, kWorld, kStore, kClient, kOther, kBridge };

/** The role of a participant by its name: `jig-executor`, `jig-planner`, `jig-world`,
 * `jig-store`, `jig:OPERATOR` (a client), `jig-bridge` (a side's link gateway: the only
 * participant of its side on the link); anything else is kOther. */
Role RoleOf(const std::string& participant_name);
std::string RoleName(Role role);

/** `robot` or `operator`. @throws std::invalid_argument for anything else. */
Side ParseSide(const std::string& text);
std::string SideName(Side side);

/** One writer's place in its participant's flow controller: lower goes first
 * (Fast DDS' priority flow controller takes -10..10). */
struct TopicPriority {
  std::string topic;
  int priority = 0;
};

/** How a DDS participant is configured for a link: the one place where jig's Fast DDS
 * settings are derived from a profile (jig::dds applies them; config/ ships them as XML
 * profiles generated from here). Durations in seconds, sizes in bytes. */
struct DdsSizing {
  bool shaped = false;  ///< false: Fast DDS' defaults and jig's loopback settings
  /** Largest datagram; 0: Fast DDS' default (64 kB, IP-fragmented). */
  std::uint32_t max_message_size = 0;
  /** The participant's flow controller; 0 bytes: none (synchronous writes). */
  std::uint64_t flow_period_ms = 0;
  std::int32_t flow_bytes_per_period = 0;
  double lease_s = 4;             ///< a peer silent this long is gone
  double announce_s = 1.5;        ///< participant announcements this often
  double heartbeat_s = 3;         ///< reliable writers: a heartbeat this often while unacknowledged
  double nack_suppression_s = 0;  ///< a repair is not resent within this time
  /** Reliable readers: a preemptive acknowledgement this often until the writer's first
   * heartbeat arrives (Fast DDS' default of 70 ms would repeat it 30 times per round trip). */
  double initial_acknack_s = 0.07;
  double heartbeat_response_s = 0.005;  ///< reliable readers: delay before answering
  /** The executor's status (its recent events: a few kB) at least this often, and on every
   * event; more often would only queue statuses behind each other on a shaped link. */
  double status_period_s = 0.5;
  /** Each end's link statistics (jig/link_stats) this often: a probe and its echoes per
   * round trip or two, no more (each crosses the link to every peer). */
  double stats_period_s = 1;
  /** The executor's state and status, while neither changes, only this often (0: at
   * their rates always); a change goes at once. */
  double idle_repeat_s = 0;
  /** The flow controller's order of writers (topics not listed: 0). */
  std::vector<TopicPriority> priorities;

  /** Bytes per second the participant's flow controller lets through (0: unlimited). */
  double flow_bytes_per_s() const;
};

/** This participant's share of its side's data budget over `profile` (0..1): a bridge
 * carries the whole side's. */
double LinkShare(Side side, Role role);

/** Fraction of the slowest rate that writers' data may take on one side; the rest is
 * left for discovery, heartbeats and acknowledgements. */
constexpr double kDataFraction = 0.6;

/** Fraction of the slowest rate that a quiet link may carry (the goal: 10 % of
 * the acoustic link): the executor's unchanged state and status repeated (25 % of it)
 * and the link statistics (25 %); the rest is left to announcements, heartbeats and
 * acknowledgements. */
constexpr double kQuietFraction = 0.1;
/** One repeat of the executor's state (about 450 bytes) and status (about 2.4 kB) to the
 * three operators across. */
constexpr double kRepeatBytes = 3 * (450 + 2400);
/** One round of link statistics: about twelve samples cross (five ends, each to the two
 * or three across), about 300 bytes each with the bytes per topic in every fourth. */
constexpr double kStatsBytes = 12 * 300;

/** The share of kQuietFraction a bridge's participant announcements may take (two
 * bridges, one announcement each per period); kAnnounceBytes is one announcement with the
 * bridge's static endpoints in it. */
constexpr double kAnnounceShare = 0.4;
constexpr double kAnnounceBytes = 1100;

/** Datagrams stay below this size on a shaped link (a 1500-byte path MTU less IP and UDP
 * headers and room for a tunnel). */
constexpr std::uint32_t kLinkMaxMessage = 1400;

/** The sizing of one participant: `profile` (unshaped: loopback defaults), its side of
 * the link and its role. Every figure here is what jig's participants use.
 * @param min_datagram bytes the participant's DDS Security handshake needs in one
 *   datagram (Fast DDS does not fragment it); 0 without security. The datagram limit is
 *   the larger of this and kLinkMaxMessage, and the flow controller is paced for it.
 * @throws std::invalid_argument for a profile with a negative rate or delay. */
DdsSizing SizeForLink(const LinkProfile& profile, Side side, Role role,
                      std::uint32_t min_datagram = 0);

/** The Fast DDS XML profiles of one shaped `profile`, generated from SizeForLink: a
 * participant profile `jig.PROFILE.SIDE.ROLE` per side and role, a data_writer profile
 * `jig.PROFILE.writer.TOPIC` per topic and a data_reader profile `jig.PROFILE.reader`.
 * config/dds/PROFILE.xml is this text (a test keeps them identical); users who run their
 * own Fast DDS participants across a jig link load it.
 * @throws std::invalid_argument for an unshaped profile. */
std::string DdsProfilesXml(const LinkProfile& profile);

/** Every role a side's participants have, in the order DdsProfilesXml writes them. */
const std::vector<Role>& AllRoles();

}  // namespace jig::link
