#pragma once

#include <jig/dds/participant.h>
#include <jig/dds/teleprog_channel.h>
#include <jig/teleprog/bolts_task.h>
#include <jig/teleprog/remote_site.h>

#include <atomic>
#include <cstddef>
#include <deque>
#include <iosfwd>
#include <mutex>
#include <string>
#include <vector>

namespace jig::robot_executor {

struct TeleprogServerOptions {
  double speed = 1.0;            ///< simulated seconds per wall second
  double sample_period_s = 0.1;  ///< actual positions streamed this often (simulated s)
  /** Where progress lines go (failures, withdrawals); nullptr: nowhere. */
  std::ostream* log = nullptr;
};

/** The sample period that keeps the actual positions within a fifth of the
 * participant's flow budget on a shaped link (bytes per sample on the wire, IP and UDP
 * included), and at 10 Hz without one. */
double TeleprogSamplePeriod(const link::DdsSizing& sizing);

/** The remote site of teleprogramming over DDS: the station's symbolic commands are
 * queued in sequence order, idempotent by id (a duplicate delivery is acknowledged
 * again and never run twice), run under compliant, guarded control on the simulated
 * bolting site with their expectations checked every cycle; a mismatch pauses the
 * site and the failure report goes back at once. Actual positions stream back every
 * `sample_period_s`, each with the acknowledgements since the one before
 * (teleprog::SiteReport): which commands arrived, and each one's end. Resumes and fixture edits
 * arrive on the control topic. Runs on one thread (Run or Tick); the middleware only queues what
 * arrives. */
class TeleprogServer {
 public:
  /** The site's truth is `layout.TrueHoles()`; its fixture features are the model's
   * holes (what the station knows) until the station moves them.
   * @throws std::runtime_error if Fast DDS refuses a reader or writer. */
  TeleprogServer(dds::Participant& participant, const teleprog::BoltsLayout& layout,
                 TeleprogServerOptions options = {});

  /** One control cycle (the site's 1 ms): arrivals, the executor, acks and samples. */
  void Tick();
  /** Ticks, paced at `speed`, until `stop`; returns the ticks run. */
  long Run(const std::atomic<bool>& stop);

  const teleprog::BoltsSite& site() const { return site_; }
  const teleprog::RemoteExecutor& executor() const { return remote_; }
  /** Commands delivered (duplicates included) and duplicates among them. */
  std::size_t delivered() const { return delivered_; }
  std::size_t duplicates() const { return duplicates_; }
  /** The truth, one line: "Hole1 empty, Hole2 empty, Hole3 bolt in (0.0 mm out); socket
   * carrying". */
  std::string TruthText() const;
  /** What went back about the commands: "12 acknowledgements in 9 of 40 site reports (141
   * bytes added to the actual samples), 1 failure reports at once (76 bytes)". */
  std::string AckText() const;

 private:
  // Site reports that still carry the received mask after the last arrival (a lost one
  // would otherwise leave the station waiting for its resend timeout).
  static constexpr int kReceiptReports = 2;
  void Log(const std::string& line) const;
  void Record(const teleprog::Ack& ack);
  void SendReport();

  teleprog::BoltsSite site_;
  teleprog::RemoteExecutor remote_;
  TeleprogServerOptions options_;
  std::mutex mutex_;
  std::deque<teleprog::Command> commands_;     // from the middleware, under mutex_
  std::deque<dds::TeleprogControl> controls_;  // from the middleware, under mutex_
  std::vector<std::uint32_t> seen_;            // ids delivered before (duplicates)
  std::size_t delivered_ = 0, duplicates_ = 0;
  teleprog::SiteReport report_;  // what arrived, and the records not yet sent
  int receipts_ = 0;
  std::size_t reports_ = 0, ack_reports_ = 0, records_ = 0, ack_bytes_ = 0;
  std::size_t failure_reports_ = 0, failure_bytes_ = 0;
  double next_sample_ = 0;
  long ticks_ = 0;
  dds::TeleprogSiteChannel channel_;  // last: its callbacks use the members above
};

}  // namespace jig::robot_executor
