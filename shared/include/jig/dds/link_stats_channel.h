#pragma once

#include <jig/dds/endpoint.h>
#include <jig/dds/link_stats_conversion.h>
#include <jig/dds/participant.h>
#include <jig/link/link_monitor.h>

#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace jig::dds {

/** This participant's end of `jig/link_stats`: it measures the link all the time and
 * publishes what it measured, and it keeps what every other end publishes.
 *
 * Every `period` it publishes one sample: its probe, the echoes of the probes it heard
 * since its last sample (jig::link::RoundTripProbe), its round trip, bytes per second each
 * way and per topic (the participant's LinkCounters: every datagram its transport sent or
 * received) and when its link last changed state (jig::link::LinkMonitor). Its round trip
 * is the executor's when the executor is among its peers (an operator's link is the one to
 * the robot), else the longest to any peer (the executor's link is its slowest operator's).
 * Best effort, one sample per participant: a lost one is superseded by the next. */
class LinkStatsChannel {
 public:
  struct Options {
    /** Seconds between samples; 0: the participant's sizing (stats_period_s). */
    double period_s = 0;
    /** False: only listen (keeps the peers' figures, probes nobody). */
    bool publish = true;
  };
  /** `node` is the participant's name (`jig-executor`, `jig:ana`). A participant whose
   * permissions do not allow writing link statistics only listens.
   * @throws std::runtime_error if Fast DDS refuses the reader or writer. */
  LinkStatsChannel(Participant& participant, std::string node);
  LinkStatsChannel(Participant& participant, std::string node, Options options);
  /** Publishes a last sample (the totals up to now), then stops. */
  ~LinkStatsChannel();
  LinkStatsChannel(const LinkStatsChannel&) = delete;
  LinkStatsChannel& operator=(const LinkStatsChannel&) = delete;

  /** This end's figures now. */
  link::LinkFigures figures() const;
  /** The peer whose round trip figures() reports ("" while none is known). */
  std::string primary_peer() const;
  /** The round trip to each peer heard from (s; -1 before its first echo). */
  std::map<std::string, double> peer_round_trips() const;
  /** The latest sample of every other end, by node. */
  std::map<std::string, LinkStatsSample> peers() const;
  /** Bytes per second this participant's flow controller lets out (0: not limited). */
  double send_rate_bytes_per_s() const { return participant_.sizing().flow_bytes_per_s(); }
  double period_s() const { return period_s_; }
  /** Seconds from `channel_s` (a time of LinkFigures, e.g. changed_s) to now. */
  double SecondsSince(double channel_s) const { return Now() - channel_s; }
  const std::string& node() const { return node_; }

 private:
  class Listener;
  void OnData();
  void Run();
  void Publish(bool with_topics = false);
  link::LinkFigures FiguresLocked(double now_s) const;
  double Now() const;

  Participant& participant_;
  std::string node_;
  double period_s_;
  bool publish_;
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  link::RoundTripProbe probe_;
  std::uint64_t published_ = 0;  // samples sent: a shaped link's carry the topics now and then
  mutable link::LinkMonitor traffic_;                             // the byte counters
  mutable std::map<std::string, link::LinkMonitor> round_trips_;  // per peer
  std::map<std::string, LinkStatsSample> peers_;
  double steady_to_unix_s_;  // wall clock of start_, for changed_unix_ns
  // Last: the reader goes first, before what its listener uses; the thread before all.
  std::unique_ptr<Listener> listener_;
  Writer writer_;
  Reader reader_;
  std::thread thread_;
};

}  // namespace jig::dds
