#include <fmt/format.h>
#include <jig/link/link_monitor.h>

#include <algorithm>
#include <cmath>

namespace jig::link {

double Median(std::vector<double> values) {
  if (values.empty()) return -1;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

LinkMonitor::LinkMonitor() : LinkMonitor(Options{}) {}
LinkMonitor::LinkMonitor(Options options) : options_(options) {}

void LinkMonitor::Change(double at_s, std::string what, std::string state) {
  state_ = std::move(state);
  changed_s_ = at_s;
  ++changes_;
  change_ = std::move(what);
}

void LinkMonitor::AddRoundTrip(double now_s, double rtt_s) {
  if (!(rtt_s >= 0)) return;
  last_rtt_s_ = rtt_s;
  const bool was_silent = state_ == "silent";
  last_measured_s_ = now_s;
  if (level_.empty() || was_silent) {
    // The first measurement, or the first after a silence: a level of its own.
    level_.assign(1, rtt_s);
    candidate_.clear();
    Change(now_s,
           was_silent ? "back after a silence, round trip " + DurationText(rtt_s)
                      : "first round trip " + DurationText(rtt_s),
           "up");
    return;
  }
  const double level = Median({level_.begin(), level_.end()});
  const double off = std::abs(rtt_s - level);
  if (off > options_.change_floor_s && off > options_.change_ratio * level) {
    // Off the level: a new one only when the next measurements agree (with each other).
    if (!candidate_.empty()) {
      const double c = Median(candidate_);
      const double apart = std::abs(rtt_s - c);
      if (apart > options_.change_floor_s && apart > options_.change_ratio * c) candidate_.clear();
    }
    if (candidate_.empty()) candidate_since_s_ = now_s;
    candidate_.push_back(rtt_s);
    if (static_cast<int>(candidate_.size()) >= options_.confirm) {
      const double now_level = Median(candidate_);
      Change(candidate_since_s_,
             "round trip " + DurationText(level) + " -> " + DurationText(now_level), "up");
      level_.assign(candidate_.begin(), candidate_.end());
      candidate_.clear();
    }
    return;
  }
  candidate_.clear();
  level_.push_back(rtt_s);
  while (static_cast<int>(level_.size()) > options_.rtt_window) level_.pop_front();
}

void LinkMonitor::AddTraffic(double now_s, std::uint64_t rx_bytes, std::uint64_t tx_bytes,
                             std::map<std::string, std::uint64_t> tx_topics,
                             std::map<std::string, std::uint64_t> rx_topics) {
  traffic_.push_back({now_s, rx_bytes, tx_bytes});
  // Keep one sample older than the window, so the rate spans the whole window.
  while (traffic_.size() > 2 && traffic_[1].time_s <= now_s - options_.rate_window_s) {
    traffic_.pop_front();
  }
  if (!tx_topics.empty()) tx_topics_ = std::move(tx_topics);
  if (!rx_topics.empty()) rx_topics_ = std::move(rx_topics);
}

LinkFigures LinkMonitor::Figures(double now_s) {
  if (state_ == "up" && last_measured_s_ >= 0 && now_s - last_measured_s_ > options_.silence_s) {
    Change(last_measured_s_ + options_.silence_s,
           "silent: no round trip for " + DurationText(options_.silence_s), "silent");
  }
  LinkFigures f;
  if (!level_.empty()) {
    f.rtt_s = Median({level_.begin(), level_.end()});
    f.rtt_samples = static_cast<int>(level_.size());
  }
  f.last_rtt_s = last_rtt_s_;
  if (!traffic_.empty()) {
    const Traffic& last = traffic_.back();
    f.rx_bytes = last.rx;
    f.tx_bytes = last.tx;
    const Traffic& first = traffic_.front();
    const double dt = last.time_s - first.time_s;
    if (dt > 0) {
      f.rx_bytes_per_s = static_cast<double>(last.rx - std::min(last.rx, first.rx)) / dt;
      f.tx_bytes_per_s = static_cast<double>(last.tx - std::min(last.tx, first.tx)) / dt;
    }
  }
  f.tx_topic_bytes = tx_topics_;
  f.rx_topic_bytes = rx_topics_;
  f.state = state_;
  f.changed_s = changed_s_;
  f.changes = changes_;
  f.change = change_;
  return f;
}

RoundTripProbe::RoundTripProbe(std::string node) : node_(std::move(node)) {}

std::uint32_t RoundTripProbe::Next(std::int64_t now_ns) {
  const std::uint32_t seq = ++seq_;
  sent_[seq] = now_ns;
  // Echoes of older probes are no use: their round trip is long known or lost.
  while (sent_.size() > 64) sent_.erase(sent_.begin());
  return seq;
}

void RoundTripProbe::Heard(const std::string& peer, std::uint32_t seq, std::int64_t sent_ns,
                           std::int64_t now_ns) {
  if (peer == node_) return;
  heard_[peer] = {seq, sent_ns, now_ns};
}

std::vector<Echo> RoundTripProbe::TakeEchoes(std::int64_t now_ns) {
  std::vector<Echo> echoes;
  for (const auto& [peer, h] : heard_) {
    echoes.push_back({peer, h.seq, h.sent_ns, std::max<std::int64_t>(0, now_ns - h.arrived_ns)});
  }
  heard_.clear();
  return echoes;
}

std::optional<double> RoundTripProbe::Echoed(const Echo& echo, std::int64_t now_ns) {
  if (echo.node != node_) return std::nullopt;
  const auto it = sent_.find(echo.seq);
  // The stamp must be ours too: a restarted node of the same name counts from 1 again.
  if (it == sent_.end() || it->second != echo.sent_ns) return std::nullopt;
  const std::int64_t rtt_ns = now_ns - it->second - echo.held_ns;
  if (rtt_ns < 0) return std::nullopt;
  return static_cast<double>(rtt_ns) * 1e-9;
}

double DeliveryEstimate(const LinkFigures& figures, double queued_bytes, double bytes,
                        double rate_bytes_per_s) {
  if (figures.rtt_s < 0) return -1;
  const double sending = rate_bytes_per_s > 0 ? (queued_bytes + bytes) / rate_bytes_per_s : 0;
  return figures.rtt_s / 2 + sending;
}

std::string BytesText(double bytes) {
  if (bytes < 1000) return fmt::format("{:.0f} B", bytes);
  if (bytes < 1e6) return fmt::format("{:.1f} kB", bytes / 1e3);
  return fmt::format("{:.1f} MB", bytes / 1e6);
}

std::string DurationText(double seconds) {
  if (seconds < 0) return "?";
  if (seconds < 0.01) return fmt::format("{:.1f} ms", seconds * 1e3);
  if (seconds < 1) return fmt::format("{:.0f} ms", seconds * 1e3);
  return fmt::format("{:.1f} s", seconds);
}

std::string ShortLinkText(const LinkFigures& f) {
  return "rtt " + DurationText(f.rtt_s) + ", Rx " + BytesText(f.rx_bytes_per_s) + "/s, Tx " +
         BytesText(f.tx_bytes_per_s) + "/s";
}

}  // namespace jig::link
