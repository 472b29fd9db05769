#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace jig::link {

/** What the link between this participant and its peers looks like right now.
 * Times are seconds on the monitor's own clock (steady); -1: not known yet. */
struct LinkFigures {
  /** Round trip (s): the median of the recent measurements since the last change; -1 until
   * the first echo came back. */
  double rtt_s = -1;
  double last_rtt_s = -1;  ///< the latest single measurement
  int rtt_samples = 0;     ///< measurements behind rtt_s
  /** Bytes per second received and sent over the last window (UDP payloads). */
  double rx_bytes_per_s = 0;
  double tx_bytes_per_s = 0;
  /** Totals since the participant started. */
  std::uint64_t rx_bytes = 0;
  std::uint64_t tx_bytes = 0;
  /** Bytes sent and received per topic since the start (where they could be told apart). */
  std::map<std::string, std::uint64_t> tx_topic_bytes;
  std::map<std::string, std::uint64_t> rx_topic_bytes;
  /** "unknown" (nothing measured yet), "up" or "silent" (no echo for a while). */
  std::string state = "unknown";
  /** When the link last changed state (a new round-trip level, silent, back): -1 never. */
  double changed_s = -1;
  int changes = 0;
  /** What the last change was ("round trip 0.2 s -> 2.0 s"); empty: none yet. */
  std::string change;
};

/** Estimates the link from round-trip measurements and byte counters, and notices when
 * it changes state: the DRC link switched every minute between 100 ms and 1 s of latency.
 *
 * - Round trip: the median of the last `rtt_window` measurements of the current level; a
 *   measurement off that level by more than `change_ratio` (and `change_floor_s`) starts a
 *   candidate level, and `confirm` such measurements in a row make it the new level (a
 *   change, timed at the first of them). One outlier is not a change.
 * - Silent: no measurement for `silence_s` while measurements used to come: a change, and
 *   the next measurement is another.
 * - Rates: the counters' growth over the last `rate_window_s`.
 * Not thread-safe: the DDS adapter serialises calls. */
class LinkMonitor {
 public:
  struct Options {
    int rtt_window = 8;
    double change_ratio = 0.5;
    double change_floor_s = 0.05;
    int confirm = 2;
    double silence_s = 30;
    double rate_window_s = 10;
  };
  LinkMonitor();
  explicit LinkMonitor(Options options);

  /** One round trip of `rtt_s` seconds measured at `now_s`. Negative ones are ignored. */
  void AddRoundTrip(double now_s, double rtt_s);
  /** The byte counters (totals since the start) at `now_s`; per topic where known. */
  void AddTraffic(double now_s, std::uint64_t rx_bytes, std::uint64_t tx_bytes,
                  std::map<std::string, std::uint64_t> tx_topics = {},
                  std::map<std::string, std::uint64_t> rx_topics = {});
  /** The figures at `now_s` (notices silence). */
  LinkFigures Figures(double now_s);

 private:
  void Change(double at_s, std::string what, std::string state);
  struct Traffic {
    double time_s;
    std::uint64_t rx, tx;
  };
  Options options_;
  std::deque<double> level_;       // measurements of the current level
  std::vector<double> candidate_;  // measurements off it, in a row
  double candidate_since_s_ = -1;
  double last_rtt_s_ = -1;
  double last_measured_s_ = -1;
  std::deque<Traffic> traffic_;
  std::map<std::string, std::uint64_t> tx_topics_, rx_topics_;
  std::string state_ = "unknown";
  double changed_s_ = -1;
  int changes_ = 0;
  std::string change_;
};

/** The median of `values` (-1 when empty). */
double Median(std::vector<double> values);

/** One echo of a peer's probe: its sequence number and send time as the peer stamped them
 * (the peer's clock), and how long the echoing side held it before sending it back. */
struct Echo {
  std::string node;  ///< whose probe this echoes
  std::uint32_t seq = 0;
  std::int64_t sent_ns = 0;
  std::int64_t held_ns = 0;
};

/** A probe of this node: sent with every statistics sample, echoed back by each peer in its
 * next one. Times in ns on a steady clock; no two clocks are ever compared: the prober
 * subtracts its own send time and the echoer's holding time from its own arrival time. */
class RoundTripProbe {
 public:
  explicit RoundTripProbe(std::string node);
  const std::string& node() const { return node_; }

  /** The next probe's sequence number, stamped `now_ns` (remembered to match its echo). */
  std::uint32_t Next(std::int64_t now_ns);
  /** A peer's sample arrived at `now_ns` carrying its probe (`seq`, `sent_ns`): echoed in
   * this node's next sample. Only the latest probe per peer is echoed. */
  void Heard(const std::string& peer, std::uint32_t seq, std::int64_t sent_ns, std::int64_t now_ns);
  /** The echoes to send at `now_ns`, each once: the peers heard since the last call. */
  std::vector<Echo> TakeEchoes(std::int64_t now_ns);
  /** A peer's echo arrived at `now_ns`: the round trip in seconds when it echoes one of this
   * node's probes (sent by this very prober, not older than the last 64), else nullopt. */
  std::optional<double> Echoed(const Echo& echo, std::int64_t now_ns);

 private:
  struct Heard_ {
    std::uint32_t seq;
    std::int64_t sent_ns;
    std::int64_t arrived_ns;
  };
  std::string node_;
  std::uint32_t seq_ = 0;
  std::map<std::uint32_t, std::int64_t> sent_;  // own probes awaiting echoes
  std::map<std::string, Heard_> heard_;         // peers' latest probes, not yet echoed
};

/** How long a command of `bytes` takes to reach the other side: half the round trip (the
 * link's one-way latency) plus what is queued before it and the command itself at `rate`
 * bytes/s (0: not limited). Negative when the round trip is unknown. */
double DeliveryEstimate(const LinkFigures& figures, double queued_bytes, double bytes,
                        double rate_bytes_per_s);

/** A warning above this many seconds: commands that take longer to reach the robot. */
constexpr double kSlowCommandS = 2.0;

/** "rtt 2.0 s, Rx 1.2 kB/s, Tx 310 B/s" (rtt ? before the first echo), for the prompt. */
std::string ShortLinkText(const LinkFigures& figures);
/** "12 B", "1.2 kB", "3.4 MB". */
std::string BytesText(double bytes);
/** "0.4 ms" below 10 ms, "850 ms" below 1 s, else "2.0 s"; "?" when negative. */
std::string DurationText(double seconds);

}  // namespace jig::link
