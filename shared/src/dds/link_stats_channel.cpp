#include <jig/core/clock.h>
#include <jig/dds/link_stats_channel.h>
#include <jig/dds/link_transport.h>
#include <jig/dds/topics.h>
#include <jig/idl/linkPubSubTypes.h>

#include <algorithm>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <iostream>

namespace jig::dds {

using namespace eprosima::fastdds::dds;

namespace {

// On a shaped link, every this many samples carries the bytes per topic.
constexpr std::uint64_t kTopicsEvery = 4;

std::int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

class LinkStatsChannel::Listener : public DataReaderListener {
 public:
  explicit Listener(LinkStatsChannel* owner) : owner_(owner) {}
  void on_data_available(DataReader*) override {
    try {
      owner_->OnData();
    } catch (const std::exception& e) {
      std::cerr << "jig: error while reading link statistics: " << e.what() << '\n';
    } catch (...) {
    }
  }

 private:
  LinkStatsChannel* owner_;
};

LinkStatsChannel::LinkStatsChannel(Participant& participant, std::string node)
    : LinkStatsChannel(participant, std::move(node), Options{}) {}

LinkStatsChannel::LinkStatsChannel(Participant& participant, std::string node, Options options)
    : participant_(participant),
      node_(std::move(node)),
      period_s_(options.period_s > 0 ? options.period_s : participant.sizing().stats_period_s),
      publish_(options.publish),
      start_(std::chrono::steady_clock::now()),
      probe_(node_),
      steady_to_unix_s_(static_cast<double>(core::WallClockNs()) * 1e-9) {
  // Silent: no echo for several periods and round trips (a queued link exceeds one).
  link::LinkMonitor::Options monitor;
  monitor.silence_s = std::max(30.0, 6 * period_s_);
  monitor.rate_window_s = std::max(10.0, 3 * period_s_);
  traffic_ = link::LinkMonitor(monitor);
  listener_ = std::make_unique<Listener>(this);
  Topic* topic =
      participant_.GetTopic(kLinkStatsTopic, TypeSupport(new idl::LinkStatsMsgPubSubType()));
  if (publish_) {
    writer_.Open(participant_, topic, LinkStatsWriterQos(), "link statistics");
    // Under DDS Security a participant that may not write them only listens.
    if (!writer_.refusal().empty()) publish_ = false;
  }
  reader_.Open(participant_, topic, LinkStatsReaderQos(), listener_.get(),
               StatusMask::data_available(), "link statistics");
  if (publish_) thread_ = std::thread([this] { Run(); });
}

LinkStatsChannel::~LinkStatsChannel() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (publish_) {
    try {
      Publish(/*with_topics=*/true);  // the totals up to the end, for whoever sums up the run
    } catch (const std::exception& e) {
      std::cerr << "jig: " << e.what() << '\n';
    }
  }
}

double LinkStatsChannel::Now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void LinkStatsChannel::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(period_s_));
  auto next = std::chrono::steady_clock::now();
  while (!stop_) {
    lock.unlock();
    try {
      Publish();
    } catch (const std::exception& e) {
      // A refused write is said and the next period tries again.
      std::cerr << "jig: " << e.what() << '\n';
    }
    lock.lock();
    next += period;
    wake_.wait_until(lock, next, [this] { return stop_; });
  }
}

void LinkStatsChannel::Publish(bool with_topics) {
  LinkStatsSample s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const double now = Now();
    // The bytes per topic make a sample five times larger (about 700 bytes with twenty
    // topics, to every peer): on a shaped link they go with every kTopicsEvery-th sample
    // only, and readers keep the last ones they heard.
    with_topics = with_topics || participant_.link() == nullptr || published_ % kTopicsEvery == 0;
    ++published_;
    if (const LinkCounters* c = participant_.link_counters()) {
      std::map<std::string, std::uint64_t> tx, rx;
      for (const auto& [topic, bytes] : c->PerTopic()) {
        tx[topic] = bytes.tx;
        rx[topic] = bytes.rx;
        if (with_topics) s.topics[topic] = {bytes.tx, bytes.rx};
      }
      traffic_.AddTraffic(now, c->rx_bytes.load(), c->tx_bytes.load(), std::move(tx),
                          std::move(rx));
    }
    const link::LinkFigures f = FiguresLocked(now);
    s.node = node_;
    s.side = link::SideName(participant_.side());
    s.profile = participant_.link() ? participant_.link()->name : "local";
    const std::int64_t now_ns = SteadyNs();
    s.seq = probe_.Next(now_ns);
    s.sent_ns = now_ns;
    s.echoes = probe_.TakeEchoes(now_ns);
    s.rtt_s = f.rtt_s;
    s.rx_bytes_per_s = f.rx_bytes_per_s;
    s.tx_bytes_per_s = f.tx_bytes_per_s;
    s.rx_bytes = f.rx_bytes;
    s.tx_bytes = f.tx_bytes;
    s.state = f.state;
    s.changed_unix_ns =
        f.changed_s < 0 ? 0 : static_cast<std::int64_t>((steady_to_unix_s_ + f.changed_s) * 1e9);
    s.change = f.change;
  }
  idl::LinkStatsMsg msg = ToMsg(s);
  writer_.Write(&msg, "link statistics");
}

void LinkStatsChannel::OnData() {
  idl::LinkStatsMsg msg;
  SampleInfo info;
  while (reader_->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || msg.node() == node_) continue;
    const std::int64_t now_ns = SteadyNs();
    LinkStatsSample sample = FromMsg(msg);
    std::lock_guard<std::mutex> lock(mutex_);
    const double now = Now();
    if (publish_) probe_.Heard(sample.node, sample.seq, sample.sent_ns, now_ns);
    auto it = round_trips_.find(sample.node);
    if (it == round_trips_.end()) {
      link::LinkMonitor::Options monitor;
      monitor.silence_s = std::max(30.0, 6 * period_s_);
      it = round_trips_.emplace(sample.node, link::LinkMonitor(monitor)).first;
    }
    for (const auto& echo : sample.echoes) {
      if (const auto rtt = probe_.Echoed(echo, now_ns)) it->second.AddRoundTrip(now, *rtt);
    }
    auto& peer = peers_[sample.node];
    if (sample.topics.empty()) sample.topics = std::move(peer.topics);
    peer = std::move(sample);
  }
}

link::LinkFigures LinkStatsChannel::FiguresLocked(double now_s) const {
  link::LinkFigures f = traffic_.Figures(now_s);
  // The executor's round trip when it is a peer, else the slowest peer's.
  link::LinkMonitor* primary = nullptr;
  double longest = -2;
  for (auto& [peer, monitor] : round_trips_) {
    const double rtt = monitor.Figures(now_s).rtt_s;
    if (peer == "jig-executor") {
      primary = &monitor;
      break;
    }
    if (rtt > longest) {
      longest = rtt;
      primary = &monitor;
    }
  }
  if (primary != nullptr) {
    const link::LinkFigures r = primary->Figures(now_s);
    f.rtt_s = r.rtt_s;
    f.last_rtt_s = r.last_rtt_s;
    f.rtt_samples = r.rtt_samples;
    f.state = r.state;
    f.changed_s = r.changed_s;
    f.changes = r.changes;
    f.change = r.change;
  }
  return f;
}

link::LinkFigures LinkStatsChannel::figures() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return FiguresLocked(Now());
}

std::string LinkStatsChannel::primary_peer() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string name;
  double longest = -2;
  for (auto& [peer, monitor] : round_trips_) {
    if (peer == "jig-executor") return peer;
    const double rtt = monitor.Figures(Now()).rtt_s;
    if (rtt > longest) {
      longest = rtt;
      name = peer;
    }
  }
  return name;
}

std::map<std::string, double> LinkStatsChannel::peer_round_trips() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, double> out;
  for (auto& [peer, monitor] : round_trips_) out[peer] = monitor.Figures(Now()).rtt_s;
  return out;
}

std::map<std::string, LinkStatsSample> LinkStatsChannel::peers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return peers_;
}

}  // namespace jig::dds
