#include <fmt/format.h>
#include <jig/link/sizing.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jig::link {

Role RoleOf(const std::string& name) {
  if (name == "jig-executor") return Role::kExecutor;
  if (name == "jig-planner") return Role::kPlanner;
  if (name == "jig-world") return Role::kWorld;
  if (name == "jig-store") return Role::kStore;
  if (name.rfind("jig:", 0) == 0) return Role::kClient;
  if (name == "jig-bridge") return Role::kBridge;
  return Role::kOther;
}

std::string RoleName(Role role) {
  switch (role) {
    case Role::kExecutor:
      return "executor";
    case Role::kPlanner:
      return "planner";
    case Role::kWorld:
      return "world";
    case Role::kStore:
      return "store";
    case Role::kClient:
      return "client";
    case Role::kOther:
      return "other";
    case Role::kBridge:
      return "bridge";
  }
  return "other";
}

Side ParseSide(const std::string& text) {
  if (text == "robot") return Side::kRobot;
  if (text == "operator") return Side::kOperator;
  throw std::invalid_argument("link side must be robot or operator (got '" + text + "')");
}

std::string SideName(Side side) { return side == Side::kRobot ? "robot" : "operator"; }

double DdsSizing::flow_bytes_per_s() const {
  return flow_period_ms == 0 ? 0 : flow_bytes_per_period * 1000.0 / flow_period_ms;
}

double LinkShare(Side side, Role role) {
  // A bridge is its side's only participant on the link.
  if (role == Role::kBridge) return 1.0;
  // The robot side's data is the robot's state and status, plan results and the world
  // map; the operators' side sends fixtures, plan requests and commands. A typical side
  // (the robot's four services and a client; three clients and a store) adds up to 1.
  if (side == Side::kRobot) {
    switch (role) {
      case Role::kExecutor:
        return 0.5;
      case Role::kPlanner:
        return 0.2;
      case Role::kWorld:
        return 0.1;
      case Role::kStore:
        return 0.05;
      case Role::kClient:
      case Role::kOther:
      case Role::kBridge:
        return 0.15;
    }
  }
  switch (role) {
    case Role::kClient:
      return 0.25;
    case Role::kStore:
      return 0.15;
    default:
      return 0.1;
  }
}

DdsSizing SizeForLink(const LinkProfile& profile, Side side, Role role,
                      std::uint32_t min_datagram) {
  for (const auto& s : profile.states) {
    if (!(s.rate_bps >= 0) || !(s.delay_s >= 0)) {
      throw std::invalid_argument(
          fmt::format("link profile '{}' has a negative rate or delay (got {} bit/s, {} s)",
                      profile.name, s.rate_bps, s.delay_s));
    }
  }
  DdsSizing sizing;
  if (!profile.shaped()) return sizing;
  sizing.shaped = true;
  const double rtt = 2 * profile.max_delay_s();
  sizing.max_message_size = std::max(kLinkMaxMessage, min_datagram);
  sizing.status_period_s = std::max(sizing.status_period_s, rtt);
  sizing.stats_period_s = std::max(2.0, 2 * rtt);
  // A peer is gone only after several round trips without a word; announcements are
  // rarer, since each one crosses the link to every peer.
  sizing.lease_s = std::ceil(4 + 5 * rtt);
  sizing.announce_s = sizing.lease_s / 4;
  const double rate = profile.min_rate_bps();
  if (rate > 0) {
    // A quiet link carries only what keeps everyone in touch: unchanged states and
    // statuses repeated, link statistics, announcements. The first two get their share
    // of kQuietFraction of the slowest rate, which sets their period; over the DRC links
    // the round trip's periods above are the longer ones, over acoustic the budget's.
    // (Announcements at their share, 360 s over acoustic, left participants unmatched
    // for minutes: they keep the round trip's period.)
    const double quiet = kQuietFraction * rate / 8;
    sizing.idle_repeat_s =
        std::max(sizing.status_period_s, std::ceil(kRepeatBytes / (0.25 * quiet)));
    sizing.stats_period_s =
        std::max(sizing.stats_period_s, std::ceil(kStatsBytes / (0.25 * quiet)));
    if (role == Role::kBridge) {
      // Two participants meet across the link, not ten: their announcements may take
      // their share of a quiet link, and both bridges start together, so the first ones
      // (and the answer each sends a newly found participant) are not missed.
      sizing.announce_s =
          std::max(sizing.announce_s, std::ceil(2 * kAnnounceBytes / (kAnnounceShare * quiet)));
      sizing.lease_s = std::max(sizing.lease_s, 4 * sizing.announce_s);
    }
  }
  // A heartbeat per round trip and a half, one repair per NACK within a round trip:
  // faster ones only resend what is still on its way.
  sizing.heartbeat_s = std::max(3.0, 1.5 * rtt);
  sizing.nack_suppression_s = rtt;
  // One preemptive acknowledgement per round trip, not one every 70 ms: repeated ones
  // and the writers' answers to each filled the link while participants met.
  sizing.initial_acknack_s = std::max(0.07, 1.25 * rtt);
  sizing.heartbeat_response_s = std::min(0.1, std::max(0.005, rtt / 20));
  if (rate > 0) {
    const double bytes_per_s = kDataFraction * LinkShare(side, role) * rate / 8;
    // Periods that hold one full datagram at least: the flow controller also caps a
    // datagram's size at its bytes per period.
    const double period_ms =
        std::max(100.0, std::ceil(sizing.max_message_size / bytes_per_s * 1000));
    sizing.flow_period_ms = static_cast<std::uint64_t>(period_ms);
    sizing.flow_bytes_per_period = static_cast<std::int32_t>(
        std::max<double>(sizing.max_message_size, std::floor(bytes_per_s * period_ms / 1000)));
  }
  // An e-stop and the executor's commands first, teleprogramming's commands and their
  // answers next (a station runs ahead of them), fixtures and plans, the world map, then
  // the robot's state and status and the actual positions, which the next sample
  // supersedes; last the judge's truth, which no operator reads (it stays on the robot's side).
  // The link's statistics right after the commands: their round trip is the one a command
  // sees, not one queued behind plans.
  sizing.priorities = {
      {"jig/estop", -10},
      {"jig/executor_commands", -10},
      {"jig/link_stats", -9},
      {"jig/fixtures", 0},
      {"jig/plan_requests", 0},
      {"jig/plan_results", 0},
      {"jig/robot_description", 0},
      {"jig/facts", 0},
      {"jig/teleprog_commands", -5},
      {"jig/teleprog_control", -5},
      {"jig/teleprog_acks", -5},
      {"jig/teleprog_actual", 9},
      {"jig/activity", 2},
      {"jig/chat", 3},
      {"jig/world_map", 5},
      {"jig/executor_status", 8},
      {"jig/robot_state", 9},
      {"jig/truth", 10},
  };
  return sizing;
}

const std::vector<Role>& AllRoles() {
  static const std::vector<Role> kRoles = {Role::kExecutor, Role::kPlanner, Role::kWorld,
                                           Role::kStore,    Role::kClient,  Role::kOther,
                                           Role::kBridge};
  return kRoles;
}

namespace {

std::string Duration(const std::string& tag, double seconds, int indent) {
  const auto sec = static_cast<long long>(std::floor(seconds));
  const auto nanosec = static_cast<long long>(std::llround((seconds - sec) * 1e9));
  return fmt::format("{0:{1}}<{2}><sec>{3}</sec><nanosec>{4}</nanosec></{2}>\n", "", indent, tag,
                     sec, nanosec);
}

}  // namespace

std::string DdsProfilesXml(const LinkProfile& profile) {
  if (!profile.shaped()) {
    throw std::invalid_argument("link profile '" + profile.name +
                                "' is not shaped: Fast DDS' defaults apply");
  }
  std::string x;
  x += "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n";
  x += fmt::format(
      "<!-- jig's Fast DDS settings for the {} link, generated from link::SizeForLink\n"
      "     (jig-link --dds-profiles DIR writes them; a test keeps this file identical). -->\n",
      profile.name);
  x += "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n  <profiles>\n";
  const DdsSizing any = SizeForLink(profile, Side::kRobot, Role::kOther);
  x += "    <transport_descriptors>\n      <transport_descriptor>\n";
  x += fmt::format("        <transport_id>jig.{}.udp</transport_id>\n", profile.name);
  x += "        <type>UDPv4</type>\n";
  x += fmt::format("        <maxMessageSize>{}</maxMessageSize>\n", any.max_message_size);
  x += "      </transport_descriptor>\n    </transport_descriptors>\n";
  for (Side side : {Side::kRobot, Side::kOperator}) {
    for (Role role : AllRoles()) {
      const DdsSizing s = SizeForLink(profile, side, role);
      x += fmt::format("    <participant profile_name=\"jig.{}.{}.{}\">\n      <rtps>\n",
                       profile.name, SideName(side), RoleName(role));
      x += "        <useBuiltinTransports>false</useBuiltinTransports>\n";
      x += fmt::format(
          "        <userTransports><transport_id>jig.{}.udp</transport_id></userTransports>\n",
          profile.name);
      x += "        <builtin>\n          <discovery_config>\n";
      x += Duration("leaseDuration", s.lease_s, 12);
      x += Duration("leaseAnnouncement", s.announce_s, 12);
      x += "          </discovery_config>\n        </builtin>\n";
      x += "      </rtps>\n";
      if (s.flow_period_ms > 0) {
        // Fast DDS 2.9's XML has no flow controllers: jig's participants make this one.
        x += fmt::format(
            "      <!-- flow controller jig.link: HIGH_PRIORITY, {} bytes every {} ms -->\n",
            s.flow_bytes_per_period, s.flow_period_ms);
      }
      x += "    </participant>\n";
    }
  }
  for (const auto& p : any.priorities) {
    x +=
        fmt::format("    <data_writer profile_name=\"jig.{}.writer.{}\">\n", profile.name, p.topic);
    x += "      <qos>\n        <publishMode>\n          <kind>ASYNCHRONOUS</kind>\n";
    x += "        </publishMode>\n      </qos>\n";
    x += "      <!-- through the flow controller jig.link -->\n";
    x += "      <times>\n";
    x += Duration("heartbeatPeriod", any.heartbeat_s, 8);
    x += Duration("nackSupressionDuration", any.nack_suppression_s, 8);
    x += "      </times>\n";
    x += "      <propertiesPolicy>\n        <properties>\n          <property>\n";
    x += "            <name>fastdds.sfc.priority</name>\n";
    x += fmt::format("            <value>{}</value>\n", p.priority);
    x += "          </property>\n        </properties>\n      </propertiesPolicy>\n";
    x += "    </data_writer>\n";
  }
  x += fmt::format("    <data_reader profile_name=\"jig.{}.reader\">\n      <times>\n",
                   profile.name);
  x += Duration("initialAcknackDelay", any.initial_acknack_s, 8);
  x += Duration("heartbeatResponseDelay", any.heartbeat_response_s, 8);
  x += "      </times>\n    </data_reader>\n";
  x += "  </profiles>\n</dds>\n";
  return x;
}

}  // namespace jig::link
