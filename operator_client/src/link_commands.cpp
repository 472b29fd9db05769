// The link commands of the client: `link`, `wait link`, the link figure of the status line
// and the warning before a command that will be slow to reach the robot.
#include <fmt/format.h>
#include <jig/client/client.h>
#include <jig/core/clock.h>
#include <jig/core/text.h>
#include <jig/dds/link_transport.h>

#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>

namespace jig::client {
namespace {

using link::BytesText;
using link::DurationText;

// What crosses the link for one command: a sample of a few hundred bytes with its RTPS
// headers (a plan request a little more). Queued bytes are not known to the client.
constexpr double kCommandBytes = 300;

// Commands whose effect must reach the robot's side: its executor, its planner, the
// fixtures its planner and executor check.
const std::set<std::string>& RobotBound() {
  static const std::set<std::string> commands = {
      "execute",        "step",        "pause",          "resume",         "abort",    "clear",
      "estop",          "teleop",      "drive",          "gripper",        "plan",     "plan send",
      "fixture create", "fixture set", "fixture attach", "fixture delete", "hand move"};
  return commands;
}

Json Milliseconds(double seconds) { return seconds < 0 ? Json() : Json(seconds * 1000); }

}  // namespace

std::string Client::LinkPart() const {
  if (link_ == nullptr) return "";
  return link::ShortLinkText(link_->figures());
}

void Client::WarnIfSlow(const std::string& command) {
  if (link_ == nullptr || !RobotBound().count(command)) return;
  const link::LinkFigures f = link_->figures();
  const double eta = link::DeliveryEstimate(f, 0, kCommandBytes, link_->send_rate_bytes_per_s());
  if (eta <= link::kSlowCommandS) return;
  printer_.JsonEvent({{"event", "slow_link"},
                      {"command", command},
                      {"delivery_s", eta},
                      {"rtt_ms", f.rtt_s * 1000}},
                     fmt::format("warning: `{}` will take about {} to reach the robot (round "
                                 "trip {}, {} out)",
                                 command, DurationText(eta), DurationText(f.rtt_s),
                                 BytesText(f.tx_bytes_per_s) + "/s"));
}

bool Client::LinkCommand(Call& call) {
  if (call.words.size() != 1 || !call.options().options.empty()) {
    throw std::invalid_argument("usage: " + UsageOf("link"));
  }
  if (link_ == nullptr)
    throw std::runtime_error("link statistics are not available in this client");
  const link::LinkFigures f = link_->figures();
  const std::string peer = link_->primary_peer();
  const std::int64_t now_ns = core::WallClockNs();
  std::vector<std::string> lines;
  Json json = {{"node", link_->node()},
               {"peer", peer.empty() ? Json() : Json(peer)},
               {"rtt_ms", Milliseconds(f.rtt_s)},
               {"last_rtt_ms", Milliseconds(f.last_rtt_s)},
               {"rtt_samples", f.rtt_samples},
               {"rx_bytes_per_s", f.rx_bytes_per_s},
               {"tx_bytes_per_s", f.tx_bytes_per_s},
               {"rx_bytes", f.rx_bytes},
               {"tx_bytes", f.tx_bytes},
               {"state", f.state},
               {"changes", f.changes},
               {"change", f.change}};
  const double changed_ago_s = f.changed_s < 0 ? -1 : link_->SecondsSince(f.changed_s);
  json["changed_ago_s"] = changed_ago_s < 0 ? Json() : Json(changed_ago_s);
  lines.push_back(peer.empty()
                      ? "round trip: not measured yet (no echo from the robot's side)"
                      : fmt::format("round trip to {}: {} (median of {}; latest {}), link {}", peer,
                                    DurationText(f.rtt_s), f.rtt_samples,
                                    DurationText(f.last_rtt_s), f.state));
  if (f.changes > 0) {
    lines.push_back("last change " + core::FormatFixed(changed_ago_s, 0) + " s ago: " + f.change);
  }
  lines.push_back(fmt::format(
      "this end ({}): Rx {}/s, Tx {}/s; {} received, {} sent", link_->node(),
      BytesText(f.rx_bytes_per_s), BytesText(f.tx_bytes_per_s),
      BytesText(static_cast<double>(f.rx_bytes)), BytesText(static_cast<double>(f.tx_bytes))));
  Json topics = Json::object();
  std::vector<std::string> per_topic;
  std::set<std::string> names;
  for (const auto& [t, b] : f.tx_topic_bytes) names.insert(t);
  for (const auto& [t, b] : f.rx_topic_bytes) names.insert(t);
  for (const std::string& t : names) {
    const auto tx = f.tx_topic_bytes.count(t) ? f.tx_topic_bytes.at(t) : 0;
    const auto rx = f.rx_topic_bytes.count(t) ? f.rx_topic_bytes.at(t) : 0;
    if (tx == 0 && rx == 0) continue;
    topics[t] = {{"tx_bytes", tx}, {"rx_bytes", rx}};
    per_topic.push_back(fmt::format("  {:<24} Rx {:>9}  Tx {:>9}", t,
                                    BytesText(static_cast<double>(rx)),
                                    BytesText(static_cast<double>(tx))));
  }
  json["topics"] = topics;
  if (!per_topic.empty()) {
    lines.push_back("per topic since the start:");
    lines.insert(lines.end(), per_topic.begin(), per_topic.end());
  }
  // The other ends, as each measured itself.
  Json peers = Json::object();
  const auto rtts = link_->peer_round_trips();
  for (const auto& [node, s] : link_->peers()) {
    const auto it = rtts.find(node);
    const double rtt = it == rtts.end() ? -1 : it->second;
    const double ago_s =
        s.changed_unix_ns == 0 ? -1 : static_cast<double>(now_ns - s.changed_unix_ns) * 1e-9;
    peers[node] = {{"side", s.side},
                   {"profile", s.profile},
                   {"rtt_ms", Milliseconds(rtt)},
                   {"own_rtt_ms", Milliseconds(s.rtt_s)},
                   {"rx_bytes_per_s", s.rx_bytes_per_s},
                   {"tx_bytes_per_s", s.tx_bytes_per_s},
                   {"rx_bytes", s.rx_bytes},
                   {"tx_bytes", s.tx_bytes},
                   {"state", s.state},
                   {"changed_ago_s", ago_s < 0 ? Json() : Json(ago_s)},
                   {"change", s.change}};
    lines.push_back(fmt::format(
        "{} ({} side, {}): round trip {}, Rx {}/s, Tx {}/s{}", node, s.side, s.profile,
        DurationText(rtt), BytesText(s.rx_bytes_per_s), BytesText(s.tx_bytes_per_s),
        ago_s < 0 ? std::string()
                  : ", changed " + core::FormatFixed(ago_s, 0) + " s ago (" + s.change + ")"));
  }
  json["peers"] = peers;
  const double eta = link::DeliveryEstimate(f, 0, kCommandBytes, link_->send_rate_bytes_per_s());
  json["delivery_s"] = eta < 0 ? Json() : Json(eta);
  if (eta >= 0) lines.push_back("a command reaches the robot in about " + DurationText(eta));
  printer_.Result("link", true, core::Join(lines, "\n"), json, "");
  return true;
}

bool Client::WaitLink(Call& call) {
  double timeout = 0;
  const auto ms = call.Timeout(10.0, &timeout);
  const CommandLine& cmd = call.options();
  if (cmd.positional.size() != 2 ||
      cmd.options.size() != (cmd.options.count("timeout") ? 1u : 0u)) {
    throw std::invalid_argument("usage: " + UsageOf("wait link"));
  }
  if (link_ == nullptr)
    throw std::runtime_error("link statistics are not available in this client");
  const auto deadline = std::chrono::steady_clock::now() + ms;
  link::LinkFigures f = link_->figures();
  while (f.rtt_s < 0 && std::chrono::steady_clock::now() < deadline) {
    if (interrupt_ != nullptr && *interrupt_) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    f = link_->figures();
  }
  if (f.rtt_s < 0) {
    throw std::runtime_error("timed out after " + core::FormatFixed(timeout, 0) +
                             " s waiting for a round trip to the robot's side");
  }
  printer_.Result("wait link", true, "round trip " + DurationText(f.rtt_s),
                  {{"rtt_ms", f.rtt_s * 1000}, {"peer", link_->primary_peer()}}, "");
  return true;
}

}  // namespace jig::client
