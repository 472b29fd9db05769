// The master station of teleprogramming in the client: the simulated operator's hand
// works the bolting playbook in the station's model, the station turns it into symbolic
// commands on line and sends them across the link to the remote site; the site's
// acknowledgements and failure reports come back. Internal to jig::client.
#pragma once

#include <jig/client/client.h>
#include <jig/dds/participant.h>
#include <jig/dds/teleprog_channel.h>
#include <jig/teleprog/bolts_task.h>
#include <jig/teleprog/outbox.h>
#include <jig/teleprog/station.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace jig::client {

/** What the station has done so far. */
struct TeleprogTally {
  bool running = false;
  bool done = false;  ///< the playbook ended and every command was answered
  bool recovering = false;
  std::size_t commands = 0;  ///< in the history (withdrawn included)
  std::size_t sent = 0;      ///< commands written, resends included
  std::size_t resends = 0;   ///< commands written again (no acknowledgement in time)
  std::size_t batches = 0;   ///< samples of commands written
  std::size_t payload = 0;   ///< serialized bytes of the command samples written
  /** Bytes of the datagrams that carried commands out, as they cross the wire (IP and UDP
   * headers included); 0 without a link. */
  std::uint64_t command_wire_bytes = 0;
  std::uint64_t control_wire_bytes = 0;  ///< the same for resumes and fixture edits
  bool move_and_wait = false;
  int errors_detected = 0;
  std::optional<std::uint32_t> failed;
  double elapsed_s = 0;  ///< since start
  std::size_t acks = 0, samples = 0;
};

class TeleprogSession {
 public:
  /** @throws std::runtime_error if Fast DDS refuses the channel's endpoints. */
  TeleprogSession(dds::Participant& participant, Printer& printer);
  ~TeleprogSession();

  /** Waits for the remote site, at most `wait`; returns the seconds it took.
   * @throws std::runtime_error "no remote site answered within 60 s (...)". */
  double Connect(std::chrono::milliseconds wait);
  /** Waits for the remote site (at most `wait`), then starts the playbook.
   * @throws std::runtime_error "teleprogramming is already running" or "no remote site
   *         answered within 60 s (is jig-executor --teleprog running?)". Returns the
   *         seconds the site took to match. */
  double Start(std::chrono::milliseconds wait, bool move_and_wait = false);
  /** Stops the hand and the station; the history stays. */
  void Stop();

  std::vector<teleprog::HistoryEntry> History() const;
  teleprog::HistoryEntry Show(std::uint32_t id) const;
  /** @throws as Station::Rewind; without `id`, the failed (or last) command. */
  std::pair<std::uint32_t, std::size_t> Rewind(std::optional<std::uint32_t> id);
  teleprog::HistoryEntry Step(int delta);
  void Override(std::uint32_t id, bool success);
  /** @throws std::runtime_error "nothing to resume: no failure was reported". Returns the
   * sequence number from which the site accepts commands again. */
  std::uint16_t Resume();
  void SetConservativeness(int level);
  int conservativeness() const;
  /** Moves fixture feature `name` (a hole) by `offset` (m, world) in the station's model,
   * the hand's and the remote site's. Returns its new position.
   * @throws std::invalid_argument "no fixture 'X' (known: Hole1, Hole2, Hole3)". */
  Eigen::Vector3d MoveFixture(const std::string& name, const Eigen::Vector3d& offset);

  /** What a search found. */
  struct Found {
    std::uint32_t tap = 0;                               ///< the tap that went into the hole
    int taps = 0;                                        ///< taps of the search
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< the hole's new position, m
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();    ///< from where the model had it
  };
  /** While recovering: searches for hole `name` with the carried bolt (Station::Search),
   * waits (at most `timeout`) for the site to report the tap that found it, and moves the
   * hole's fixture there: to the tool's position the site reported, at the hole's
   * height. Then `Resume` redoes the failed step.
   * @throws as Station::Search; std::runtime_error "no hole found within 10 mm of Hole3
   *         (20 taps ran)" or "the search for Hole3 did not end within 60 s". */
  Found Search(const std::string& name, const teleprog::SearchOptions& options,
               std::chrono::milliseconds timeout);

  /** Waits until `what` ("done" or "failure") happened, at most `timeout`. */
  bool Wait(const std::string& what, std::chrono::milliseconds timeout) const;
  TeleprogTally Tally() const;

 private:
  void Loop();
  double Now() const;
  void SendLocked(const std::vector<teleprog::Command>& commands);
  void FlushLocked(double t, bool all);
  void OnAckLocked(const teleprog::Ack& ack, double t);
  Eigen::Vector3d MoveFixtureLocked(const std::string& name, const Eigen::Vector3d& offset);

  Printer& printer_;
  teleprog::BoltsLayout layout_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  teleprog::Station station_;
  teleprog::ModelHand hand_;
  std::map<std::uint32_t, int> phase_of_;
  std::optional<int> redo_phase_;  // set by an override to failure during recovery
  dds::Participant& participant_;
  teleprog::Outbox outbox_;
  bool move_and_wait_ = false;
  // The search in progress: the hole, its taps, what was found; under mutex_.
  std::string search_hole_;
  std::vector<std::uint32_t> search_taps_;
  std::optional<Found> found_;
  std::vector<teleprog::Ack> acks_;            // from the middleware, under mutex_
  std::vector<teleprog::SiteReport> reports_;  // from the middleware, under mutex_
  std::optional<teleprog::ActualSample> last_sample_;
  TeleprogTally tally_;
  std::chrono::steady_clock::time_point started_;
  double hand_t_ = 0;  // the hand's clock (s since start)
  long hand_ticks_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  dds::TeleprogStationChannel channel_;  // last: its callbacks use the members above
};

}  // namespace jig::client
