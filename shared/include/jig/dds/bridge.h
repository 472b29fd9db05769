#pragma once

#include <jig/dds/participant.h>
#include <jig/link/profile.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace jig::dds {

/** How one side's link gateway is set up (jig-bridge). */
struct BridgeOptions {
  /** The side's own domain: every process of the side is on it, loopback only. */
  int local_domain = 0;
  /** The link's domain: only the two sides' bridges are on it. */
  int link_domain = kMaxDomainId;
  /** The link profile, which sizes the link participant for the whole side's budget. */
  std::string profile = "local";
  link::Side side = link::Side::kOperator;
  /** This side's address on the link (the only interface the link participant uses). */
  std::string link_address;
  /** The other side's bridge (its link address): the link participant's only peer. */
  std::string peer_address;
  /** The link participant's id on the link's domain, and its peer's: announcements go
   * to that one port (two bridges on one host's loopback need different ones). */
  int link_participant_id = 0;
  int peer_participant_id = 0;
  /** Addresses of the local participant's interfaces and peers (loopback). */
  std::string local_address = "127.0.0.1";
  /** How the two bridges find each other's endpoints: kStatic (BridgeStaticXml, no
   * endpoint announcements across the link) or kLean (SIMPLE endpoint discovery). */
  Discovery discovery = Discovery::kStatic;
  /** Robot state across the link at most this often (Hz); 0: the profile's
   * robot_state_hz. The side's own readers get every sample. */
  double state_hz = 0;
};

/** Samples one bridge relayed, per topic and direction. */
struct BridgeCounts {
  std::uint64_t to_link = 0;    ///< local samples written on the link
  std::uint64_t to_local = 0;   ///< link samples written on the local domain
  std::uint64_t decimated = 0;  ///< local samples superseded before their turn on the link
  std::uint64_t unchanged = 0;  ///< local samples equal to the last one sent for the instance
  std::uint64_t disposed = 0;   ///< instances disposed (either way)
};

/** Every topic a bridge relays (both ways): each of jig's topics but the judge's truth and
 * teleprogramming's (which crosses with one participant per side on its own). */
const std::vector<std::string>& BridgedTopics();

/** Fast DDS' static EDP XML of a bridge's link endpoints (every BridgedTopics writer and
 * reader, with its QoS); both bridges have the same ones. */
std::string BridgeStaticXml();

/** The participant name of a bridge (both sides): link::RoleOf gives Role::kBridge. */
inline constexpr const char* kBridgeName = "jig-bridge";

/** A link gateway, the DDS-router pattern with Fast DDS' own mechanisms: a LOCAL
 * participant on the side's domain (loopback only, no flow controller: the side's own
 * processes meet at full rate) and a LINK participant on the link's domain, whose only
 * peer is the other side's bridge, sized by link::SizeForLink for the whole side's
 * budget (one flow controller with the e-stop and commands first, datagrams under the
 * path MTU, one participant's announcements across instead of one per process).
 *
 * Every topic of BridgedTopics is relayed both ways with its own QoS (transient-local
 * history kept on the bridge's writers for late joiners). A reader never relays what
 * its participant's own writer of the topic wrote (SampleInfo::publication_handle
 * against the writer's instance handle), so nothing loops; a disposed instance is
 * disposed on the other side. Towards the link only: robot state is decimated to
 * BridgeOptions::state_hz (the latest sample goes when its turn comes, so the last state
 * before a stop always crosses), and a fixture, fact, plan result, robot description or
 * world map equal to the last one sent or received for its instance (a session
 * re-published it for a new local reader) is not sent: the far side holds it already.
 * A new local fixtures reader gets what this side sent across again (as a session's
 * RelayMissing would), also when the session that wrote it is gone. */
class Bridge {
 public:
  /** @throws std::invalid_argument for an unknown profile or a bad address,
   *  std::runtime_error when Fast DDS refuses a participant or an endpoint. */
  explicit Bridge(const BridgeOptions& options);
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  /** What was relayed so far, per topic. */
  std::map<std::string, BridgeCounts> Counts() const;
  /** Remote bridges' link endpoints matched (readers and writers together). */
  int LinkMatches() const;
  Participant& local() { return *local_; }
  Participant& link_participant() { return *link_; }

  class Relay;

 private:
  void Tick();

  std::unique_ptr<Participant> local_;
  std::unique_ptr<Participant> link_;
  std::vector<std::unique_ptr<Relay>> relays_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread ticker_;
};

}  // namespace jig::dds
